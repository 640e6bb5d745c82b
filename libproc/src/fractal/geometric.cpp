#include "proc/fractal/geometric.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <unordered_map>
#include <unordered_set>

#include <tbb/parallel_for.h>

#include "proc/core/error.hpp"
#include "proc/core/memory.hpp"

#include <glm/common.hpp>

namespace proc::fractal {

namespace {

void checkLevel(int level, int max, const char* what) {
  if (level < 0 || level > max) throwInput(what, " level ", level, " must be in 0 … ", max);
}

dvec2 rotate(dvec2 v, double degrees) {
  const double a = degrees * 3.14159265358979323846 / 180, c = std::cos(a), s = std::sin(a);
  return {c * v.x - s * v.y, s * v.x + c * v.y};
}

void kochSide(dvec2 a, dvec2 b, int level, std::vector<dvec2>& out) {
  if (level == 0) {
    out.push_back(b);
    return;
  }
  const dvec2 d = (b - a) / 3.0, p1 = a + d, p3 = a + 2.0 * d, p2 = p1 + rotate(d, 60);
  kochSide(a, p1, level - 1, out);
  kochSide(p1, p2, level - 1, out);
  kochSide(p2, p3, level - 1, out);
  kochSide(p3, b, level - 1, out);
}

}  // namespace

std::vector<dvec2> kochCurve(int level) {
  checkLevel(level, 12, "Koch curve");
  std::vector<dvec2> out{{0, 0}};
  kochSide({0, 0}, {1, 0}, level, out);
  return out;
}

std::vector<dvec2> kochSnowflake(int level) {
  checkLevel(level, 11, "Koch snowflake");
  // Clockwise, so that the bumps (to the left of each side) point outwards.
  const dvec2 a(0, 0), b(0.5, std::sqrt(3.0) / 2), c(1, 0);
  std::vector<dvec2> out{a};
  kochSide(a, b, level, out);
  kochSide(b, c, level, out);
  kochSide(c, a, level, out);
  return out;
}

std::vector<dvec2> heighwayDragon(int level) {
  checkLevel(level, 24, "Heighway dragon");
  const std::int64_t steps = std::int64_t(1) << level;
  std::vector<dvec2> out{{0, 0}, {1, 0}};
  out.reserve(std::size_t(steps) + 1);
  std::int64_t dx = 1, dy = 0, x = 1, y = 0;
  for (std::int64_t k = 1; k < steps; ++k) {
    // Paper folding: the turn after step k is right where k / 2^v(k) ≡ 1 (mod 4).
    const bool right = ((k >> __builtin_ctzll(std::uint64_t(k))) & 3) == 1;
    const std::int64_t ndx = right ? dy : -dy, ndy = right ? -dx : dx;
    dx = ndx, dy = ndy;
    x += dx, y += dy;
    out.push_back({double(x), double(y)});
  }
  return out;
}

std::vector<dvec2> levyCurve(int level) {
  checkLevel(level, 24, "Lévy C curve");
  std::vector<dvec2> pts{{0, 0}, {1, 0}};
  for (int l = 0; l < level; ++l) {
    std::vector<dvec2> next{pts[0]};
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
      const dvec2 a = pts[i], b = pts[i + 1], h = (b - a) / 2.0;
      next.push_back(a + h + dvec2(-h.y, h.x));
      next.push_back(b);
    }
    pts = std::move(next);
  }
  return pts;
}

std::vector<std::array<dvec2, 3>> sierpinskiTriangle(int level) {
  checkLevel(level, 14, "Sierpinski triangle");
  std::vector<std::array<dvec2, 3>> t{{dvec2(0, 0), dvec2(1, 0), dvec2(0.5, std::sqrt(3.0) / 2)}};
  for (int l = 0; l < level; ++l) {
    std::vector<std::array<dvec2, 3>> next;
    next.reserve(t.size() * 3);
    for (const auto& [a, b, c] : t) {
      const dvec2 ab = (a + b) / 2.0, bc = (b + c) / 2.0, ca = (c + a) / 2.0;
      next.push_back({a, ab, ca});
      next.push_back({ab, b, bc});
      next.push_back({ca, bc, c});
    }
    t = std::move(next);
  }
  return t;
}

namespace {
std::vector<std::array<dvec2, 2>> squares(int level, bool carpet) {
  std::vector<std::array<dvec2, 2>> s{{dvec2(0, 0), dvec2(1, 1)}};
  for (int l = 0; l < level; ++l) {
    std::vector<std::array<dvec2, 2>> next;
    for (const auto& [lo, hi] : s) {
      const dvec2 d = (hi - lo) / 3.0;
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) {
          const bool keep = carpet ? !(i == 1 && j == 1) : (i != 1 && j != 1);
          if (keep) next.push_back({lo + dvec2(i, j) * d, lo + dvec2(i + 1, j + 1) * d});
        }
    }
    s = std::move(next);
  }
  return s;
}
}  // namespace

