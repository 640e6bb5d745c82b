// The drawn geometric fractals (Koch curve and snowflake, Heighway dragon,
// Lévy C curve, Sierpiński triangle and carpet, Cantor dust) as 2D paths, and
// their raster: what `proc fractal KIND --svg/-o` writes.
#pragma once
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "proc/core/grid.hpp"
#include "proc/core/types.hpp"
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

struct DimensionCheck {
  double boxCounting = 0;  ///< measured on drawing.points
  double similarity = 0;   ///< the construction's exact dimension
};

/// Box-counting dimension of a drawing at the finest scales its level
/// resolves (base 2 for sierpinski, dragon and levy, else 3; box levels k =
/// max(1, kMax − 3) … kMax with kMax = level, or level/2 for dragon and
/// levy), beside the similarity dimension it estimates. nullopt when kMax < 2.
std::optional<DimensionCheck> checkDimension(std::string_view kind, int level, const Drawing& drawing);

}  // namespace proc::fractal
