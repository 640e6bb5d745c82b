#include "proc/io/image.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <memory>
#include <sstream>

#include <OpenImageIO/imageio.h>

#include "proc/core/error.hpp"
#include "proc/core/memory.hpp"
#include "proc/io/atomic_file.hpp"
#include "proc/io/raw.hpp"

namespace proc::io {

namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (auto& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

OIIO::TypeDesc typeDesc(PixelType t) {
  switch (t) {
    case PixelType::kUInt8: return OIIO::TypeDesc::UINT8;
    case PixelType::kUInt16: return OIIO::TypeDesc::UINT16;
    case PixelType::kHalf: return OIIO::TypeDesc::HALF;
    default: return OIIO::TypeDesc::FLOAT;
  }
}

PixelType pixelTypeOf(OIIO::TypeDesc t) {
  if (t == OIIO::TypeDesc::UINT8) return PixelType::kUInt8;
  if (t == OIIO::TypeDesc::UINT16) return PixelType::kUInt16;
  if (t == OIIO::TypeDesc::HALF) return PixelType::kHalf;
  return PixelType::kFloat;
}

const char* oiioFormatName(ImageFormat f) {
  switch (f) {
    case ImageFormat::kPng: return "png";
    case ImageFormat::kExr: return "openexr";
    case ImageFormat::kTiff: return "tiff";
    default: return "";
  }
}

}  // namespace

std::string Image::get(std::string_view key) const {
  for (const auto& [k, v] : metadata)
    if (k == key) return v;
  return {};
}

std::optional<ImageFormat> imageFormatFromPath(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext == ".png") return ImageFormat::kPng;
  if (ext == ".exr") return ImageFormat::kExr;
  if (ext == ".tif" || ext == ".tiff") return ImageFormat::kTiff;
  if (ext == ".r16" || ext == ".raw") return ImageFormat::kRaw16;
  return std::nullopt;
}

std::string_view imageFormatName(ImageFormat f) {
  switch (f) {
    case ImageFormat::kPng: return "png";
    case ImageFormat::kExr: return "exr";
    case ImageFormat::kTiff: return "tiff";
    case ImageFormat::kRaw16: return "raw16";
  }
  return "?";
}

std::string_view imageExtensions() { return ".png, .exr, .tif, .tiff, .r16, .raw"; }

PixelType resolvePixelType(ImageFormat format, PixelType requested) {
  if (requested != PixelType::kAuto) return requested;
  return format == ImageFormat::kExr ? PixelType::kFloat : PixelType::kUInt16;
}

namespace {
// OpenImageIO's progress callback → a Progress of 1000 steps.
bool reportProgress(void* opaque, float done) {
  auto* progress = static_cast<std::pair<Progress*, std::int64_t>*>(opaque);
  const auto steps = static_cast<std::int64_t>(done * 1000.0f);
  if (steps > progress->second) {
    progress->first->advance(steps - progress->second);
    progress->second = steps;
  }
  return false;  // false = keep going
}
}  // namespace

void writeImage(const std::string& path, const Image& image, PixelType requested, ProgressSink* sink) {
  const auto format = imageFormatFromPath(path);
  if (!format)
    throw Error(ErrorKind::kUsage, cat(path, ": unknown image format (use ", imageExtensions(), ")"));
  PROC_CHECK(image.pixels.size() == std::size_t(image.width * image.height * image.channels));
  const PixelType type = resolvePixelType(*format, requested);
  if (*format == ImageFormat::kRaw16) {
    if (type != PixelType::kUInt16 || image.channels != 1)
      throw Error(ErrorKind::kUsage, cat(path, ": RAW holds one 16-bit channel only"));
    writeRaw16(path, image);
    return;
  }
  if (*format == ImageFormat::kPng && (type == PixelType::kHalf || type == PixelType::kFloat))
    throw Error(ErrorKind::kUsage, cat(path, ": PNG holds 8- or 16-bit integers; use .exr or .tif for float"));
  if (*format == ImageFormat::kExr && (type == PixelType::kUInt8 || type == PixelType::kUInt16))
    throw Error(ErrorKind::kUsage, cat(path, ": EXR holds half or float pixels"));

  AtomicFile file(path);
  auto out = OIIO::ImageOutput::create(oiioFormatName(*format));
  if (!out) throwIo(path, ": OpenImageIO has no writer for ", imageFormatName(*format));
  OIIO::ImageSpec spec(int(image.width), int(image.height), image.channels, typeDesc(type));
  spec.attribute("oiio:ColorSpace", image.colorSpace);
  // OpenImageIO stamps EXR (capDate) and TIFF files with the current time
  // unless DateTime is set: an empty one keeps reruns byte-identical.
  spec.attribute("DateTime", "");
  if (*format == ImageFormat::kTiff) {
    // TIFF drops custom attributes: keep them as ImageDescription lines.
    std::string description;
    for (const auto& [k, v] : image.metadata) description += k + "=" + v + "\n";
    if (!description.empty()) spec.attribute("ImageDescription", description);
    spec.attribute("compression", "zip");
  } else {
    for (const auto& [k, v] : image.metadata) spec.attribute(k, v);  // strings: PNG drops floats
    if (*format == ImageFormat::kExr) spec.attribute("compression", "zip");
  }
  if (!out->open(file.tempPath(), spec)) throwIo(path, ": cannot write: ", out->geterror());
  Progress progress(sink, "write", 1000);
  std::pair<Progress*, std::int64_t> state(&progress, 0);
  if (!out->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data(), OIIO::AutoStride, OIIO::AutoStride,
                        OIIO::AutoStride, sink ? reportProgress : nullptr, &state))
    throwIo(path, ": cannot write: ", out->geterror());
  if (!out->close()) throwIo(path, ": cannot write: ", out->geterror());
  file.commit();
}

Image readImage(const std::string& path) {
  if (imageFormatFromPath(path) == ImageFormat::kRaw16) return readRaw16(path);
  auto in = OIIO::ImageInput::open(path);
  if (!in) throwIo(path, ": cannot read image: ", OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  Image image;
  image.width = spec.width;
  image.height = spec.height;
  image.channels = spec.nchannels;
  image.storedType = pixelTypeOf(spec.format);
  checkMemory(mulSat(mulSat(std::uint64_t(spec.width), std::uint64_t(spec.height)),
                     std::uint64_t(spec.nchannels) * sizeof(float)),
              cat("reading ", path));
  image.pixels.resize(std::size_t(image.width) * std::size_t(image.height) * std::size_t(image.channels));
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.pixels.data()))
    throwIo(path, ": cannot read image: ", in->geterror());
  for (const auto& p : spec.extra_attribs) {
    const std::string name = p.name().string();
    if (name == "ImageDescription") {
      std::istringstream lines(p.get_string());
      std::string line;
      while (std::getline(lines, line)) {
        const auto eq = line.find('=');
        if (eq != std::string::npos) image.metadata.emplace_back(line.substr(0, eq), line.substr(eq + 1));
      }
    } else if (p.type() == OIIO::TypeDesc::STRING) {
      image.metadata.emplace_back(name, p.get_string());
    }
  }
  in->close();
  return image;
}

}  // namespace proc::io