std::vector<std::array<dvec2, 2>> sierpinskiCarpet(int level) {
  checkLevel(level, 8, "Sierpinski carpet");
  return squares(level, true);
}

std::vector<std::array<dvec2, 2>> cantorDust(int level) {
  checkLevel(level, 10, "Cantor dust");
  return squares(level, false);
}

// --- Solids --------------------------------------------------------------------

namespace {

bool mengerCube(std::int64_t x, std::int64_t y, std::int64_t z, int level) {
  for (int l = 0; l < level; ++l) {
    const int ones = int(x % 3 == 1) + int(y % 3 == 1) + int(z % 3 == 1);
    if (ones > 1) return false;
    x /= 3, y /= 3, z /= 3;
  }
  return true;
}

struct Welder {
  std::unordered_map<std::uint64_t, std::uint32_t> index;
  mesh::TriMesh* m;
  std::uint32_t at(std::uint64_t key, vec3 p) {
    auto [it, added] = index.emplace(key, std::uint32_t(m->positions.size()));
    if (added) m->positions.push_back(p);
    return it->second;
  }
};

}  // namespace

mesh::TriMesh mengerSponge(int level, Stats* stats) {
  checkLevel(level, 6, "Menger sponge");
  StageTimer timer(stats, "menger");
  const std::int64_t n = [&] {
    std::int64_t v = 1;
    for (int l = 0; l < level; ++l) v *= 3;
    return v;
  }();
  std::int64_t quads = 2, eight = 4;
  for (int l = 0; l < level; ++l) quads *= 20, eight *= 8;
  quads += eight;
  checkMemory(mesh::meshBytes(std::uint64_t(quads) * 2, std::uint64_t(quads) * 2, false, false, false, false),
              "the Menger sponge");
  mesh::TriMesh m;
  Welder w{{}, &m};
  const float inv = float(1.0 / double(n));
  auto key = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    return (std::uint64_t(x) << 42) | (std::uint64_t(y) << 21) | std::uint64_t(z);
  };
  auto vertex = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    return w.at(key(x, y, z), vec3(float(x) * inv, float(y) * inv, float(z) * inv));
  };
  // The six faces as (axis, side); corners counter-clockwise seen from outside.
  for (std::int64_t z = 0; z < n; ++z)
    for (std::int64_t y = 0; y < n; ++y)
      for (std::int64_t x = 0; x < n; ++x) {
        if (!mengerCube(x, y, z, level)) continue;
        for (int axis = 0; axis < 3; ++axis)
          for (int side = 0; side < 2; ++side) {
            std::int64_t q[3] = {x, y, z};
            q[axis] += side ? 1 : -1;
            if (q[axis] >= 0 && q[axis] < n && mengerCube(q[0], q[1], q[2], level)) continue;
            // Face at coordinate c = p[axis] + side, spanned by the other two axes.
            const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
            std::int64_t base[3] = {x, y, z};
            base[axis] += side;
            std::uint32_t v[4];
            const int du[4] = {0, 1, 1, 0}, dv[4] = {0, 0, 1, 1};
            for (int k = 0; k < 4; ++k) {
              std::int64_t p[3] = {base[0], base[1], base[2]};
              p[a1] += du[k], p[a2] += dv[k];
              v[k] = vertex(p[0], p[1], p[2]);
            }
            if (side)
              m.indices.insert(m.indices.end(), {v[0], v[1], v[2], v[0], v[2], v[3]});
            else
              m.indices.insert(m.indices.end(), {v[0], v[2], v[1], v[0], v[3], v[2]});
          }
      }
  if (stats) {
    stats->setCount("quads", std::int64_t(m.indices.size() / 6));
    stats->setCount("triangles", std::int64_t(m.triangleCount()));
    stats->setCount("vertices", std::int64_t(m.vertexCount()));
  }
  return m;
}

std::int64_t mengerWeldedVertices(const mesh::TriMesh& sponge) { return std::int64_t(sponge.vertexCount()); }

