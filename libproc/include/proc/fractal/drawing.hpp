// The drawn geometric fractals (Koch curve and snowflake, Heighway dragon,
// Lévy C curve, Sierpiński triangle and carpet, Cantor dust) as 2D paths, and
// their raster: what `proc fractal KIND --svg/-o` writes.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "proc/core/grid.hpp"
#include "proc/core/types.hpp"
#include "proc/fractal/geometric.hpp"
#include "proc/mesh/path2d.hpp"

namespace proc::fractal {

/// A polyline, or a closed polygon (counter-clockwise) when filled; width 0
/// (the hairline) and black.
using DrawnPath = mesh::Path2D;

struct Drawing {
  std::vector<DrawnPath> paths;
  /// The points box counting and the raster's framing use: a curve sampled
  /// twice per segment (samplePolyline), or every polygon's corners.
  std::vector<dvec2> points;
};

/// The construction of `kind` ("koch", "snowflake", "dragon", "levy",
/// "sierpinski", "carpet", "cantor") at `level`: one polyline, or one filled
/// path per triangle / square (corners counter-clockwise). nullopt for any
/// other kind. Cost and limits: those of the constructions in geometric.hpp.
std::optional<Drawing> drawGeometric(std::string_view kind, int level);

/// A width × height grey raster of the drawing, 1 (white) background and 0
/// where drawn, out(x, y) with y down: the bounds of drawing.points fill 96 %
/// of the limiting side, centred; polylines are stepped at half a pixel,
/// filled paths sampled at half-pixel steps over their bounding box (a point
/// counts as inside within 1e-12 of an edge). Cost: pixels covered × 4, serial.
/// drawing.points must not be empty.
Grid<float> rasterise(const Drawing& drawing, std::int64_t width, std::int64_t height);

/// How checkDimension chooses its scales. The defaults are what the CLI
/// reports; bench/dimension_study varies them.
struct DimensionOptions {
  /// The smallest box is at least this many times the construction's finest
  /// detail (shortest segment or polygon edge): below a few segment lengths a
  /// prefractal looks like its straight pieces (dimension 1), not the fractal.
  double margin = 3;
  /// The largest box is this fraction of the drawing's extent (larger side of
  /// its bounding box): above it a handful of boxes cover everything.
  double largest = 0.25;
  int sizesPerPeriod = 8;                   ///< box sizes per factor of the construction's ratio
  int offsets = 64;                         ///< grid shifts per box size, at most (see boxCountingDimension)
  GridOffsets reduce = GridOffsets::kMean;  ///< how the shifts' counts combine
};

struct DimensionCheck {
  /// Box counting on the drawing's exact geometry (boxCountingDimension of
  /// drawing.paths) over the scales the level resolves.
  double boxCounting = 0;
  double similarity = 0;     ///< the construction's exact dimension
  double standardError = 0;  ///< of the fitted dimension (boxCountingDimension says how)
  double confidence = 0;     ///< 95 % half-width (boxCountingDimension says how)
  double boxMin = 0;         ///< smallest box size fitted, in drawing units
  double boxMax = 0;         ///< largest
  double finestDetail = 0;   ///< shortest segment or polygon edge of the drawing
  int scales = 0;            ///< box sizes fitted
  int shiftsMin = 0;         ///< grid shifts per size: fewest (finest sizes) …
  int shiftsMax = 0;         ///< … most (coarsest)
  double logLogSlope = 0;    ///< the plain log-log slope over the same counts
  std::string model;         ///< the fit boxCounting comes from (boxCountingDimension)
  int periods = 0;           ///< factors of the construction's ratio between boxMin and boxMax
};

/// Box-counting dimension of a drawing over the scales its level resolves,
/// beside the similarity dimension it estimates. The box sizes span a whole
/// number of factors b of the construction's ratio (b = 3 for koch,
/// snowflake, carpet and cantor, 2 for sierpinski, dragon and levy, whose
/// ratio 1/√2 turns the pieces by 45°): boxMax = largest × extent, boxMin =
/// boxMax / b^m with m the largest whole number keeping boxMin ≥ margin ×
/// finestDetail; sizesPerPeriod·m + 1 sizes evenly spaced in log, a whole
/// number of the log-periodic ripples a self-similar set's counts have. The
/// geometry is exact, so no raster pixel limits the scales (`level` is not
/// read: the drawing's own finest detail is). nullopt when not even one
/// factor b fits (m < 1) or kind is not drawn. Throws Error(kInput) for
/// options out of range. Measured (docs/STABILITY.md): Koch 5 … 9, the
/// snowflake, the carpet from level 5, the triangle and the dust fall within
/// their intervals; the dragon and Lévy curve read low (a fractal boundary
/// term the fit lacks). Cost: scales ×
/// shifts counts, each walking the boxes the set meets (bench/dimension_study
/// and docs/PERFORMANCE.md have the times).
std::optional<DimensionCheck> checkDimension(std::string_view kind, int level, const Drawing& drawing,
                                             const DimensionOptions& options = {});

}  // namespace proc::fractal
