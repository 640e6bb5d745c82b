#include "proc/io/height_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "proc/core/error.hpp"
#include "proc/core/format.hpp"
#include "proc/io/raw.hpp"

namespace proc::io {

std::string writeHeightMap(const std::string& path, const Grid<float>& heights, Metadata metadata,
                           const HeightMapWriteOptions& options, ProgressSink* progress, OutputSet* outputs) {
  const std::optional<ImageFormat> format = imageFormatFromPath(path);
  if (!format)
    throw Error(ErrorKind::kUsage, cat(path, ": unknown image format (use ", imageExtensions(), ")"));
  const bool floating = *format == ImageFormat::kExr || (*format == ImageFormat::kTiff && options.bits == 32);
  Image image;
  image.width = heights.width();
  image.height = heights.height();
  image.channels = 1;
  if (options.range && (!floating || options.normaliseFloat)) {
    const double lo = options.range->first, range = options.range->second - lo;
    image.pixels.resize(std::size_t(heights.size()));
    const float* in = heights.data();
    float* out = image.pixels.data();
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, heights.size(), 1 << 16),
                      [&](const tbb::blocked_range<std::int64_t>& r) {
                        for (std::int64_t i = r.begin(); i < r.end(); ++i)
                          out[i] =
                              range > 0 ? float(std::clamp((double(in[i]) - lo) / range, 0.0, 1.0)) : 0.5f;
                      });
    metadata.emplace_back("proc:height_min", shortest(options.range->first));
    metadata.emplace_back("proc:height_max", shortest(options.range->second));
  } else {
    image.pixels.assign(heights.data(), heights.data() + heights.size());
  }
  image.metadata = std::move(metadata);
  if (*format == ImageFormat::kRaw16) {
    RawOptions raw;
    raw.flipVertical = options.rawFlip;
    writeRaw16(path, image, raw, outputs);
    return "16-bit RAW";
  }
  const bool half = *format == ImageFormat::kExr && options.exrHalf;
  const PixelType type = half                 ? PixelType::kHalf
                         : floating           ? PixelType::kFloat
                         : options.bits == 8  ? PixelType::kUInt8
                         : options.bits == 32 ? PixelType::kFloat
                                              : PixelType::kUInt16;
  writeImage(path, image, type, progress, outputs);
  return half       ? cat("half ", imageFormatName(*format))
         : floating ? cat("float ", imageFormatName(*format))
                    : cat(options.bits, "-bit ", imageFormatName(*format));
}

namespace {

// A metadata number: the whole text a finite decimal, else an input error.
double metadataNumber(const std::string& path, const char* key, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(v))
    throwInput(path, ": metadata ", key, " = '", text, "' is not a finite number");
  return v;
}

}  // namespace

HeightMap readHeightMap(const std::string& path, std::optional<double> cellSpacing, ProgressSink* progress) {
  Image img = readImage(path, progress);
  HeightMap out;
  const std::string cell = img.get("proc:cell_size");
  if (!cell.empty()) out.cellSize = metadataNumber(path, "proc:cell_size", cell);
  out.heights = Grid<float>(img.width, img.height, cellSpacing.value_or(out.cellSize.value_or(1.0)));
  double lo = 0.0, range = 1.0;
  const std::string hmin = img.get("proc:height_min"), hmax = img.get("proc:height_max");
  const bool integer = img.storedType == PixelType::kUInt8 || img.storedType == PixelType::kUInt16;
  if (integer && !hmin.empty() && !hmax.empty()) {
    lo = metadataNumber(path, "proc:height_min", hmin);
    range = metadataNumber(path, "proc:height_max", hmax) - lo;
  }
  for (std::int64_t i = 0; i < out.heights.size(); ++i)
    out.heights.data()[i] =
        float(lo + range * double(img.pixels[std::size_t(i) * std::size_t(img.channels)]));
  out.metadata = std::move(img.metadata);
  return out;
}

}  // namespace proc::io
