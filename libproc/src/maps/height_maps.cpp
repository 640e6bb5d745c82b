#include "proc/maps/height_maps.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "proc/core/enum_names.hpp"
#include "proc/core/error.hpp"
#include "proc/core/grid_derivatives.hpp"

namespace proc::maps {

namespace {

using std::int64_t;

Stencil stencil(int64_t i, int64_t n, Border border) { return centralStencil(i, n, border == Border::kWrap); }

HeightGradient gradient(const Grid<float>& h, int64_t x, int64_t y, const DerivativeOptions& o) {
  return centralGradient(h, x, y, o.heightScale, o.border == Border::kWrap);
}

template <class F>
void forRows(int64_t height, F&& f) {
  tbb::parallel_for(tbb::blocked_range<int64_t>(0, height, 16), [&](const tbb::blocked_range<int64_t>& r) {
    for (int64_t y = r.begin(); y < r.end(); ++y) f(y);
  });
}

// Three-point stencil for second differences: centred at i, or at the nearest
// interior sample on a clamped border.
struct Triple {
  int64_t m, c, p;
  bool ok;
};

Triple centred(int64_t i, int64_t n, Border border) {
  if (n < 3) return {i, i, i, false};
  if (border == Border::kWrap) return {(i + n - 1) % n, i, (i + 1) % n, true};
  const int64_t c = std::clamp<int64_t>(i, 1, n - 2);
  return {c - 1, c, c + 1, true};
}

}  // namespace

namespace {
constexpr auto kConventionNames = enumNames<NormalConvention>(
    {{NormalConvention::kOpenGL, "opengl"}, {NormalConvention::kDirectX, "directx"}});
}  // namespace

std::string_view conventionName(NormalConvention value) { return kConventionNames.name(value); }

Grid<vec3> normalMap(const Grid<float>& h, const NormalMapOptions& o) {
  Grid<vec3> out(h.width(), h.height(), h.cellSpacing());
  out.setOrigin(h.origin());
  // Image up is −row: OpenGL's tangent y is −row, so n_y = −∂h/∂v = +∂h/∂row.
  const double ySign = o.convention == NormalConvention::kOpenGL ? 1.0 : -1.0;
  forRows(h.height(), [&](int64_t y) {
    vec3* row = out.row(y);
    for (int64_t x = 0; x < h.width(); ++x) {
      const HeightGradient g = gradient(h, x, y, o);
      const UnitVector n = unitVector(-g.dx, ySign * g.dy, 1.0);
      row[x] = vec3(float(n.x), float(n.y), float(n.z));
    }
  });
  return out;
}

Grid<vec3> normalMapFromGradient(const Grid<vec2>& gradient, double heightScale,
                                 NormalConvention convention) {
  Grid<vec3> out(gradient.width(), gradient.height(), gradient.cellSpacing());
  out.setOrigin(gradient.origin());
  const double ySign = convention == NormalConvention::kOpenGL ? 1.0 : -1.0;
  forRows(gradient.height(), [&](int64_t y) {
    const vec2* g = gradient.row(y);
    vec3* row = out.row(y);
    for (int64_t x = 0; x < gradient.width(); ++x) {
      const UnitVector n = unitVector(-heightScale * g[x].x, ySign * heightScale * g[x].y, 1.0);
      row[x] = vec3(float(n.x), float(n.y), float(n.z));
    }
  });
  return out;
}

std::vector<float> encodeNormals(const Grid<vec3>& normals) {
  std::vector<float> rgb(static_cast<std::size_t>(normals.size()) * 3);
  const vec3* n = normals.data();
  tbb::parallel_for(int64_t{0}, normals.size(), [&](int64_t i) {
    rgb[3 * i + 0] = 0.5f * (n[i].x + 1.0f);
    rgb[3 * i + 1] = 0.5f * (n[i].y + 1.0f);
    rgb[3 * i + 2] = 0.5f * (n[i].z + 1.0f);
  });
  return rgb;
}

std::int64_t countOutside(const Grid<float>& h, float lo, float hi) {
  return tbb::parallel_reduce(
      tbb::blocked_range<int64_t>(0, h.size(), 1 << 16), std::int64_t{0},
      [&](const tbb::blocked_range<int64_t>& r, std::int64_t n) {
        const float* d = h.data();
        for (int64_t i = r.begin(); i < r.end(); ++i) n += d[i] < lo || d[i] > hi;
        return n;
      },
      [](std::int64_t a, std::int64_t b) { return a + b; });
}

std::pair<float, float> heightRange(const Grid<float>& h) {
  using MinMax = std::pair<float, float>;
  const MinMax init{std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity()};
  return tbb::parallel_reduce(
      tbb::blocked_range<int64_t>(0, h.size(), 1 << 16), init,
      [&](const tbb::blocked_range<int64_t>& r, MinMax m) {
        const float* d = h.data();
        for (int64_t i = r.begin(); i < r.end(); ++i) {
          m.first = std::min(m.first, d[i]);
          m.second = std::max(m.second, d[i]);
        }
        return m;
      },
      [](MinMax a, MinMax b) {
        return MinMax{std::min(a.first, b.first), std::max(a.second, b.second)};
      });
}

Grid<float> normalizeHeight(const Grid<float>& h, float lo, float hi) {
  Grid<float> out(h.width(), h.height(), h.cellSpacing());
  out.setOrigin(h.origin());
  const double range = double(hi) - double(lo);
  forRows(h.height(), [&](int64_t y) {
    const float* in = h.row(y);
    float* o = out.row(y);
    for (int64_t x = 0; x < h.width(); ++x)
      o[x] = range > 0 ? float(std::clamp((double(in[x]) - lo) / range, 0.0, 1.0)) : 0.5f;
  });
  return out;
}

Grid<float> slopeMap(const Grid<float>& h, const DerivativeOptions& o) {
  Grid<float> out(h.width(), h.height(), h.cellSpacing());
  out.setOrigin(h.origin());
  forRows(h.height(), [&](int64_t y) {
    float* row = out.row(y);
    for (int64_t x = 0; x < h.width(); ++x) {
      const HeightGradient g = gradient(h, x, y, o);
      row[x] = float(std::atan(std::hypot(g.dx, g.dy)) * (180.0 / M_PI));
    }
  });
  return out;
}

Grid<float> curvatureMap(const Grid<float>& h, const DerivativeOptions& o) {
  Grid<float> out(h.width(), h.height(), h.cellSpacing());
  out.setOrigin(h.origin());
  const double s = h.cellSpacing();
  const double k = o.heightScale;
  // The differences must stay finite: a height scale or cell size that takes
  // them past double's range has no curvature to report.
  double highest = 0;
  for (int64_t i = 0; i < h.size(); ++i) highest = std::max(highest, std::abs(double(h.data()[i])));
  if (!std::isfinite(4.0 * highest * std::abs(k) / (s * s)) ||
      !std::isfinite(2.0 * highest * std::abs(k) / s))
    throwInput("height scale ", k, " with cell size ", s,
               " takes the height differences past double's range: no curvature can be computed");
  forRows(h.height(), [&](int64_t y) {
    float* row = out.row(y);
    const Stencil sy = stencil(y, h.height(), o.border);
    for (int64_t x = 0; x < h.width(); ++x) {
      const Stencil sx = stencil(x, h.width(), o.border);
      const HeightGradient g = gradient(h, x, y, o);
      const Triple tx = centred(x, h.width(), o.border);
      const Triple ty = centred(y, h.height(), o.border);
      const double hxx =
          tx.ok ? (double(h(tx.p, y)) - 2.0 * double(h(tx.c, y)) + double(h(tx.m, y))) * k / (s * s) : 0.0;
      const double hyy =
          ty.ok ? (double(h(x, ty.p)) - 2.0 * double(h(x, ty.c)) + double(h(x, ty.m))) * k / (s * s) : 0.0;
      const double hxy = sx.span > 0 && sy.span > 0
                             ? (double(h(sx.plus, sy.plus)) - double(h(sx.plus, sy.minus)) -
                                double(h(sx.minus, sy.plus)) + double(h(sx.minus, sy.minus))) *
                                   k / (sx.span * sy.span * s * s)
                             : 0.0;
      // Scaled by m = |∇h| on slopes so steep that |∇h|² could overflow, so
      // they still give H ≈ O(1/m) instead of ∞/∞.
      const double steepest = std::max(std::abs(g.dx), std::abs(g.dy));
      const double m = steepest > 1e100 ? steepest : 1.0;  // 1: the plain formula, bit for bit
      const double hx = g.dx / m, hy = g.dy / m, e = 1.0 / (m * m);
      const double q = e + hx * hx + hy * hy;
      row[x] = float(((e + hy * hy) * hxx - 2.0 * hx * hy * hxy + (e + hx * hx) * hyy) /
                     (2.0 * m * q * std::sqrt(q)));
    }
  });
  return out;
}

}  // namespace proc::maps
