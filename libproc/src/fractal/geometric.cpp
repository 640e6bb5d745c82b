#include "proc/fractal/geometric.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <unordered_set>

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

BoxCount fit(std::vector<std::pair<double, std::int64_t>> counts) {
  BoxCount r;
  r.counts = std::move(counts);
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = double(r.counts.size());
  for (const auto& [s, c] : r.counts) {
    const double x = std::log(1.0 / s), y = std::log(double(std::max<std::int64_t>(c, 1)));
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  const double den = n * sxx - sx * sx;
  r.dimension = den != 0 ? (n * sxy - sx * sy) / den : 0.0;
  return r;
}

}  // namespace

BoxCount boxCountingDimension(const std::vector<dvec2>& points, int base, int kMin, int kMax) {
  if (points.empty() || base < 2 || kMin < 0 || kMax < kMin || kMax > 30)
    throwInput("box counting needs points and 0 <= kMin <= kMax <= 30");
  dvec2 lo = points[0], hi = points[0];
  for (const dvec2& p : points) lo = glm::min(lo, p), hi = glm::max(hi, p);
  const double extent = std::max(hi.x - lo.x, hi.y - lo.y);
  std::vector<std::pair<double, std::int64_t>> counts;
  for (int k = kMin; k <= kMax; ++k) {
    const double cells = std::pow(double(base), k), s = extent / cells;
    std::unordered_set<std::uint64_t> boxes;
    for (const dvec2& p : points) {
      const auto bx = std::uint64_t(std::min(std::floor((p.x - lo.x) / s), cells - 1));
      const auto by = std::uint64_t(std::min(std::floor((p.y - lo.y) / s), cells - 1));
      boxes.insert((bx << 32) | by);
    }
    counts.push_back({s / extent, std::int64_t(boxes.size())});
  }
  return fit(std::move(counts));
}

BoxCount boxCountingDimension(const Grid<std::uint8_t>& image, int base, int kMin, int kMax) {
  std::vector<std::pair<double, std::int64_t>> counts;
  for (int k = kMin; k <= kMax; ++k) {
    const std::int64_t s = std::int64_t(std::pow(double(base), k));
    std::unordered_set<std::uint64_t> boxes;
    for (std::int64_t y = 0; y < image.height(); ++y)
      for (std::int64_t x = 0; x < image.width(); ++x)
        if (image(x, y)) boxes.insert((std::uint64_t(x / s) << 32) | std::uint64_t(y / s));
    counts.push_back(
        {double(s) / double(std::max(image.width(), image.height())), std::int64_t(boxes.size())});
  }
  return fit(std::move(counts));
}

double massRadiusDimension(const Grid<std::uint8_t>& image, dvec2 centre, double rMin, double rMax) {
  if (!(rMin > 0) || !(rMax > rMin)) throwInput("mass-radius needs 0 < rMin < rMax");
  std::vector<double> radii;  // distance of every set pixel, sorted
  for (std::int64_t y = 0; y < image.height(); ++y)
    for (std::int64_t x = 0; x < image.width(); ++x)
      if (image(x, y)) radii.push_back(std::hypot(double(x) - centre.x, double(y) - centre.y));
  std::sort(radii.begin(), radii.end());
  std::vector<std::pair<double, std::int64_t>> counts;
  for (double r = rMin; r <= rMax * (1 + 1e-9); r *= std::sqrt(2.0))
    counts.push_back(
        {1.0 / r, std::int64_t(std::upper_bound(radii.begin(), radii.end(), r) - radii.begin())});
  return fit(std::move(counts)).dimension;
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
