// Cellular (Worley 1996) noise: one feature point per unit cell, placed by
// the counter-based hash of (seed, cell); F1 and F2 are the distances to the
// nearest and second-nearest feature point under the Euclidean, Manhattan
// or Chebyshev metric. The search is exact: every cell whose box could hold
// a closer point than the current F2 is visited (5×5 or 5×5×5 at most), not
// just the 3×3 neighbourhood, which misses points in rare configurations.
//
// Bounds (1 point per cell): F1 ≤ √2 (2D) / √3 (3D) Euclidean, ≤ 2 / 3
// Manhattan, ≤ 1 Chebyshev; F2 ≤ √5 (2D) / √6 (3D) Euclidean, ≤ 3 / 4
// Manhattan, ≤ 2 Chebyshev (an adjacent cell's point is at most two units
// away along one axis and one along the others).
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include "proc/noise/perlin.hpp"

namespace proc::noise {

enum class Distance { kEuclidean, kManhattan, kChebyshev };
enum class CellularReturn { kF1, kF2, kF2MinusF1 };

std::optional<Distance> parseDistance(std::string_view name);
std::optional<CellularReturn> parseCellularReturn(std::string_view name);

/// F1, F2 and their gradients with respect to the sample position.
struct Cellular {
  double f1 = 0, f2 = 0;
  double g1[3] = {0, 0, 0};
  double g2[3] = {0, 0, 0};
};

/// Periods (cells per axis, 0 = none) make the pattern tile.
Cellular cellular2(std::uint64_t seed, double x, double y, Distance metric, const Period& period = {});
Cellular cellular3(std::uint64_t seed, double x, double y, double z, Distance metric,
                   const Period& period = {});

/// Upper bound of the requested return value for a metric and dimension.
double cellularBound(int dimensions, Distance metric, CellularReturn what);

}  // namespace proc::noise
