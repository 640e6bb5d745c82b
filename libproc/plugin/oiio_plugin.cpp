// libproc_oiio.so: OpenImageIO behind the plain interface of
// src/io/oiio_plugin_api.hpp, loaded by libproc on first use.
#include <sstream>
#include <string>
#include <string_view>

#include <OpenImageIO/imageio.h>

#include "../src/io/oiio_plugin_api.hpp"

namespace {

thread_local std::string lastError;

const char* fail(const std::string& message) {
  lastError = message;
  return lastError.c_str();
}

OIIO::TypeDesc typeDesc(int t) {
  switch (t) {
    case 0: return OIIO::TypeDesc::UINT8;
    case 1: return OIIO::TypeDesc::UINT16;
    case 2: return OIIO::TypeDesc::HALF;
    default: return OIIO::TypeDesc::FLOAT;
  }
}

int storedTypeOf(OIIO::TypeDesc t) {
  if (t == OIIO::TypeDesc::UINT8) return 0;
  if (t == OIIO::TypeDesc::UINT16) return 1;
  if (t == OIIO::TypeDesc::HALF) return 2;
  return 3;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) const char* proc_oiio_write(
    const char* path, const char* format, std::int64_t width, std::int64_t height, int channels, int type,
    const float* pixels, const char* colorSpace, const char* const* keys, const char* const* values,
    int count, bool (*progress)(void*, float), void* opaque) {
  auto out = OIIO::ImageOutput::create(format);
  if (!out) return fail(std::string("OpenImageIO has no writer for ") + format);
  OIIO::ImageSpec spec(int(width), int(height), channels, typeDesc(type));
  spec.attribute("oiio:ColorSpace", colorSpace);
  // OpenImageIO stamps EXR (capDate) and TIFF files with the current time
  // unless DateTime is set: an empty one keeps reruns byte-identical.
  spec.attribute("DateTime", "");
  const std::string f = format;
  // "compression" is how the pixels are packed (checked by libproc), not metadata.
  std::string compression = "zip";
  for (int i = 0; i < count; ++i)
    if (std::string_view(keys[i]) == "compression") compression = values[i];
  if (f == "tiff") {
    // TIFF drops custom attributes: keep them as ImageDescription lines.
    std::string description;
    for (int i = 0; i < count; ++i)
      if (std::string_view(keys[i]) != "compression") {
        // One line per key: a newline in a value (a file name may hold
        // one) would forge a key of its own.
        std::string value = values[i];
        for (char& c : value)
          if (c == '\n' || c == '\r') c = ' ';
        description += std::string(keys[i]) + "=" + value + "\n";
      }
    if (!description.empty()) spec.attribute("ImageDescription", description);
  } else {
    for (int i = 0; i < count; ++i)
      if (std::string_view(keys[i]) != "compression")
        spec.attribute(keys[i], values[i]);  // strings: PNG drops floats
  }
  if (f == "tiff" || f == "openexr") spec.attribute("compression", compression);
  if (!out->open(path, spec)) return fail("cannot write: " + out->geterror());
  if (!out->write_image(OIIO::TypeDesc::FLOAT, pixels, OIIO::AutoStride, OIIO::AutoStride, OIIO::AutoStride,
                        progress, opaque))
    return fail("cannot write: " + out->geterror());
  // close() writes what is buffered (TIFF's directory, EXR's offset table):
  // its result and every error raised on the way are checked — except the
  // note OpenImageIO 2.4 leaves on every TIFF it writes (an empty Exif
  // directory), which says nothing about the file.
  const bool closed = out->close();
  std::string why;
  std::istringstream errors(out->geterror());
  for (std::string line; std::getline(errors, line);)
    if (!line.empty() && line != "failed TIFFWriteCustomDirectory() of the Exif data")
      why += (why.empty() ? "" : "; ") + line;
  if (!closed || !why.empty())
    return fail("cannot write: " +
                (why.empty() ? std::string("OpenImageIO could not finish the file") : why));
  // libtiff does not report a failed directory write at close: read the
  // header back (cheap: no pixels) so a truncated file is not taken for done.
  auto back = OIIO::ImageInput::open(path);
  if (!back || back->spec().width != width || back->spec().height != height ||
      back->spec().nchannels != channels) {
    OIIO::geterror();  // clear the global error of the failed open
    return fail("cannot write: the file does not read back (disk full?)");
  }
  // OpenImageIO falls back to zip for a compression it cannot apply: say so.
  if (f == "openexr" || f == "tiff") {
    const std::string asked = compression.substr(0, compression.find(':'));
    const std::string got = back->spec().get_string_attribute("compression");
    if (!got.empty() && got != asked && !(asked == "zip" && got == "zips") &&
        !(f == "tiff" && asked == "zip" && got == "deflate")) {
      back->close();
      return fail("cannot write: OpenImageIO wrote " + got + " compression instead of " + asked);
    }
  }
  back->close();
  return nullptr;
}

extern "C" __attribute__((visibility("default"))) const char* proc_oiio_read(
    const char* path, void* ctx, float* (*allocate)(void*, std::int64_t, std::int64_t, int, int),
    void (*meta)(void*, const char*, const char*), bool (*progress)(void*, float), void* opaque) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) return fail("cannot read image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  float* pixels = allocate(ctx, spec.width, spec.height, spec.nchannels, storedTypeOf(spec.format));
  if (!pixels) return nullptr;  // the caller has its own error to report
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels, OIIO::AutoStride,
                      OIIO::AutoStride, OIIO::AutoStride, progress, opaque))
    return fail("cannot read image: " + in->geterror());
  for (const auto& p : spec.extra_attribs) {
    const std::string name = p.name().string();
    if (name == "ImageDescription") {
      std::istringstream lines(p.get_string());
      std::string line;
      while (std::getline(lines, line)) {
        const auto eq = line.find('=');
        if (eq != std::string::npos) meta(ctx, line.substr(0, eq).c_str(), line.substr(eq + 1).c_str());
      }
    } else if (p.type() == OIIO::TypeDesc::STRING) {
      meta(ctx, name.c_str(), p.get_string().c_str());
    }
  }
  in->close();
  return nullptr;
}