mesh::TriMesh sierpinskiTetrahedron(int level, Stats* stats) {
  checkLevel(level, 10, "Sierpinski tetrahedron");
  StageTimer timer(stats, "sierpinski");
  const std::uint64_t tets = std::uint64_t(1) << (2 * level);
  checkMemory(mesh::meshBytes(2 * tets + 2, 4 * tets, false, false, false, false),
              "the Sierpinski tetrahedron");
  const dvec3 corner[4] = {
      {0, 0, 0}, {1, 0, 0}, {0.5, 0, std::sqrt(3.0) / 2}, {0.5, std::sqrt(2.0 / 3.0), std::sqrt(3.0) / 6}};
  const std::int64_t scale = std::int64_t(1) << level;
  mesh::TriMesh m;
  Welder w{{}, &m};
  // Points are exact lattice combinations Σ a_k·corner_k / 2^n, Σ a_k = 2^n.
  struct Tet {
    std::int64_t a[4][4];  // barycentric integer coordinates of the 4 corners
  };
  std::vector<Tet> cur(1);
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 4; ++j) cur[0].a[k][j] = (k == j) ? scale : 0;
  for (int l = 0; l < level; ++l) {
    std::vector<Tet> next;
    next.reserve(cur.size() * 4);
    for (const Tet& t : cur)
      for (int k = 0; k < 4; ++k) {
        Tet s;
        for (int c = 0; c < 4; ++c)
          for (int j = 0; j < 4; ++j) s.a[c][j] = (t.a[k][j] + t.a[c][j]) / 2;
        next.push_back(s);
      }
    cur = std::move(next);
  }
  auto vertex = [&](const std::int64_t* a) {
    dvec3 p(0.0);
    for (int j = 0; j < 4; ++j) p += double(a[j]) / double(scale) * corner[j];
    const std::uint64_t key = (std::uint64_t(a[0]) << 42) | (std::uint64_t(a[1]) << 21) | std::uint64_t(a[2]);
    return w.at(key, vec3(p));
  };
  for (const Tet& t : cur) {
    std::uint32_t v[4];
    for (int k = 0; k < 4; ++k) v[k] = vertex(t.a[k]);
    // Faces opposite each corner, oriented away from it.
    const int f[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
    for (const auto& face : f) m.indices.insert(m.indices.end(), {v[face[0]], v[face[1]], v[face[2]]});
  }
  if (stats) {
    stats->setCount("triangles", std::int64_t(m.triangleCount()));
    stats->setCount("vertices", std::int64_t(m.vertexCount()));
  }
  return m;
}

// --- Box counting ------------------------------------------------------------------

namespace {

// Least squares of y = log N on x = log(1/s): slope, its standard error.
struct Line {
  double slope = 0, standardError = 0;
};
Line leastSquares(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) mx += x[i], my += y[i];
  mx /= double(n), my /= double(n);
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) sxx += (x[i] - mx) * (x[i] - mx), sxy += (x[i] - mx) * (y[i] - my);
  Line l;
  if (!(sxx > 0)) return l;
  l.slope = sxy / sxx;
  if (n > 2) {
    double rss = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double e = y[i] - my - l.slope * (x[i] - mx);
      rss += e * e;
    }
    l.standardError = std::sqrt(rss / double(n - 2) / sxx);
  }
  return l;
}

// counts (s, N): the slope of log N against log(1/s), with its interval.
BoxCount fit(std::vector<std::pair<double, double>> counts) {
  BoxCount r;
  r.counts = std::move(counts);
  std::vector<double> x, y;
  for (const auto& [s, c] : r.counts) {
    x.push_back(std::log(1.0 / s));
    y.push_back(std::log(std::max(c, 1.0)));
  }
  const Line l = leastSquares(x, y);
  r.dimension = r.logLogSlope = l.slope;
  r.standardError = l.standardError;
  r.confidence = r.counts.size() > 2 ? studentT975(int(r.counts.size()) - 2) * l.standardError : 0.0;
  if (!r.counts.empty()) {
    r.scaleMin = r.scaleMax = r.counts[0].first;
    for (const auto& c : r.counts)
      r.scaleMin = std::min(r.scaleMin, c.first), r.scaleMax = std::max(r.scaleMax, c.first);
  }
  return r;
}

// sizes values evenly spaced in log from hi down to lo.
std::vector<double> logSpaced(double lo, double hi, int sizes) {
  std::vector<double> v;
  for (int k = 0; k < sizes; ++k) v.push_back(hi * std::pow(lo / hi, double(k) / double(sizes - 1)));
  v.back() = lo;
  return v;
}

// Cell keys (column, row ≥ 0) of a grid with cells of size 1: what a segment
// or a convex polygon, given in cell units, meets.
std::uint64_t key(std::int64_t i, std::int64_t j) { return (std::uint64_t(i) << 32) | std::uint64_t(j); }

