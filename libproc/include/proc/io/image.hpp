// Images through OpenImageIO: PNG (8/16-bit), EXR (half/float), TIFF
// (8/16-bit, float), and our own headerless RAW 16-bit (raw.hpp). Pixels are
// float, channels interleaved, row 0 at the top: pixels[(y * width + x) *
// channels + c]. Integer formats store values in [0, 1] (clamped, rounded to
// nearest) and are always linear, never sRGB-encoded.
//
// Metadata: inputs only (version, seed, parameters) as string key/value
// pairs: EXR and PNG attributes, TIFF's ImageDescription ("key=value" lines),
// the RAW sidecar. The key "compression" is, as in OpenImageIO's ImageSpec,
// not metadata but how EXR and TIFF pixels are compressed (default zip;
// checkCompression lists the choices); PNG and RAW ignore it, and readImage
// reports the one an EXR or TIFF file uses under that key.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "proc/core/progress.hpp"

namespace proc::io {

class OutputSet;

enum class ImageFormat { kPng, kExr, kTiff, kRaw16 };
enum class PixelType { kAuto, kUInt8, kUInt16, kHalf, kFloat };

using Metadata = std::vector<std::pair<std::string, std::string>>;

struct Image {
  std::int64_t width = 0;
  std::int64_t height = 0;
  int channels = 0;
  std::vector<float> pixels;
  /// Alternatively 8-bit codes (interleaved, already encoded: sRGB or
  /// linear as colorSpace says), used instead of `pixels` when not empty —
  /// PNG only. A quarter of the memory of float pixels, and no conversion.
  std::vector<std::uint8_t> bytes;
  Metadata metadata;
  PixelType storedType = PixelType::kAuto;  ///< pixel type found in the file (readImage)
  /// "Linear" (data: heights, normals) or "sRGB" (colour for display, 8/16-bit only).
  std::string colorSpace = "Linear";

  /// Metadata value or "" if absent.
  std::string get(std::string_view key) const;
};

/// Format by extension: .png, .exr, .tif/.tiff, .r16/.raw (case-insensitive).
std::optional<ImageFormat> imageFormatFromPath(const std::string& path);
std::string_view imageFormatName(ImageFormat format);
/// The extensions writeImage accepts, for error messages.
std::string_view imageExtensions();

/// Throws Error(kUsage) unless `compression` is one `format` can write: EXR
/// none, rle, zips, zip, piz, pxr24, b44, b44a, dwaa, dwab (zip, zips, dwaa
/// and dwab also with a level, "dwaa:45"); TIFF none, lzw, zip, packbits.
/// PNG and RAW take none (PNG is always deflated).
void checkCompression(ImageFormat format, std::string_view compression);

/// The largest finite half float: a kHalf write refuses larger magnitudes
/// (they would become infinities).
inline constexpr float kHalfMax = 65504.0f;

/// kAuto resolves to: PNG/TIFF/RAW → uint16, EXR → float.
PixelType resolvePixelType(ImageFormat format, PixelType requested);

/// Bytes writeImage allocates beyond the image itself to write a width ×
/// height × channels image as `format` with pixel type `type` (kAuto as
/// resolvePixelType says), for estimates made before the image exists:
///   - PNG: libpng's rows (about 6 rows of the stored width) and zlib, 1 MiB;
///   - RAW: the 16-bit copy of the samples (2 bytes each);
///   - EXR: OpenImageIO's own state once loaded (40 MiB) and OpenEXR's line
///     buffers: 3 × 16 rows per buffer, 2 buffers per hardware thread, at
///     most 3 × the stored image (measured 2.5 × for a 10^6 × 16 map: the
///     cost of thin, wide images);
///   - TIFF: OpenImageIO's state and 8 float rows (strips, conversion).
/// Saturates instead of overflowing. writeImage checks the image plus this
/// against the memory limit before it writes.
std::uint64_t imageWriteBytes(ImageFormat format, std::int64_t width, std::int64_t height, int channels,
                              PixelType type = PixelType::kAuto);

/// Writes atomically (temp file + rename), every write checked: into
/// `outputs` (committed with the run's other outputs) if given, else
/// committed at once. Throws Error(kUsage) for an unknown extension or a
/// pixel type the format cannot hold (PNG float, RAW other than 16-bit or
/// more than one channel), Error(kIo) on failure (e.g. a full disk), and
/// the memory-limit error of checkMemory when the image's pixels plus
/// imageWriteBytes exceed it (before anything is written); Error(kInput)
/// for a kHalf image with a value beyond ±kHalfMax.
void writeImage(const std::string& path, const Image& image, PixelType type = PixelType::kAuto,
                ProgressSink* progress = nullptr, OutputSet* outputs = nullptr);

/// Reads any format OpenImageIO knows, plus RAW (with its sidecar);
/// `progress` sees stage "read image" as the rows are decoded (PNG, and what
/// OpenImageIO reads).
Image readImage(const std::string& path, ProgressSink* progress = nullptr);

}  // namespace proc::io
