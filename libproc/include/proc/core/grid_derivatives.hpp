// Central-difference derivatives of a height Grid in world units, shared by
// the normal/slope maps and the heightfield mesher. At a clamped border the
// difference becomes one-sided with the matching divisor (exact for planes);
// with wrap the grid is periodic.
#pragma once

#include <algorithm>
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

}  // namespace proc