template <class Emit>
void segmentCells(dvec2 a, dvec2 b, Emit&& emit) {
  if (b.x < a.x) std::swap(a, b);
  const auto i0 = std::int64_t(std::floor(a.x)), i1 = std::int64_t(std::floor(b.x));
  for (std::int64_t i = i0; i <= i1; ++i) {
    double ya = a.y, yb = b.y;
    if (i1 > i0) {  // clip to the column [i, i + 1]
      const double xl = std::max(a.x, double(i)), xr = std::min(b.x, double(i + 1));
      const double t = 1.0 / (b.x - a.x);
      ya = a.y + (b.y - a.y) * ((xl - a.x) * t), yb = a.y + (b.y - a.y) * ((xr - a.x) * t);
    }
    const auto j0 = std::int64_t(std::floor(std::min(ya, yb))),
               j1 = std::int64_t(std::floor(std::max(ya, yb)));
    for (std::int64_t j = j0; j <= j1; ++j) emit(i, j);
  }
}

template <class Emit>
void polygonCells(const std::vector<dvec2>& poly, Emit&& emit) {
  dvec2 lo = poly[0], hi = poly[0];
  for (const dvec2& q : poly) lo = glm::min(lo, q), hi = glm::max(hi, q);
  const auto i0 = std::int64_t(std::floor(lo.x)), i1 = std::int64_t(std::floor(hi.x));
  const auto j0 = std::int64_t(std::floor(lo.y)), j1 = std::int64_t(std::floor(hi.y));
  if (i0 == i1 && j0 == j1) {
    emit(i0, j0);
    return;
  }
  // The box's axes are the bounding box's; the polygon's edge normals remain.
  struct Axis {
    dvec2 n;
    double lo, hi;
  };
  std::array<Axis, 8> axes;
  const std::size_t count = std::min(poly.size(), axes.size());
  for (std::size_t k = 0; k < count; ++k) {
    const dvec2 e = poly[(k + 1) % poly.size()] - poly[k];
    Axis& a = axes[k];
    a.n = dvec2(-e.y, e.x), a.lo = 1e300, a.hi = -1e300;
    for (const dvec2& q : poly) {
      const double d = a.n.x * q.x + a.n.y * q.y;
      a.lo = std::min(a.lo, d), a.hi = std::max(a.hi, d);
    }
  }
  for (std::int64_t j = j0; j <= j1; ++j)
    for (std::int64_t i = i0; i <= i1; ++i) {
      bool meets = true;
      for (std::size_t k = 0; k < count && meets; ++k) {
        const Axis& a = axes[k];
        // The box's extreme projections: its corners nearest and farthest along n.
        const double base = a.n.x * double(i) + a.n.y * double(j);
        const double bLo = base + std::min(a.n.x, 0.0) + std::min(a.n.y, 0.0);
        const double bHi = base + std::max(a.n.x, 0.0) + std::max(a.n.y, 0.0);
        meets = bHi >= a.lo && bLo <= a.hi;
      }
      if (meets) emit(i, j);
    }
}

constexpr std::int64_t kShiftBudget = std::int64_t(1) << 16;  // boxes per size, over its shifts
constexpr int kMinShifts = 4;

// The weighted residual of N(s) ≈ a·s^−D + c [+ b·s^−1] for a fixed D: the
// linear coefficients by least squares of the relative residual (1 −
// model/N), through modified Gram–Schmidt (the columns differ by orders of
// magnitude). Returns the residual sum of squares.
double profileRss(const std::vector<std::pair<double, double>>& counts, double dimension, bool inverseTerm) {
  const std::size_t n = counts.size();
  std::vector<std::vector<double>> cols;
  cols.emplace_back(n), cols.emplace_back(n);
  if (inverseTerm) cols.emplace_back(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double sz = counts[i].first, c = std::max(counts[i].second, 1e-300);
    cols[0][i] = std::pow(sz, -dimension) / c;
    cols[1][i] = 1.0 / c;
    if (inverseTerm) cols[2][i] = 1.0 / (sz * c);
  }
  std::vector<double> r(n, 1.0);
  std::vector<std::vector<double>> basis;
  auto removeComponent = [n](const std::vector<double>& q, std::vector<double>& v) {  // v −= (q·v) q
    double d = 0;
    for (std::size_t i = 0; i < n; ++i) d += q[i] * v[i];
    for (std::size_t i = 0; i < n; ++i) v[i] -= d * q[i];
  };
  for (auto& v : cols) {
    double norm0 = 0;
    for (double x : v) norm0 += x * x;
    for (int pass = 0; pass < 2; ++pass)
      for (const auto& q : basis) removeComponent(q, v);
    double norm = 0;
    for (double x : v) norm += x * x;
    if (!(norm > 1e-24 * norm0) || !(norm > 0)) continue;  // dependent on the others
    for (double& x : v) x /= std::sqrt(norm);
    basis.push_back(v);
  }
  for (const auto& q : basis) removeComponent(q, r);
  double rss = 0;
  for (double x : r) rss += x * x;
  return rss;
}

