// Geometric fractals, exact: the curves and dusts of the classical
// constructions as polylines and polygons, the solid ones as welded meshes
// with hidden faces removed, and the box-counting dimension estimator the
// fractals are held to.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "proc/core/grid.hpp"
#include "proc/core/stats.hpp"
#include "proc/core/student_t.hpp"
#include "proc/core/types.hpp"
#include "proc/mesh/path2d.hpp"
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

/// A dimension fitted by least squares: the slope of log N against log(1/s)
/// (box counting) or of log M against log r (mass–radius) over `counts`.
/// standardError is the slope's, from the fit's residuals (n − 2 degrees of
/// freedom); confidence is the half-width of a 95 % interval, t(0.975, n − 2)
/// × standardError, unless a function below says it is computed otherwise.
/// The residuals of neighbouring scales are correlated (the log-periodic
/// ripple of a self-similar set), so this interval measures how straight the
/// log-log plot is over the fitted range, not a sampling error.
struct BoxCount {
  double dimension = 0;
  double standardError = 0;
  double confidence = 0;  ///< 95 % half-width
  double scaleMin = 0;    ///< smallest box size (or radius) fitted, in the set's units
  double scaleMax = 0;    ///< largest
  std::vector<std::pair<double, double>> counts;  ///< (s, N(s)) or (r, M(r)), largest s first
  double logLogSlope = 0;                         ///< the plain least-squares slope of log N on log 1/s
  std::string model = "log-log slope";            ///< what `dimension` was fitted with
  int shiftsMin = 1, shiftsMax = 1;               ///< grid shifts per size (exact geometry only)
};

/// Box-counting dimension of a point set: box sizes s = extent / b^k, k = kMin
/// … kMax (boxes of a grid anchored at the set's bounding-box corner; counts
/// hold s / extent).
BoxCount boxCountingDimension(const std::vector<dvec2>& points, int base, int kMin, int kMax);
/// The same for the set pixels of a binary image (pixel size 1), box sizes
/// base^k pixels (counts hold s / the image's larger side).
BoxCount boxCountingDimension(const Grid<std::uint8_t>& image, int base, int kMin, int kMax);

/// Box-counting dimension of exact drawn geometry: the segments of every
/// open path and the filled convex polygons (any orientation, up to 8
/// corners) of the closed ones. A box counts when the closed set meets it
/// (segments clipped to each column of boxes, polygons tested against each
/// box by separating axes), so nothing is lost between sample points.
/// `sizes` box sizes, evenly spaced in log s from sMax down to sMin (sizes ≥
/// 3, 0 < sMin < sMax), each counted on up to `offsets` grids shifted by
/// fractions of a box (the 2D R2 low-discrepancy sequence, never the aligned
/// grid): as many as keep shifts × boxes near 2^16, at least min(4, offsets)
/// — a grid of few boxes varies most with its shift and costs least.
///
/// One grid's count depends on where the set falls against its lines, a
/// lattice-alignment bias that grows with the level when the box sizes are
/// powers of the construction's ratio. kMean averages the shifts: the
/// expected count over a random shift, |A ⊕ box| / s², the box-shaped tube of
/// the set. Its tube formula (Lapidus & Pearse for the Koch curve; Lapidus,
/// Pearse & Winter for the carpet and gasket) has, beside a·s^−D, terms of
/// integer dimension — a constant, and b·s^−1 from the edges of a filled
/// set's holes — which bend the log-log plot at coarse scales and are what
/// made a straight fit drift. So with kMean the dimension is fitted as
/// N(s) = a·s^−D + c (least squares of the relative residual, D by a profile
/// search over 0.05 … 2.95) and, when there are filled paths, also as N(s) =
/// a·s^−D + b·s^−1 + c, the better by AICc kept (for curves the extra term
/// only trades bias for variance: Koch level 9 read −0.004 with it, 0.0000
/// without); standardError from the profile's curvature (var D = 2σ² /
/// RSS''(D)), confidence t(0.975, n − parameters) × it. (`model` names the
/// fit, logLogSlope keeps the plain slope.) kMinimum takes the fewest boxes, an
/// estimate of the covering number, and fits the plain log-log slope.
///
/// Cost: Σ over sizes of shifts × (boxes met + the pieces' hierarchy of
/// bounding boxes walked), in parallel over sizes and shifts (the same result
/// for any thread count). Throws Error(kInput) on bad arguments or no
/// geometry.
enum class GridOffsets { kMean, kMinimum };
BoxCount boxCountingDimension(const std::vector<mesh::Path2D>& paths, double sMin, double sMax, int sizes,
                              int offsets, GridOffsets reduce = GridOffsets::kMean);

/// Mass–radius dimension of a cluster: the slope of log M(r) against log r,
/// M(r) the set pixels within r of `centre`, `sizes` radii evenly spaced in
/// log r from rMin to rMax (sizes ≥ 3, 0 < 2·rMin ≤ rMax). The estimator for
/// aggregates, where box counting at small sizes is biased low.
/// confidence: from the local slopes log₂ M(2r)/M(r) of the m disjoint
/// factors of 2 from rMin up (m ≥ 2, else infinite): t(0.975, m − 1) × their
/// standard error of the mean (standardError). It measures how straight the
/// log-log plot is over the range — the curvature a finite cluster has near
/// its seed and its rim included — which the fit's correlated residuals of a
/// cumulative M(r) hide (they give ±0.01 where clusters scatter by ±0.05).
BoxCount massRadiusFit(const Grid<std::uint8_t>& image, dvec2 centre, double rMin, double rMax, int sizes);
/// massRadiusFit's dimension with radii rMin, √2·rMin, … up to rMax.
double massRadiusDimension(const Grid<std::uint8_t>& image, dvec2 centre, double rMin, double rMax);

/// Radius of gyration of a cluster's set pixels about their centre of mass
/// (pixel size 1); 0 for an empty image.
double radiusOfGyration(const Grid<std::uint8_t>& image);

/// t(0.975, dof), from core (the terrain module's fits use it too).
using proc::studentT975;

/// Points along a polyline, `perSegment` per segment (for box counting).
std::vector<dvec2> samplePolyline(const std::vector<dvec2>& line, int perSegment);

}  // namespace proc::fractal
