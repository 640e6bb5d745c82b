// Geometric fractals, exact: the curves and dusts of the classical
// constructions as polylines and polygons, the solid ones as welded meshes
// with hidden faces removed, and the box-counting dimension estimator the
// fractals are held to.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "proc/core/grid.hpp"
#include "proc/core/stats.hpp"
#include "proc/core/types.hpp"
#include "proc/mesh/tri_mesh.hpp"

namespace proc::fractal {

/// Koch curve from (0, 0) to (1, 0): 4^n segments, 4^n + 1 points.
std::vector<dvec2> kochCurve(int level);
/// Koch snowflake on a unit-side triangle, closed (first point repeated):
/// 3·4^n segments, perimeter 3·(4/3)^n.
std::vector<dvec2> kochSnowflake(int level);
/// Heighway dragon: 2^n unit steps from (0, 0), first along +x (paper
/// folding); ends at (1 − i)^n and never repeats an edge.
std::vector<dvec2> heighwayDragon(int level);
/// Lévy C curve from (0, 0) to (1, 0): 2^n segments.
std::vector<dvec2> levyCurve(int level);
/// Sierpinski triangle: the 3^n filled triangles of level n (unit side).
std::vector<std::array<dvec2, 3>> sierpinskiTriangle(int level);
/// Sierpinski carpet: the 8^n filled squares (min, max) of the unit square.
std::vector<std::array<dvec2, 2>> sierpinskiCarpet(int level);
/// Cantor dust: the 4^n squares (min, max) of the product of two Cantor sets.
std::vector<std::array<dvec2, 2>> cantorDust(int level);

/// Menger sponge in [0, 1]^3: only the faces between a cube and empty space
/// (2·20^n + 4·8^n quads, two triangles each), vertices welded, outward
/// normals per face (flat: vertices are not shared across faces of
/// different orientation). Checks the memory limit; level 0 … 6.
mesh::TriMesh mengerSponge(int level, Stats* stats = nullptr);
/// The number of welded corner points of the sponge's faces (8, 64, 896, …).
std::int64_t mengerWeldedVertices(const mesh::TriMesh& sponge);
/// Sierpinski tetrahedron: 4^n tetrahedra, 4^(n+1) triangles, 2·4^n + 2
/// welded vertices (shared corners are one vertex). Level 0 … 10.
mesh::TriMesh sierpinskiTetrahedron(int level, Stats* stats = nullptr);

/// Box-counting dimension of a point set: the slope of log N(s) against
/// log(1/s) by least squares over box sizes s = extent / b^k, k = kMin … kMax
/// (boxes of a grid anchored at the set's bounding-box corner).
struct BoxCount {
  double dimension = 0;
  std::vector<std::pair<double, std::int64_t>> counts;  ///< (s, N(s))
};
BoxCount boxCountingDimension(const std::vector<dvec2>& points, int base, int kMin, int kMax);
/// The same for the set pixels of a binary image (pixel size 1), box sizes
/// base^k pixels.
BoxCount boxCountingDimension(const Grid<std::uint8_t>& image, int base, int kMin, int kMax);

/// Mass–radius dimension of a cluster: the slope of log M(r) against log r,
/// M(r) the set pixels within r of `centre`, r from rMin to rMax in steps of √2.
/// The estimator for aggregates, where box counting at small sizes is biased low.
double massRadiusDimension(const Grid<std::uint8_t>& image, dvec2 centre, double rMin, double rMax);

/// Points along a polyline, `perSegment` per segment (for box counting).
std::vector<dvec2> samplePolyline(const std::vector<dvec2>& line, int perSegment);

}  // namespace proc::fractal