struct CorrectedFit {
  double dimension = 0, standardError = 0, rss = 0;
  int parameters = 0;
  bool interior = false;  // the minimum lies inside the search range
};

CorrectedFit fitModel(const std::vector<std::pair<double, double>>& counts, bool inverseTerm) {
  const double lo = 0.05, hi = 2.95, step = 0.01;
  auto f = [&](double d) { return profileRss(counts, d, inverseTerm); };
  double best = lo, bestRss = f(lo);
  for (double d = lo + step; d <= hi + 1e-9; d += step) {
    const double r = f(d);
    if (r < bestRss) best = d, bestRss = r;
  }
  CorrectedFit fit;
  fit.parameters = inverseTerm ? 4 : 3;
  double a = std::max(lo, best - step), b = std::min(hi, best + step);
  const double g = (std::sqrt(5.0) - 1) / 2;
  double x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = f(x1), f2 = f(x2);
  for (int it = 0; it < 80 && b - a > 1e-10; ++it) {
    if (f1 < f2)
      b = x2, x2 = x1, f2 = f1, x1 = b - g * (b - a), f1 = f(x1);
    else
      a = x1, x1 = x2, f1 = f2, x2 = a + g * (b - a), f2 = f(x2);
  }
  fit.dimension = (a + b) / 2;
  fit.rss = f(fit.dimension);
  fit.interior = fit.dimension > lo + step && fit.dimension < hi - step;
  // Standard error from the profile's curvature: var D = 2σ² / RSS''(D).
  const double h = 1e-3, curvature = (f(fit.dimension + h) - 2 * fit.rss + f(fit.dimension - h)) / (h * h);
  const double dof = double(counts.size()) - fit.parameters;
  fit.standardError = curvature > 0 && dof > 0 ? std::sqrt(2 * fit.rss / dof / curvature) : 0.0;
  return fit;
}

// The log-log slope, then (with corrections) N = a·s^−D + c, or for a set
// with filled pieces the better by AICc of that and N = a·s^−D + b·s^−1 + c,
// when it has a finite interval.
BoxCount fitWithCorrections(std::vector<std::pair<double, double>> counts, bool corrections, bool filled) {
  BoxCount r = fit(std::move(counts));
  r.model = "log-log slope";
  if (!corrections || r.counts.size() < 9) return r;
  const double n = double(r.counts.size());
  double bestAic = 1e300;
  for (const bool inverseTerm : {false, true}) {
    if (inverseTerm && !filled) break;
    const CorrectedFit c = fitModel(r.counts, inverseTerm);
    const double p = c.parameters;
    if (!c.interior || !(c.standardError > 0) || !(c.rss > 0) || n - p - 1 <= 0) continue;
    const double aic = n * std::log(c.rss / n) + 2 * p + 2 * p * (p + 1) / (n - p - 1);
    if (aic < bestAic) {
      bestAic = aic;
      r.dimension = c.dimension;
      r.standardError = c.standardError;
      r.confidence = studentT975(int(n - p)) * c.standardError;
      r.model = inverseTerm ? "a·s^-D + b·s^-1 + c" : "a·s^-D + c";
    }
  }
  return r;
}

}  // namespace

BoxCount boxCountingDimension(const std::vector<dvec2>& points, int base, int kMin, int kMax) {
  if (points.empty() || base < 2 || kMin < 0 || kMax < kMin || kMax > 30)
    throwInput("box counting needs points and 0 <= kMin <= kMax <= 30");
  dvec2 lo = points[0], hi = points[0];
  for (const dvec2& p : points) lo = glm::min(lo, p), hi = glm::max(hi, p);
  const double extent = std::max(hi.x - lo.x, hi.y - lo.y);
  std::vector<std::pair<double, double>> counts;
  for (int k = kMin; k <= kMax; ++k) {
    const double cells = std::pow(double(base), k), s = extent / cells;
    std::unordered_set<std::uint64_t> boxes;
    for (const dvec2& p : points) {
      const auto bx = std::uint64_t(std::min(std::floor((p.x - lo.x) / s), cells - 1));
      const auto by = std::uint64_t(std::min(std::floor((p.y - lo.y) / s), cells - 1));
      boxes.insert((bx << 32) | by);
    }
    counts.push_back({s / extent, double(boxes.size())});
  }
  return fit(std::move(counts));
}

