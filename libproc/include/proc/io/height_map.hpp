// Height maps (and the other one-channel maps written the same way: bump,
// slope, curvature) in every image format, with the metadata convention that
// lets a reader get world heights back:
//   - float formats (EXR; TIFF with 32 bits) store the values themselves;
//   - integer formats (PNG, TIFF 8/16-bit, RAW r16) store (v − lo)/(hi − lo)
//     clamped to [0, 1] and record lo, hi as proc:height_min / proc:height_max
//     (shortest round-trip decimals);
//   - proc:cell_size, proc:seed and the generator's parameters are the
//     caller's metadata, written as given.
#pragma once

#include <optional>
#include <string>
#include <utility>

#include "proc/core/grid.hpp"
#include "proc/core/progress.hpp"
#include "proc/io/image.hpp"

namespace proc::io {

struct HeightMapWriteOptions {
  /// Bits per sample of PNG/TIFF: 8 or 16, or 32 = float TIFF (PNG cannot
  /// hold 32: writeImage's usage error). EXR is always float, RAW always 16.
  int bits = 16;
  /// EXR only: half floats (11 significant bits, ±65504; a value beyond is
  /// refused) instead of float.
  bool exrHalf = false;
  /// RAW only: bottom row first (Unity's orientation).
  bool rawFlip = false;
  /// World range mapped to [0, 1] in integer formats. Without one, integer
  /// formats get the values as they are (the caller has normalised them) and
  /// no height range is recorded.
  std::optional<std::pair<double, double>> range;
  /// Store the normalised value in float formats too (bump maps); needs
  /// `range`, and then records the range in every format.
  bool normaliseFloat = false;
};

/// Writes a one-channel grid (out[y * width + x], row 0 at the top)
/// atomically as `path`'s extension says, normalising as above: v ↦
/// float(clamp((double(v) − lo)/(hi − lo), 0, 1)), or 0.5 everywhere when hi
/// ≤ lo. Appends proc:height_min / proc:height_max to `metadata` when it
/// normalises. Returns what was written, for reports: "16-bit PNG", "float
/// EXR", "16-bit RAW" …. Costs one pass over the grid (parallel) plus the
/// encoder. Throws Error(kUsage) for an unknown extension or a pixel type the
/// format cannot hold, Error(kIo) on write failure. With `outputs`, the file
/// (and a RAW's sidecar) is committed with the run's other outputs.
std::string writeHeightMap(const std::string& path, const Grid<float>& heights, Metadata metadata,
                           const HeightMapWriteOptions& options = {}, ProgressSink* progress = nullptr,
                           OutputSet* outputs = nullptr);

struct HeightMap {
  Grid<float> heights;             ///< world heights, row 0 at the top
  std::optional<double> cellSize;  ///< proc:cell_size, when the file has it
  Metadata metadata;               ///< everything the file carries
};

/// Reads any image readImage reads (RAW with its sidecar) as heights: the
/// first channel; a file stored as 8- or 16-bit integers that has both
/// proc:height_min and proc:height_max gets lo + (hi − lo)·v back, any other
/// file its values as stored. The grid's cell spacing is `cellSpacing` if
/// given, else proc:cell_size, else 1. Throws what readImage throws, and
/// Error(kInput) for a height range or cell size that is not a finite number.
HeightMap readHeightMap(const std::string& path, std::optional<double> cellSpacing = std::nullopt,
                        ProgressSink* progress = nullptr);

}  // namespace proc::io
