#include "proc/io/image.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>

#include <dlfcn.h>
#include <png.h>

#include <cmath>
#include <cstring>
#include <mutex>
#include <thread>

#include "oiio_plugin_api.hpp"
#include "proc/core/enum_names.hpp"
#include "proc/core/error.hpp"
#include "proc/core/input_file.hpp"
#include "proc/core/memory.hpp"
#include "proc/io/atomic_file.hpp"
#include "proc/io/fd_stream.hpp"
#include "proc/io/output_set.hpp"
#include "proc/io/raw.hpp"

namespace proc::io {

namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (auto& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

int typeCode(PixelType t) {
  switch (t) {
    case PixelType::kUInt8: return 0;
    case PixelType::kUInt16: return 1;
    case PixelType::kHalf: return 2;
    default: return 3;
  }
}

PixelType pixelTypeOf(int code) {
  return code == 0   ? PixelType::kUInt8
         : code == 1 ? PixelType::kUInt16
         : code == 2 ? PixelType::kHalf
                     : PixelType::kFloat;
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

namespace {
constexpr auto kImageFormatNames = enumNames<ImageFormat>({{ImageFormat::kPng, "png"},
                                                           {ImageFormat::kExr, "exr"},
                                                           {ImageFormat::kTiff, "tiff"},
                                                           {ImageFormat::kRaw16, "raw16"}});
}  // namespace

std::string_view imageFormatName(ImageFormat value) { return kImageFormatNames.name(value); }

std::string_view imageExtensions() { return ".png, .exr, .tif, .tiff, .r16, .raw"; }

PixelType resolvePixelType(ImageFormat format, PixelType requested) {
  if (requested != PixelType::kAuto) return requested;
  return format == ImageFormat::kExr ? PixelType::kFloat : PixelType::kUInt16;
}

std::uint64_t imageWriteBytes(ImageFormat format, std::int64_t width, std::int64_t height, int channels,
                              PixelType requested) {
  const PixelType type = resolvePixelType(format, requested);
  const std::uint64_t sampleBytes = type == PixelType::kUInt8    ? 1
                                    : type == PixelType::kUInt16 ? 2
                                    : type == PixelType::kHalf   ? 2
                                                                 : 4;
  const std::uint64_t w = std::uint64_t(std::max<std::int64_t>(width, 0));
  const std::uint64_t h = std::uint64_t(std::max<std::int64_t>(height, 0));
  const std::uint64_t c = std::uint64_t(std::max(channels, 0));
  const std::uint64_t storedRow = mulSat(mulSat(w, c), sampleBytes);
  const std::uint64_t stored = mulSat(storedRow, h);
  // What loading OpenImageIO (the plugin and its libraries' static state)
  // allocates: measured 39 MiB of anonymous memory for a 3x3 EXR.
  constexpr std::uint64_t kOiioState = std::uint64_t{40} << 20;
  switch (format) {
    case ImageFormat::kPng: return addSat(mulSat(addSat(storedRow, 1), 6), std::uint64_t{1} << 20);
    case ImageFormat::kRaw16: return mulSat(mulSat(w, h), 2);
    case ImageFormat::kExr: {
      // OpenEXR's ZIP line buffers: 16 rows each, 2 per thread, each held
      // three times (the rows, the compressor's copy, its output).
      const std::uint64_t threads = std::max(1u, std::thread::hardware_concurrency());
      const std::uint64_t buffered = std::min(stored, mulSat(mulSat(storedRow, 16), 2 * threads));
      return addSat(kOiioState, mulSat(buffered, 3));
    }
    case ImageFormat::kTiff: return addSat(kOiioState, mulSat(mulSat(w, c), 4 * 8));
  }
  return 0;
}

namespace {

// --- The OpenImageIO plugin -------------------------------------------------

struct Plugin {
  ProcOiioWrite write = nullptr;
  ProcOiioRead read = nullptr;
  std::string error;
};

#ifdef PROC_OIIO_LINKED
}  // namespace
}  // namespace proc::io
extern "C" const char* proc_oiio_write(const char*, const char*, std::int64_t, std::int64_t, int, int,
                                       const float*, const char*, const char* const*, const char* const*, int,
                                       bool (*)(void*, float), void*);
extern "C" const char* proc_oiio_read(const char*, void*,
                                      float* (*)(void*, std::int64_t, std::int64_t, int, int),
                                      void (*)(void*, const char*, const char*), bool (*)(void*, float),
                                      void*);
namespace proc::io {
namespace {
#endif

const Plugin& plugin() {
  static const Plugin p = [] {
    Plugin r;
#ifdef PROC_OIIO_LINKED
    r.write = proc_oiio_write;
    r.read = proc_oiio_read;
    return r;
#endif
    std::vector<std::string> candidates;
    if (const char* env = std::getenv("PROC_OIIO_PLUGIN")) candidates.push_back(env);
#ifdef PROC_OIIO_PLUGIN_BUILD
    candidates.push_back(PROC_OIIO_PLUGIN_BUILD);
#endif
#ifdef PROC_OIIO_PLUGIN_INSTALL
    candidates.push_back(PROC_OIIO_PLUGIN_INSTALL);
#endif
    candidates.push_back("libproc_oiio.so");
    std::string tried;
    for (const std::string& c : candidates) {
      void* h = dlopen(c.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!h) {
        tried += cat("\n  ", c, ": ", dlerror());
        continue;
      }
      r.write = reinterpret_cast<ProcOiioWrite>(dlsym(h, "proc_oiio_write"));
      r.read = reinterpret_cast<ProcOiioRead>(dlsym(h, "proc_oiio_read"));
      if (r.write && r.read) return r;
      tried += cat("\n  ", c, ": not a libproc OpenImageIO plugin");
    }
    r.error =
        cat("cannot load libproc's OpenImageIO plugin (set PROC_OIIO_PLUGIN to libproc_oiio.so):", tried);
    return r;
  }();
  if (!p.write) throwIo(p.error);
  return p;
}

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

// --- PNG through libpng -----------------------------------------------------

[[noreturn]] void pngError(png_structp png, png_const_charp message) {
  const std::string* path = static_cast<const std::string*>(png_get_error_ptr(png));
  throwIo(*path, ": PNG: ", message);
}
void pngWarning(png_structp, png_const_charp) {}
// Reading decodes bytes already in memory: whatever fails is the file's data.
[[noreturn]] void pngReadError(png_structp png, png_const_charp message) {
  const std::string* path = static_cast<const std::string*>(png_get_error_ptr(png));
  throwInput(*path, ": PNG: ", message);
}

struct PngSource {
  const std::string& bytes;
  std::size_t at = 0;
};
void pngReadBytes(png_structp png, png_bytep out, png_size_t count) {
  auto* src = static_cast<PngSource*>(png_get_io_ptr(png));
  if (count > src->bytes.size() - src->at) png_error(png, "the file ends early (truncated)");
  std::memcpy(out, src->bytes.data() + src->at, count);
  src->at += count;
}

// zlib's deflate expands at most about 1032:1, so a PNG whose pixels (with a
// filter byte per row) are over 1100 times its file size lies about its size
// (and an EXR: its other codecs expand less).
constexpr std::uint64_t kMaxPngExpansion = 1100;

struct PngWrite {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~PngWrite() { png_destroy_write_struct(&png, &info); }
};
struct PngRead {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~PngRead() { png_destroy_read_struct(&png, &info, nullptr); }
};
struct CFile {
  FILE* f = nullptr;
  ~CFile() {
    if (f) std::fclose(f);
  }
};

void writePng(const std::string& path, int fd, const Image& image, PixelType type, ProgressSink* sink) {
  if (image.channels < 1 || image.channels > 4)
    throw Error(ErrorKind::kUsage, cat(path, ": PNG holds 1 to 4 channels"));
  if (image.width > 0x7FFFFFFF || image.height > 0x7FFFFFFF) throwInput(path, ": image too large for PNG");
  // libpng writes through us, so a failed write(2) (a full disk) stops it
  // with its errno instead of being dropped by an unchecked fwrite.
  FdOStream out(fd, path);
  PngWrite w;
  w.png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, const_cast<std::string*>(&path), pngError, pngWarning);
  if (!w.png) throwIo(path, ": PNG: out of memory");
  w.info = png_create_info_struct(w.png);
  png_set_write_fn(
      w.png, &out,
      [](png_structp png, png_bytep data, png_size_t size) {
        auto* stream = static_cast<FdOStream*>(png_get_io_ptr(png));
        if (!stream->write(reinterpret_cast<const char*>(data), std::streamsize(size))) stream->check();
      },
      [](png_structp png) { static_cast<FdOStream*>(png_get_io_ptr(png))->flush(); });
  const bool sixteen = type == PixelType::kUInt16;
  const int colorType = image.channels == 1   ? PNG_COLOR_TYPE_GRAY
                        : image.channels == 2 ? PNG_COLOR_TYPE_GRAY_ALPHA
                        : image.channels == 3 ? PNG_COLOR_TYPE_RGB
                                              : PNG_COLOR_TYPE_RGB_ALPHA;
  png_set_IHDR(w.png, w.info, png_uint_32(image.width), png_uint_32(image.height), sixteen ? 16 : 8,
               colorType, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  // zlib level 2 and the SUB filter alone: about 15% larger than the
  // defaults (level 6, adaptive filters) at under half the time.
  png_set_compression_level(w.png, 2);
  png_set_filter(w.png, 0, PNG_FILTER_SUB);
  if (image.colorSpace == "sRGB")
    png_set_sRGB(w.png, w.info, PNG_sRGB_INTENT_PERCEPTUAL);
  else
    png_set_gAMA(w.png, w.info, 1.0);
  std::vector<png_text> texts;
  for (const auto& [key, value] : image.metadata) {
    if (key == "compression") continue;  // EXR's and TIFF's, not metadata
    png_text t{};
    // tEXt is Latin-1: a value with UTF-8 (a command line, a path) is iTXt.
    const bool ascii = std::all_of(value.begin(), value.end(), [](char c) { return (c & 0x80) == 0; });
    t.compression = ascii ? PNG_TEXT_COMPRESSION_NONE : PNG_ITXT_COMPRESSION_NONE;
    t.key = const_cast<char*>(key.c_str());
    t.text = const_cast<char*>(value.c_str());
    if (ascii)
      t.text_length = value.size();
    else
      t.itxt_length = value.size();
    texts.push_back(t);
  }
  if (!texts.empty()) png_set_text(w.png, w.info, texts.data(), int(texts.size()));
  png_write_info(w.png, w.info);
  if (sixteen) png_set_swap(w.png);  // our rows are little-endian
  const std::size_t rowValues = std::size_t(image.width) * std::size_t(image.channels);
  std::vector<std::uint8_t> row(rowValues * (sixteen ? 2 : 1));
  Progress progress(sink, "write", image.height);
  const float scale = sixteen ? 65535.0f : 255.0f;
  for (std::int64_t y = 0; y < image.height; ++y) {
    if (!image.bytes.empty()) {
      png_write_row(w.png, image.bytes.data() + std::size_t(y) * rowValues);
      progress.advance();
      continue;
    }
    const float* src = image.pixels.data() + std::size_t(y) * rowValues;
    if (sixteen) {
      auto* dst = reinterpret_cast<std::uint16_t*>(row.data());
      for (std::size_t i = 0; i < rowValues; ++i) {
        const float v = std::isnan(src[i]) ? 0.0f : std::clamp(src[i], 0.0f, 1.0f);
        dst[i] = static_cast<std::uint16_t>(v * scale + 0.5f);
      }
    } else {
      for (std::size_t i = 0; i < rowValues; ++i) {
        const float v = std::isnan(src[i]) ? 0.0f : std::clamp(src[i], 0.0f, 1.0f);
        row[i] = static_cast<std::uint8_t>(v * scale + 0.5f);
      }
    }
    png_write_row(w.png, row.data());
    progress.advance();
  }
  png_write_end(w.png, nullptr);
  out.check();
}

// libpng allocates (and clears) each chunk at its declared length before it
// reads it: a 60-byte file declaring a 2 GB tEXt chunk cost 2 GB and 7 s
// (found by fuzz_mesh). So the chunk lengths are walked here first, and each
// chunk must fit in what is left of the file. The walk stops at IEND; what
// follows it, or a file that ends between chunks, is libpng's to judge.
void checkPngChunks(const std::string& path, const std::string& bytes) {
  std::size_t p = 8;  // past the signature (libpng checks it)
  while (bytes.size() - std::min(bytes.size(), p) >= 8) {
    const auto* b = reinterpret_cast<const unsigned char*>(bytes.data()) + p;
    const std::uint64_t length = (std::uint64_t(b[0]) << 24) | (std::uint64_t(b[1]) << 16) |
                                 (std::uint64_t(b[2]) << 8) | std::uint64_t(b[3]);
    std::string type(bytes, p + 4, 4);
    for (char& c : type)
      if (!std::isalpha(static_cast<unsigned char>(c))) c = '?';
    const std::uint64_t left = bytes.size() - p - 8;
    if (length > left || left - length < 4)
      throwInput(path, ": PNG: the ", type, " chunk at byte ", p, " claims ", length,
                 " bytes, more than the ", left, " left in the file (truncated or forged)");
    if (type == "IEND") return;
    p += std::size_t(length) + 12;
  }
}

Image readPng(const std::string& path, ProgressSink* sink) {
  const std::string bytes = readInputFile(path);
  PngSource source{bytes};
  PngRead r;
  r.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, const_cast<std::string*>(&path), pngReadError,
                                 pngWarning);
  if (!r.png) throwIo(path, ": PNG: out of memory");
  r.info = png_create_info_struct(r.png);
  png_set_read_fn(r.png, &source, pngReadBytes);
  checkPngChunks(path, bytes);
  png_read_info(r.png, r.info);
  {
    // What the header claims, checked against the file before any decoding.
    const std::uint64_t w = png_get_image_width(r.png, r.info), h = png_get_image_height(r.png, r.info);
    const std::uint64_t rowBytes = png_get_rowbytes(r.png, r.info);
    const std::uint64_t data = mulSat(addSat(rowBytes, 1), h);
    if (data > addSat(mulSat(bytes.size(), kMaxPngExpansion), 4096))
      throwInput(path, ": the PNG header claims ", w, "x", h, " pixels (", formatBytes(data),
                 " of image data), more than its ", bytes.size(), " bytes can hold (truncated or forged)");
  }
  png_set_expand(r.png);  // palette → RGB, gray < 8 bits → 8, tRNS → alpha
  png_set_swap(r.png);    // 16-bit samples little-endian
  png_read_update_info(r.png, r.info);
  Image image;
  image.width = png_get_image_width(r.png, r.info);
  image.height = png_get_image_height(r.png, r.info);
  image.channels = png_get_channels(r.png, r.info);
  const int depth = png_get_bit_depth(r.png, r.info);
  image.storedType = depth == 16 ? PixelType::kUInt16 : PixelType::kUInt8;
  checkMemory(mulSat(mulSat(std::uint64_t(image.width), std::uint64_t(image.height)),
                     std::uint64_t(image.channels) * sizeof(float)),
              cat("reading ", path));
  const std::size_t rowValues = std::size_t(image.width) * std::size_t(image.channels);
  image.pixels.resize(rowValues * std::size_t(image.height));
  std::vector<std::uint8_t> row(png_get_rowbytes(r.png, r.info));
  const float inv = depth == 16 ? 1.0f / 65535.0f : 1.0f / 255.0f;
  Progress progress(sink, "read image", image.height);
  for (std::int64_t y = 0; y < image.height; ++y) {
    png_read_row(r.png, row.data(), nullptr);
    progress.advance();
    float* dst = image.pixels.data() + std::size_t(y) * rowValues;
    if (depth == 16) {
      const auto* src = reinterpret_cast<const std::uint16_t*>(row.data());
      for (std::size_t i = 0; i < rowValues; ++i) dst[i] = float(src[i]) * inv;
    } else {
      for (std::size_t i = 0; i < rowValues; ++i) dst[i] = float(row[i]) * inv;
    }
  }
  png_read_end(r.png, r.info);
  png_textp texts = nullptr;
  int count = 0;
  png_get_text(r.png, r.info, &texts, &count);
  for (int i = 0; i < count; ++i)
    image.metadata.emplace_back(
        texts[i].key,
        std::string(texts[i].text, texts[i].compression >= PNG_ITXT_COMPRESSION_NONE ? texts[i].itxt_length
                                                                                     : texts[i].text_length));
  // sRGB when marked so, or when an 8-bit file says nothing (most 8-bit
  // pictures are sRGB); linear with gAMA 1.0 (ours) or 16-bit without marks.
  int intent = 0;
  double gamma = 0;
  const bool srgbChunk = png_get_sRGB(r.png, r.info, &intent) != 0;
  const bool gammaChunk = png_get_gAMA(r.png, r.info, &gamma) != 0;
  image.colorSpace = srgbChunk || (!gammaChunk && depth == 8) || (gammaChunk && std::abs(gamma - 1.0) > 0.01)
                         ? "sRGB"
                         : "Linear";
  return image;
}

}  // namespace

void checkCompression(ImageFormat format, std::string_view compression) {
  const std::size_t colon = compression.find(':');
  const std::string_view name = compression.substr(0, colon);
  const std::string_view level = colon == std::string_view::npos ? "" : compression.substr(colon + 1);
  const bool levelled = name == "zip" || name == "zips" || name == "dwaa" || name == "dwab";
  std::vector<std::string_view> names;
  switch (format) {
    case ImageFormat::kExr:
      names = {"none", "rle", "zips", "zip", "piz", "pxr24", "b44", "b44a", "dwaa", "dwab"};
      break;
    case ImageFormat::kTiff: names = {"none", "lzw", "zip", "packbits"}; break;
    case ImageFormat::kPng:
    case ImageFormat::kRaw16: names = {}; break;
  }
  std::string list;
  for (std::string_view n : names) list += cat(list.empty() ? "" : ", ", n);
  if (names.empty())
    throw Error(ErrorKind::kUsage, cat("--compression ", compression, ": ", imageFormatName(format),
                                       " has no compression choice (only .exr and .tif do)"));
  if (std::find(names.begin(), names.end(), name) == names.end())
    throw Error(ErrorKind::kUsage, cat("--compression ", compression, ": ", imageFormatName(format),
                                       " takes ", list, didYouMean(name, names)));
  if (colon != std::string_view::npos) {
    const bool digits =
        !level.empty() && level.size() <= 4 && level.find_first_not_of("0123456789") == level.npos;
    const int n = digits ? std::stoi(std::string(level)) : -1;
    const bool ok = format == ImageFormat::kExr && levelled &&
                    (name.starts_with("zip") ? n >= 1 && n <= 9 : n >= 1 && n <= 1000);
    if (!ok)
      throw Error(ErrorKind::kUsage,
                  cat("--compression ", compression,
                      ": a level is for EXR zip and zips (1 … 9) and dwaa and dwab (1 … 1000)"));
  }
}

void writeImage(const std::string& path, const Image& image, PixelType requested, ProgressSink* sink,
                OutputSet* outputs) {
  const auto format = imageFormatFromPath(path);
  if (!format)
    throw Error(ErrorKind::kUsage, cat(path, ": unknown image format (use ", imageExtensions(), ")"));
  const bool byteImage = !image.bytes.empty();
  if (byteImage) {
    PROC_CHECK(image.bytes.size() == std::size_t(image.width * image.height * image.channels));
    if (imageFormatFromPath(path) != ImageFormat::kPng ||
        (requested != PixelType::kAuto && requested != PixelType::kUInt8))
      throwInternal(path, ": 8-bit byte images are written as 8-bit PNG only");
  } else {
    PROC_CHECK(image.pixels.size() == std::size_t(image.width * image.height * image.channels));
  }
  const PixelType type = byteImage ? PixelType::kUInt8 : resolvePixelType(*format, requested);
  checkMemory(addSat(byteImage ? image.bytes.size() : mulSat(image.pixels.size(), sizeof(float)),
                     imageWriteBytes(*format, image.width, image.height, image.channels, type)),
              cat("writing ", path));
  if (*format == ImageFormat::kRaw16) {
    if (type != PixelType::kUInt16 || image.channels != 1)
      throw Error(ErrorKind::kUsage, cat(path, ": RAW holds one 16-bit channel only"));
    writeRaw16(path, image, {}, outputs);
    return;
  }
  if (*format == ImageFormat::kPng && (type == PixelType::kHalf || type == PixelType::kFloat))
    throw Error(ErrorKind::kUsage,
                cat(path, ": PNG holds 8- or 16-bit integers; use .exr or .tif for float"));
  if (*format == ImageFormat::kExr && (type == PixelType::kUInt8 || type == PixelType::kUInt16))
    throw Error(ErrorKind::kUsage, cat(path, ": EXR holds half or float pixels"));
  if (*format == ImageFormat::kExr || *format == ImageFormat::kTiff)
    for (const auto& [k, v] : image.metadata)
      if (k == "compression") {
        checkCompression(*format, v);
        if (*format == ImageFormat::kExr && v.starts_with("dwa") && image.channels < 3)
          throw Error(
              ErrorKind::kUsage,
              cat(path, ": --compression ", v, ": DWA compresses colour (RGB) only; OpenImageIO writes a ",
                  image.channels, "-channel image as zip (use zip, piz or pxr24)"));
      }
  if (type == PixelType::kHalf) {
    // A half holds ±65504: beyond it a value would be written as infinity.
    float worst = 0.0f;
    for (const float v : image.pixels) worst = std::max(worst, std::abs(v));
    if (worst > kHalfMax)
      throwInput(path, ": a value of magnitude ", shortest(double(worst)),
                 " does not fit a half float (±65504): write float (--bits 32)");
  }

  OutputSet local;
  OutputSet& set = outputSetOr(outputs, local);
  if (*format == ImageFormat::kPng) {
    writePng(path, set.add(path, TempAccess::kDescriptor).fd(), image, type, sink);
    if (!outputs) local.commit();
    return;
  }
  const Plugin& p = plugin();
  // OpenImageIO opens its files by name: a named temporary.
  AtomicFile& file = set.add(path, TempAccess::kPath);
  std::vector<const char*> keys, values;
  for (const auto& [k, v] : image.metadata) keys.push_back(k.c_str()), values.push_back(v.c_str());
  Progress progress(sink, "write", 1000);
  std::pair<Progress*, std::int64_t> state(&progress, 0);
  if (const char* err =
          p.write(file.tempPath().c_str(), oiioFormatName(*format), image.width, image.height, image.channels,
                  typeCode(type), image.pixels.data(), image.colorSpace.c_str(), keys.data(), values.data(),
                  int(keys.size()), sink ? reportProgress : nullptr, &state))
    throwIo(path, ": ", err);
  if (!outputs) local.commit();
}

namespace {
struct ReadContext {
  Image* image;
  std::string path;
  std::string error;
  ErrorKind kind = ErrorKind::kIo;
};
float* allocatePixels(void* ctx, std::int64_t w, std::int64_t h, int channels, int storedType) {
  auto* c = static_cast<ReadContext*>(ctx);
  try {
    checkMemory(mulSat(mulSat(std::uint64_t(w), std::uint64_t(h)), std::uint64_t(channels) * sizeof(float)),
                cat("reading ", c->path));
    c->image->width = w, c->image->height = h, c->image->channels = channels;
    c->image->storedType = pixelTypeOf(storedType);
    c->image->pixels.resize(std::size_t(w) * std::size_t(h) * std::size_t(channels));
    return c->image->pixels.data();
  } catch (const Error& e) {
    c->error = e.what(), c->kind = e.kind();
  } catch (const std::bad_alloc&) {
    c->error = cat(c->path, ": out of memory"), c->kind = ErrorKind::kLimit;
  }
  return nullptr;
}
void addMeta(void* ctx, const char* key, const char* value) {
  static_cast<ReadContext*>(ctx)->image->metadata.emplace_back(key, value);
}

// OpenEXR allocates each header attribute at the size the file claims before
// it finds the file too short (a 468-byte file claiming a huge attribute took
// seconds and hundreds of MB): the attribute sizes are walked here first and
// each must fit in what is left of the file. OpenEXR reads a fixed-size
// attribute (compression, box2i, …) and a channel list by their own layout,
// not by the declared size, so a size that disagrees with the layout would
// let the two walks part ways (an 807-byte file whose "compression" declared
// 245 bytes then reached a string claiming 2 GB: found by fuzz_mesh); such a
// size is refused, as is a preview image larger than the file, and a data
// window whose pixels could not come from the file (a 767-byte file claiming
// 655356×6 pixels cost 0.7 s and 147 MB, over 2 s under ASan: fuzz_mesh).
// Only the first MiB is walked; attributes past it are left to OpenEXR.
std::optional<std::uint64_t> exrFixedSize(std::string_view type) {
  static constexpr std::pair<std::string_view, std::uint64_t> kSizes[] = {{"box2i", 16},
                                                                          {"box2f", 16},
                                                                          {"compression", 1},
                                                                          {"lineOrder", 1},
                                                                          {"envmap", 1},
                                                                          {"deepImageState", 1},
                                                                          {"float", 4},
                                                                          {"double", 8},
                                                                          {"int", 4},
                                                                          {"v2i", 8},
                                                                          {"v2f", 8},
                                                                          {"v2d", 16},
                                                                          {"v3i", 12},
                                                                          {"v3f", 12},
                                                                          {"v3d", 24},
                                                                          {"m33f", 36},
                                                                          {"m33d", 72},
                                                                          {"m44f", 64},
                                                                          {"m44d", 128},
                                                                          {"rational", 8},
                                                                          {"timecode", 8},
                                                                          {"keycode", 28},
                                                                          {"chromaticities", 32},
                                                                          {"tiledesc", 9}};
  for (const auto& [name, size] : kSizes)
    if (name == type) return size;
  return std::nullopt;
}

void checkExrHeader(const std::string& path, std::uint64_t fileSize) {
  std::ifstream in(path, std::ios::binary);
  std::string head(std::size_t(std::min<std::uint64_t>(fileSize, std::uint64_t{1} << 20)), '\0');
  in.read(head.data(), std::streamsize(head.size()));
  head.resize(std::size_t(in.gcount()));
  auto bad = [&](const std::string& why) { throwInput(path, ": not a valid OpenEXR file (", why, ")"); };
  if (head.size() < 8 || head.compare(0, 4, "\x76\x2f\x31\x01") != 0) bad("no OpenEXR magic number");
  const bool multipart = (static_cast<unsigned char>(head[5]) & 0x10) != 0;
  std::size_t p = 8;
  auto cstring = [&](std::size_t at,
                     std::size_t limit) -> std::optional<std::size_t> {  // none: past the buffer
    const std::size_t end = head.find('\0', at);
    if (end == std::string::npos) return std::nullopt;
    if (end - at > limit) bad("an attribute name longer than 255 characters");
    return end - at;
  };
  auto int32 = [&](std::size_t at) {
    std::int32_t v = 0;
    std::memcpy(&v, head.data() + at, 4);
    return v;
  };
  std::uint64_t pixels = 0, pixelBytes = 0;  // of the header being walked
  for (int parts = 0; parts < 1 << 16; ++parts) {
    while (true) {
      const auto name = cstring(p, 255);
      if (!name) return;
      std::string attribute = head.substr(p, std::min<std::size_t>(*name, 40));  // for messages: one line
      for (char& c : attribute)
        if (!std::isprint(static_cast<unsigned char>(c))) c = '?';
      p += *name + 1;
      if (*name == 0) {  // end of this header: its pixels must fit the file
        // zlib's deflate expands at most about 1032:1, the other codecs less.
        const std::uint64_t data = mulSat(pixels, pixelBytes);
        if (data > addSat(mulSat(fileSize, kMaxPngExpansion), 4096))
          bad(cat("its data window claims ", formatBytes(data), " of pixels, more than its ", fileSize,
                  " bytes can hold (truncated or forged)"));
        pixels = 0;
        break;
      }
      const auto type = cstring(p, 255);
      if (!type) return;
      const std::string typeName = head.substr(p, *type);
      p += *type + 1;
      if (p + 4 > head.size()) return;
      const std::int32_t size = int32(p);
      p += 4;
      if (size < 0 || std::uint64_t(size) > fileSize - std::min<std::uint64_t>(fileSize, p))
        bad(cat("an attribute of ", size, " bytes in a file of ", fileSize));
      const auto fixed = exrFixedSize(typeName);
      if (fixed && std::uint64_t(size) != *fixed)
        bad(cat("attribute '", attribute, "' of type ", typeName, " declares ", size, " bytes; the type has ",
                *fixed));
      if (p + std::size_t(size) <= head.size()) {
        if (typeName == "chlist") {  // channels: name, 16 bytes, …, an empty name
          std::size_t q = p;
          pixelBytes = 0;
          while (q < p + std::size_t(size) && head[q] != '\0') {
            const auto channel = cstring(q, 255);
            if (!channel) break;
            q += *channel + 1;
            if (q + 4 <= head.size()) pixelBytes += int32(q) == 1 ? 2 : 4;  // half, else uint / float
            q += 16;
          }
          if (q + 1 != p + std::size_t(size))
            bad(cat("attribute '", attribute, "': its channel list does not fill its ", size, " bytes"));
        } else if (typeName == "box2i" && attribute == "dataWindow") {
          const std::int64_t x0 = int32(p), y0 = int32(p + 4), x1 = int32(p + 8), y1 = int32(p + 12);
          pixels = x1 >= x0 && y1 >= y0 ? std::uint64_t(x1 - x0 + 1) * std::uint64_t(y1 - y0 + 1) : 0;
        } else if (typeName == "preview" && size >= 8) {
          const std::uint64_t w = std::uint32_t(int32(p)), h = std::uint32_t(int32(p + 4));
          if (8 + 4 * w * h != std::uint64_t(size))
            bad(cat("a ", w, "x", h, " preview image in an attribute of ", size, " bytes"));
        }
      }
      p += std::size_t(size);
      if (p >= head.size()) return;
    }
    // A multi-part file's headers end with an empty header (a lone NUL).
    if (!multipart || p >= head.size() || head[p] == '\0') return;
  }
}

}  // namespace

Image readImage(const std::string& path, ProgressSink* sink) {
  const auto format = imageFormatFromPath(path);
  if (format == ImageFormat::kRaw16) return readRaw16(path);
  if (format == ImageFormat::kPng) return readPng(path, sink);
  // OpenImageIO opens by name: the name is checked first (a regular file).
  const std::uint64_t size = checkInputFile(path);
  if (format == ImageFormat::kExr) checkExrHeader(path, size);
  Image image;
  ReadContext ctx{&image, path, {}};
  Progress progress(sink, "read image", 1000);
  std::pair<Progress*, std::int64_t> state(&progress, 0);
  const char* err =
      plugin().read(path.c_str(), &ctx, allocatePixels, addMeta, sink ? reportProgress : nullptr, &state);
  if (!ctx.error.empty()) throw Error(ctx.kind, ctx.error);
  // The file was there and readable a moment ago: a failure is its content.
  if (err) throwInput(path, ": ", err);
  return image;
}

}  // namespace proc::io