BoxCount boxCountingDimension(const Grid<std::uint8_t>& image, int base, int kMin, int kMax) {
  std::vector<std::pair<double, double>> counts;
  for (int k = kMin; k <= kMax; ++k) {
    const std::int64_t s = std::int64_t(std::pow(double(base), k));
    std::unordered_set<std::uint64_t> boxes;
    for (std::int64_t y = 0; y < image.height(); ++y)
      for (std::int64_t x = 0; x < image.width(); ++x)
        if (image(x, y)) boxes.insert((std::uint64_t(x / s) << 32) | std::uint64_t(y / s));
    counts.push_back({double(s) / double(std::max(image.width(), image.height())), double(boxes.size())});
  }
  return fit(std::move(counts));
}

namespace {

// Bounding boxes of blocks of kLeaf consecutive pieces (segments of one
// open path, or filled paths), then of pairs of those, up to one root: a
// box that falls inside one grid cell puts all its pieces in that cell, so
// a count visits about as many nodes as the set meets boxes, not one per
// segment.
constexpr std::size_t kLeaf = 16;
struct Box {
  dvec2 lo, hi;
};
struct Hierarchy {
  std::vector<std::vector<Box>> levels;  // levels[0]: one box per kLeaf pieces
  std::size_t pieces = 0;
};
template <class PieceBox>
Hierarchy buildHierarchy(std::size_t pieces, PieceBox&& pieceBox) {
  Hierarchy h;
  h.pieces = pieces;
  if (pieces == 0) return h;
  std::vector<Box> level((pieces + kLeaf - 1) / kLeaf);
  for (std::size_t b = 0; b < level.size(); ++b) {
    Box box = pieceBox(b * kLeaf);
    for (std::size_t i = b * kLeaf + 1; i < std::min(pieces, (b + 1) * kLeaf); ++i) {
      const Box q = pieceBox(i);
      box.lo = glm::min(box.lo, q.lo), box.hi = glm::max(box.hi, q.hi);
    }
    level[b] = box;
  }
  h.levels.push_back(std::move(level));
  while (h.levels.back().size() > 1) {
    const std::vector<Box>& below = h.levels.back();
    std::vector<Box> up((below.size() + 1) / 2);
    for (std::size_t i = 0; i < up.size(); ++i) {
      up[i] = below[2 * i];
      if (2 * i + 1 < below.size())
        up[i].lo = glm::min(up[i].lo, below[2 * i + 1].lo),
        up[i].hi = glm::max(up[i].hi, below[2 * i + 1].hi);
    }
    h.levels.push_back(std::move(up));
  }
  return h;
}

// Visits node `index` of `level`: one cell for a box inside one cell, else
// its children, else (a leaf) each piece exactly through `exact(i)`.
template <class Emit, class Exact>
void visit(const Hierarchy& h, std::size_t level, std::size_t index, dvec2 origin, double inv, Emit& emit,
           Exact& exact) {
  const Box& b = h.levels[level][index];
  const dvec2 lo = glm::floor((b.lo - origin) * inv), hi = glm::floor((b.hi - origin) * inv);
  if (lo == hi) {
    emit(std::int64_t(lo.x), std::int64_t(lo.y));
    return;
  }
  if (level == 0) {
    for (std::size_t i = index * kLeaf; i < std::min(h.pieces, (index + 1) * kLeaf); ++i) exact(i);
    return;
  }
  for (std::size_t c = 2 * index; c < std::min(h.levels[level - 1].size(), 2 * index + 2); ++c)
    visit(h, level - 1, c, origin, inv, emit, exact);
}

}  // namespace

