// Central-difference derivatives of a height Grid in world units, shared by
// the normal/slope maps and the heightfield mesher. At a clamped border the
// difference becomes one-sided with the matching divisor (exact for planes);
// with wrap the grid is periodic.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "proc/core/grid.hpp"

namespace proc {

/// Neighbour indices of sample i on an axis of n samples and the number of
/// samples between them (2 in the interior, 1 at a clamped border, 0 if n == 1).
struct Stencil {
  std::int64_t minus, plus;
  double span;
};

inline Stencil centralStencil(std::int64_t i, std::int64_t n, bool wrap) {
  if (n == 1) return {0, 0, 0.0};
  if (wrap) return {(i + n - 1) % n, (i + 1) % n, 2.0};
  const std::int64_t m = std::max<std::int64_t>(i - 1, 0);
  const std::int64_t p = std::min<std::int64_t>(i + 1, n - 1);
  return {m, p, double(p - m)};
}

/// ∂h/∂x and ∂h/∂y (y along +row) in world units: heights are multiplied by
/// heightScale, distances by the grid's cell spacing.
struct HeightGradient {
  double dx, dy;
};

inline HeightGradient centralGradient(const Grid<float>& h, std::int64_t x, std::int64_t y,
                                      double heightScale, bool wrap) {
  const Stencil sx = centralStencil(x, h.width(), wrap);
  const Stencil sy = centralStencil(y, h.height(), wrap);
  const double s = h.cellSpacing();
  const double dx =
      sx.span > 0 ? (double(h(sx.plus, y)) - double(h(sx.minus, y))) * heightScale / (sx.span * s) : 0.0;
  const double dy =
      sy.span > 0 ? (double(h(x, sy.plus)) - double(h(x, sy.minus))) * heightScale / (sy.span * s) : 0.0;
  return {dx, dy};
}

/// (x, y, z) / |(x, y, z)| for any finite or infinite components, without
/// overflow: scaled by the largest magnitude first (an infinite component
/// becomes ±1, the finite ones 0), so a gradient of 1e200 gives the nearly
/// horizontal normal it means instead of 0·∞ = NaN. A zero or NaN vector
/// gives fallbackZ along z.
struct UnitVector {
  double x, y, z;
};
inline UnitVector unitVector(double x, double y, double z, double fallbackZ = 1.0) {
  double m = std::max({std::abs(x), std::abs(y), std::abs(z)});
  if (!(m > 0)) return {0.0, 0.0, fallbackZ};
  if (m > 1e-100 && m < 1e100) {  // no overflow possible: the plain formula, bit for bit
    const double inv = 1.0 / std::sqrt(x * x + y * y + z * z);
    return {x * inv, y * inv, z * inv};
  }
  if (std::isinf(m)) {
    x = std::isinf(x) ? std::copysign(1.0, x) : 0.0;
    y = std::isinf(y) ? std::copysign(1.0, y) : 0.0;
    z = std::isinf(z) ? std::copysign(1.0, z) : 0.0;
    m = 1.0;
  }
  x /= m, y /= m, z /= m;
  const double inv = 1.0 / std::sqrt(x * x + y * y + z * z);
  return {x * inv, y * inv, z * inv};
}

}  // namespace proc