BoxCount boxCountingDimension(const std::vector<mesh::Path2D>& paths, double sMin, double sMax, int sizes,
                              int offsets, GridOffsets reduce) {
  if (!(sMin > 0) || !(sMax > sMin) || !std::isfinite(sMax) || sizes < 3 || sizes > 1000 || offsets < 1 ||
      offsets > 1000)
    throwInput("box counting needs 0 < sMin < sMax, 3 … 1000 sizes and 1 … 1000 offsets");
  bool any = false;
  dvec2 lo(1e300), hi(-1e300);
  for (const mesh::Path2D& p : paths)
    for (const dvec2& q : p.points) lo = glm::min(lo, q), hi = glm::max(hi, q), any = true;
  if (!any) throwInput("box counting needs geometry");
  const double extent = std::max(hi.x - lo.x, hi.y - lo.y);
  if (extent / sMin > 1e9) throwInput("box counting: ", extent / sMin, " boxes across is more than 1e9");
  // One hierarchy over the filled paths, one over each open path's segments.
  std::vector<const mesh::Path2D*> filled;
  for (const mesh::Path2D& p : paths)
    if (p.filled && !p.points.empty()) {
      if (p.points.size() > 8) throwInput("box counting: a filled path has more than 8 corners");
      filled.push_back(&p);
    }
  auto pathBox = [](const mesh::Path2D& p) {
    Box b{p.points[0], p.points[0]};
    for (const dvec2& q : p.points) b.lo = glm::min(b.lo, q), b.hi = glm::max(b.hi, q);
    return b;
  };
  const Hierarchy polygons =
      buildHierarchy(filled.size(), [&](std::size_t i) { return pathBox(*filled[i]); });
  std::vector<std::pair<const mesh::Path2D*, Hierarchy>> lines;
  for (const mesh::Path2D& p : paths)
    if (!p.filled && !p.points.empty()) {
      if (p.points.size() == 1) {
        lines.emplace_back(&p, buildHierarchy(1, [&](std::size_t) { return Box{p.points[0], p.points[0]}; }));
      } else {
        lines.emplace_back(&p, buildHierarchy(p.points.size() - 1, [&](std::size_t i) {
          return Box{glm::min(p.points[i], p.points[i + 1]), glm::max(p.points[i], p.points[i + 1])};
        }));
      }
    }
  const std::vector<double> sizesList = logSpaced(sMin, sMax, sizes);
  // count(i, k): boxes of size i met on grid shift k.
  auto count = [&](std::size_t i, std::size_t k) -> std::int64_t {
    const double sz = sizesList[i], inv = 1.0 / sz;
    // Shift k + 1 of the R2 sequence (Roberts 2018): fractions of a box.
    const double kk = double(k + 1);
    const dvec2 shift(std::fmod(0.5 + kk * 0.7548776662466927, 1.0),
                      std::fmod(0.5 + kk * 0.5698402909980532, 1.0));
    const dvec2 origin = lo - shift * sz;
    std::vector<std::uint64_t> keys;
    std::uint64_t last = ~std::uint64_t(0);
    auto emit = [&](std::int64_t x, std::int64_t y) {
      const std::uint64_t c = key(x, y);
      if (c != last) keys.push_back(c), last = c;
    };
    std::vector<dvec2> poly;
    auto polygon = [&](std::size_t j) {
      poly.clear();
      for (const dvec2& q : filled[j]->points) poly.push_back((q - origin) * inv);
      polygonCells(poly, emit);
    };
    if (!polygons.levels.empty()) visit(polygons, polygons.levels.size() - 1, 0, origin, inv, emit, polygon);
    for (const auto& [path, h] : lines) {
      const std::vector<dvec2>& pts = path->points;
      auto segment = [&](std::size_t j) {
        if (pts.size() == 1) {
          const dvec2 q = glm::floor((pts[0] - origin) * inv);
          emit(std::int64_t(q.x), std::int64_t(q.y));
        } else {
          segmentCells((pts[j] - origin) * inv, (pts[j + 1] - origin) * inv, emit);
        }
      };
      visit(h, h.levels.size() - 1, 0, origin, inv, emit, segment);
    }
    std::sort(keys.begin(), keys.end());
    return std::unique(keys.begin(), keys.end()) - keys.begin();
  };
  // The first shift of every size, then as many more as the budget allows:
  // a grid of many boxes varies little with its shift, one of few boxes a lot.
  const std::size_t m = std::size_t(sizes);
  std::vector<std::int64_t> first(m);
  tbb::parallel_for(std::size_t{0}, m, [&](std::size_t i) { first[i] = count(i, 0); });
  std::vector<std::size_t> shifts(m), start(m + 1, 0);
  for (std::size_t i = 0; i < m; ++i) {
    const double want = std::ceil(double(kShiftBudget) / double(std::max<std::int64_t>(first[i], 1)));
    shifts[i] = std::size_t(std::clamp(want, double(std::min(offsets, kMinShifts)), double(offsets)));
    start[i + 1] = start[i] + shifts[i] - 1;
  }
  std::vector<std::int64_t> more(start[m]);
  tbb::parallel_for(std::size_t{0}, more.size(), [&](std::size_t t) {
    const std::size_t i = std::size_t(std::upper_bound(start.begin(), start.end(), t) - start.begin()) - 1;
    more[t] = count(i, t - start[i] + 1);
  });
  std::vector<std::pair<double, double>> counts;
  int fewest = offsets, most = 0;
  for (std::size_t i = 0; i < m; ++i) {
    std::int64_t least = first[i], sum = first[i];
    for (std::size_t t = start[i]; t < start[i + 1]; ++t) least = std::min(least, more[t]), sum += more[t];
    counts.push_back(
        {sizesList[i], reduce == GridOffsets::kMinimum ? double(least) : double(sum) / double(shifts[i])});
    fewest = std::min(fewest, int(shifts[i])), most = std::max(most, int(shifts[i]));
  }
  BoxCount r = fitWithCorrections(std::move(counts), reduce == GridOffsets::kMean, !filled.empty());
  r.shiftsMin = fewest, r.shiftsMax = most;
  return r;
}

namespace {

std::int64_t within(const std::vector<double>& sorted, double r) {
  return std::int64_t(std::upper_bound(sorted.begin(), sorted.end(), r) - sorted.begin());
}

}  // namespace

BoxCount massRadiusFit(const Grid<std::uint8_t>& image, dvec2 centre, double rMin, double rMax, int sizes) {
  if (!(rMin > 0) || !(rMax >= 2 * rMin) || !std::isfinite(rMax) || sizes < 3 || sizes > 1000)
    throwInput("mass-radius needs 0 < 2·rMin ≤ rMax and 3 … 1000 radii");
  std::vector<double> radius;  // distance of every set pixel, sorted
  for (std::int64_t y = 0; y < image.height(); ++y)
    for (std::int64_t x = 0; x < image.width(); ++x)
      if (image(x, y)) radius.push_back(std::hypot(double(x) - centre.x, double(y) - centre.y));
  std::sort(radius.begin(), radius.end());
  std::vector<std::pair<double, double>> counts;
  for (double r : logSpaced(rMin, rMax, sizes)) counts.push_back({1.0 / r, double(within(radius, r))});
  BoxCount b = fit(std::move(counts));
  for (auto& c : b.counts) c.first = 1.0 / c.first;
  b.scaleMin = rMin, b.scaleMax = rMax;
  // The local slopes of disjoint factors of 2, rMin · 2^j … rMin · 2^(j+1).
  std::vector<double> local;
  for (double r = rMin; r * 2 <= rMax * (1 + 1e-12); r *= 2) {
    const double inner = double(within(radius, r)), outer = double(within(radius, 2 * r));
    local.push_back(std::log(std::max(outer, 1.0) / std::max(inner, 1.0)) / std::log(2.0));
  }
  b.model = "log-log slope";
  if (local.size() >= 2) {
    double mean = 0, ss = 0;
    for (double d : local) mean += d;
    mean /= double(local.size());
    for (double d : local) ss += (d - mean) * (d - mean);
    b.standardError = std::sqrt(ss / double(local.size() - 1) / double(local.size()));
    b.confidence = studentT975(int(local.size()) - 1) * b.standardError;
  } else {
    b.standardError = b.confidence = std::numeric_limits<double>::infinity();
  }
  return b;
}

double massRadiusDimension(const Grid<std::uint8_t>& image, dvec2 centre, double rMin, double rMax) {
  if (!(rMin > 0) || !(rMax > rMin)) throwInput("mass-radius needs 0 < rMin < rMax");
  std::vector<double> radii;  // distance of every set pixel, sorted
  for (std::int64_t y = 0; y < image.height(); ++y)
    for (std::int64_t x = 0; x < image.width(); ++x)
      if (image(x, y)) radii.push_back(std::hypot(double(x) - centre.x, double(y) - centre.y));
  std::sort(radii.begin(), radii.end());
  std::vector<std::pair<double, double>> counts;
  for (double r = rMin; r <= rMax * (1 + 1e-9); r *= std::sqrt(2.0))
    counts.push_back({1.0 / r, double(within(radii, r))});
  return fit(std::move(counts)).dimension;
}

double radiusOfGyration(const Grid<std::uint8_t>& image) {
  double n = 0, sx = 0, sy = 0, sxx = 0;
  for (std::int64_t y = 0; y < image.height(); ++y)
    for (std::int64_t x = 0; x < image.width(); ++x)
      if (image(x, y))
        n += 1, sx += double(x), sy += double(y), sxx += double(x) * double(x) + double(y) * double(y);
  if (n == 0) return 0;
  return std::sqrt(std::max(0.0, sxx / n - (sx * sx + sy * sy) / (n * n)));
}

std::vector<dvec2> samplePolyline(const std::vector<dvec2>& line, int perSegment) {
  std::vector<dvec2> out;
  for (std::size_t i = 0; i + 1 < line.size(); ++i)
    for (int k = 0; k < perSegment; ++k)
      out.push_back(line[i] + (line[i + 1] - line[i]) * (double(k) / perSegment));
  if (!line.empty()) out.push_back(line.back());
  return out;
}

}  // namespace proc::fractal
