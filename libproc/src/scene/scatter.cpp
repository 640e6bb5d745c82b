// Scattering (see scatter.hpp): surfaces sampled from above, Poisson
// candidates per world cell, Matérn II thinning, the surface rules, a count
// met by priority.
#include "proc/scene/scatter.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat2x2.hpp>
#include <glm/matrix.hpp>

#include "proc/core/error.hpp"
#include "proc/core/format.hpp"
#include "proc/core/memory.hpp"
#include "proc/core/rng.hpp"
#include "proc/mesh/heightfield_mesh.hpp"

namespace proc::scene {

namespace {

constexpr double kPi = 3.14159265358979323846;

dvec3 apply(const glm::dmat4& m, const dvec3& p) { return dvec3(m * glm::dvec4(p, 1.0)); }

// The unit normal of triangle abc facing up (y ≥ 0); false if degenerate.
bool upNormal(const dvec3& a, const dvec3& b, const dvec3& c, dvec3& n) {
  n = glm::cross(b - a, c - a);
  const double len = glm::length(n);
  if (!(len > 0) || !std::isfinite(len)) return false;
  n /= len;
  if (n.y < 0) n = -n;
  return true;
}

}  // namespace

ScatterSurface ScatterSurface::fromGrid(const Grid<float>& h, double heightScale, const glm::dmat4& T) {
  if (h.width() < 2 || h.height() < 2) throwInput("a scatter surface needs at least 2×2 samples");
  // In place when local XZ maps onto world XZ and local Y onto world Y.
  const double eps = 1e-12 * (std::abs(T[0][0]) + std::abs(T[2][2]) + std::abs(T[1][1]));
  const bool upright = std::abs(T[1][0]) <= eps && std::abs(T[1][2]) <= eps && std::abs(T[0][1]) <= eps &&
                       std::abs(T[2][1]) <= eps && T[1][1] * heightScale != 0;
  if (!upright) {
    mesh::HeightfieldMeshOptions mo;
    mo.heightScale = heightScale;
    mo.uvs = false;
    return fromMesh(mesh::heightfieldToMesh(h, mo, nullptr), T);
  }
  ScatterSurface s;
  s.grid_ = true;
  s.heights_ = h;
  s.transform_ = T;
  s.heightScale_ = heightScale;
  const glm::dmat2 A(dvec2(T[0][0], T[0][2]), dvec2(T[2][0], T[2][2]));
  s.toLocal_ = glm::inverse(A);
  const double sp = h.cellSpacing();
  const dvec2 o = h.origin();
  bool first = true;
  for (int c = 0; c < 4; ++c) {
    const dvec3 w = apply(T, dvec3(o.x + ((c & 1) ? double(h.width() - 1) * sp : 0.0), 0.0,
                                   o.y + ((c & 2) ? double(h.height() - 1) * sp : 0.0)));
    const dvec2 xz(w.x, w.z);
    s.lo_ = first ? xz : glm::min(s.lo_, xz);
    s.hi_ = first ? xz : glm::max(s.hi_, xz);
    first = false;
  }
  return s;
}

ScatterSurface ScatterSurface::fromMesh(const mesh::TriMesh& m, const glm::dmat4& T) {
  ScatterSurface s;
  const std::size_t nv = m.positions.size(), nt = m.indices.size() / 3;
  if (nt == 0) throwInput("a scatter surface needs triangles");
  checkMemory(std::uint64_t(nv) * sizeof(dvec3) + std::uint64_t(nt) * 24, "the scatter surface");
  s.vertices_.resize(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    s.vertices_[i] = apply(T, m.worldPosition(i));
    if (!std::isfinite(s.vertices_[i].x) || !std::isfinite(s.vertices_[i].y) ||
        !std::isfinite(s.vertices_[i].z))
      throwInput("scatter surface vertex ", i, " is not finite");
  }
  s.indices_ = m.indices;
  s.lo_ = s.hi_ = dvec2(s.vertices_[0].x, s.vertices_[0].z);
  for (const dvec3& v : s.vertices_) {
    s.lo_ = glm::min(s.lo_, dvec2(v.x, v.z));
    s.hi_ = glm::max(s.hi_, dvec2(v.x, v.z));
  }
  // About one triangle per bin, at most 4096 bins a side.
  const dvec2 ext = glm::max(s.hi_ - s.lo_, dvec2(1e-300));
  s.binSize_ = std::max(std::sqrt(ext.x * ext.y / double(nt)), std::max(ext.x, ext.y) / 4096.0);
  s.binsX_ = std::clamp<std::int64_t>(std::int64_t(ext.x / s.binSize_) + 1, 1, 4096);
  s.binsZ_ = std::clamp<std::int64_t>(std::int64_t(ext.y / s.binSize_) + 1, 1, 4096);
  auto binRange = [&](std::size_t t, std::int64_t& x0, std::int64_t& x1, std::int64_t& z0, std::int64_t& z1) {
    dvec2 lo(std::numeric_limits<double>::infinity()), hi(-lo);
    for (int k = 0; k < 3; ++k) {
      const dvec3& v = s.vertices_[s.indices_[3 * t + std::size_t(k)]];
      lo = glm::min(lo, dvec2(v.x, v.z));
      hi = glm::max(hi, dvec2(v.x, v.z));
    }
    x0 = std::clamp<std::int64_t>(std::int64_t((lo.x - s.lo_.x) / s.binSize_), 0, s.binsX_ - 1);
    x1 = std::clamp<std::int64_t>(std::int64_t((hi.x - s.lo_.x) / s.binSize_), 0, s.binsX_ - 1);
    z0 = std::clamp<std::int64_t>(std::int64_t((lo.y - s.lo_.y) / s.binSize_), 0, s.binsZ_ - 1);
    z1 = std::clamp<std::int64_t>(std::int64_t((hi.y - s.lo_.y) / s.binSize_), 0, s.binsZ_ - 1);
  };
  // The (triangle, bin) pairs first, counted without visiting them: long
  // thin triangles across the whole surface could make them N².
  std::uint64_t total = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    std::int64_t x0, x1, z0, z1;
    binRange(t, x0, x1, z0, z1);
    total += std::uint64_t((x1 - x0 + 1) * (z1 - z0 + 1));
  }
  if (total > 64 * std::uint64_t(nt) + (std::uint64_t(1) << 24))
    throwInput("the scatter surface's triangles overlap too much seen from above (", total,
               " triangle-cell pairs for ", nt, " triangles)");
  checkMemory(total * 4, "the scatter surface's bins");
  if (total >= (std::uint64_t(1) << 32)) throwLimit("scatter surface: too many triangle bins");
  std::vector<std::uint64_t> counts(std::size_t(s.binsX_ * s.binsZ_) + 1, 0);
  for (std::size_t t = 0; t < nt; ++t) {
    std::int64_t x0, x1, z0, z1;
    binRange(t, x0, x1, z0, z1);
    for (std::int64_t z = z0; z <= z1; ++z)
      for (std::int64_t x = x0; x <= x1; ++x) ++counts[std::size_t(z * s.binsX_ + x) + 1];
  }
  s.binStart_.resize(counts.size());
  for (std::size_t i = 1; i < counts.size(); ++i) counts[i] += counts[i - 1];
  for (std::size_t i = 0; i < counts.size(); ++i) s.binStart_[i] = std::uint32_t(counts[i]);
  s.binTris_.resize(total);
  std::vector<std::uint32_t> fill(s.binStart_.begin(), s.binStart_.end() - 1);
  for (std::size_t t = 0; t < nt; ++t) {
    std::int64_t x0, x1, z0, z1;
    binRange(t, x0, x1, z0, z1);
    for (std::int64_t z = z0; z <= z1; ++z)
      for (std::int64_t x = x0; x <= x1; ++x)
        s.binTris_[fill[std::size_t(z * s.binsX_ + x)]++] = std::uint32_t(t);
  }
  return s;
}

bool ScatterSurface::sample(dvec2 xz, dvec3& point, dvec3& normal) const {
  if (empty()) return false;
  if (!(xz.x >= lo_.x && xz.x <= hi_.x && xz.y >= lo_.y && xz.y <= hi_.y)) return false;
  return grid_ ? sampleGrid(xz, point, normal) : sampleMesh(xz, point, normal);
}

bool ScatterSurface::sampleGrid(dvec2 xz, dvec3& point, dvec3& normal) const {
  const glm::dmat4& T = transform_;
  const dvec2 local = toLocal_ * (xz - dvec2(T[3][0], T[3][2]));
  const double sp = heights_.cellSpacing();
  const std::int64_t W = heights_.width(), H = heights_.height();
  const double gx = (local.x - heights_.origin().x) / sp, gy = (local.y - heights_.origin().y) / sp;
  if (!(gx >= 0 && gy >= 0 && gx <= double(W - 1) && gy <= double(H - 1))) return false;
  const std::int64_t ix = std::min<std::int64_t>(std::int64_t(gx), W - 2);
  const std::int64_t iy = std::min<std::int64_t>(std::int64_t(gy), H - 2);
  const double fu = gx - double(ix), fv = gy - double(iy);
  const float* d = heights_.data();
  auto vertex = [&](std::int64_t x, std::int64_t y) {
    return apply(T, dvec3(heights_.origin().x + double(x) * sp, double(d[y * W + x]) * heightScale_,
                          heights_.origin().y + double(y) * sp));
  };
  // The renderer's split of each cell (surface.cpp): the same surface.
  dvec3 a, b, c;
  double ba, bb, bc;
  if (fu + fv <= 1.0) {
    a = vertex(ix, iy), b = vertex(ix + 1, iy), c = vertex(ix, iy + 1);
    ba = 1 - fu - fv, bb = fu, bc = fv;
  } else {
    a = vertex(ix + 1, iy + 1), b = vertex(ix, iy + 1), c = vertex(ix + 1, iy);
    ba = fu + fv - 1, bb = 1 - fu, bc = 1 - fv;
  }
  point = ba * a + bb * b + bc * c;
  point.x = xz.x, point.z = xz.y;
  if (!upNormal(a, b, c, normal)) normal = dvec3(0, 1, 0);
  return true;
}

bool ScatterSurface::sampleMesh(dvec2 xz, dvec3& point, dvec3& normal) const {
  const std::int64_t bx = std::clamp<std::int64_t>(std::int64_t((xz.x - lo_.x) / binSize_), 0, binsX_ - 1);
  const std::int64_t bz = std::clamp<std::int64_t>(std::int64_t((xz.y - lo_.y) / binSize_), 0, binsZ_ - 1);
  const std::size_t bin = std::size_t(bz * binsX_ + bx);
  bool found = false;
  for (std::uint32_t k = binStart_[bin]; k < binStart_[bin + 1]; ++k) {
    const std::uint32_t t = binTris_[k];
    const dvec3& a = vertices_[indices_[3 * std::size_t(t)]];
    const dvec3& b = vertices_[indices_[3 * std::size_t(t) + 1]];
    const dvec3& c = vertices_[indices_[3 * std::size_t(t) + 2]];
    // Barycentrics in XZ.
    const double det = (b.x - a.x) * (c.z - a.z) - (c.x - a.x) * (b.z - a.z);
    if (det == 0 || !std::isfinite(det)) continue;
    const double u = ((xz.x - a.x) * (c.z - a.z) - (c.x - a.x) * (xz.y - a.z)) / det;
    const double v = ((b.x - a.x) * (xz.y - a.z) - (xz.x - a.x) * (b.z - a.z)) / det;
    constexpr double kEdge = -1e-12;
    if (u < kEdge || v < kEdge || u + v > 1 - kEdge) continue;
    const double y = a.y + u * (b.y - a.y) + v * (c.y - a.y);
    if (found && y <= point.y) continue;
    dvec3 n;
    if (!upNormal(a, b, c, n)) continue;
    point = dvec3(xz.x, y, xz.y);
    normal = n;
    found = true;
  }
  return found;
}

double maxScatterDensity(double d) {
  return d > 0 ? 0.9 / (kPi * d * d) : std::numeric_limits<double>::infinity();
}

namespace {

struct Candidate {
  dvec2 xz;
  std::uint64_t priority;
};

// Levels of the candidate hashes: the count of a cell, then per candidate
// its position, priority and draws.
constexpr std::uint64_t kCountLevel = 1, kCandidateLevel = 16;

// Poisson(mean) from a uniform, by the inverse CDF (mean ≤ ~8 here).
int poisson(double mean, double u) {
  double p = std::exp(-mean), cdf = p;
  int k = 0;
  while (u > cdf && k < 1000) {
    ++k;
    p *= mean / double(k);
    cdf += p;
  }
  return k;
}

struct Counts {
  std::int64_t candidates = 0, spacing = 0, offSurface = 0, slope = 0, height = 0, map = 0;
};

// One pass at candidate intensity `lambda` (per square unit).
std::vector<Placement> scatterAt(const ScatterSurface& surface, const ScatterRules& r, double lambda,
                                 Counts& counts) {
  const double d = r.minDistance;
  // Cells at least d wide (neighbours within d are in the 3×3 around), with
  // about 4 candidates or fewer each.
  const double cs = std::max(d, std::sqrt(4.0 / lambda));
  const dvec2 lo = surface.lo() - dvec2(d), hi = surface.hi() + dvec2(d);
  const double cx0 = std::floor(lo.x / cs), cz0 = std::floor(lo.y / cs);
  const double cx1 = std::floor(hi.x / cs), cz1 = std::floor(hi.y / cs);
  const double cells = (cx1 - cx0 + 1) * (cz1 - cz0 + 1);
  const double expected = lambda * (hi.x - lo.x + cs) * (hi.y - lo.y + cs);
  if (!(cells < 1e12) || !(expected < 1e12))
    throwLimit("scatter: ", shortest(expected), " candidates over ", shortest(cells), " cells");
  // Cell indices are int64 and positions (index + u)·cs must stay exact.
  constexpr double kMaxCell = 4503599627370496.0;  // 2^52
  if (!(std::abs(cx0) < kMaxCell && std::abs(cz0) < kMaxCell && std::abs(cx1) < kMaxCell &&
        std::abs(cz1) < kMaxCell))
    throwInput("the scatter surface lies too far from the origin (",
               shortest(std::max(std::abs(lo.x), std::abs(lo.y))), ") for cells of ", shortest(cs),
               ": at most 2^52 cells out");

  // The candidates, their cells, and what the placements become: a
  // Placement and a render instance (with Embree's ~1 KiB) each — at most
  // one per candidate, thinned to Matérn II's share.
  const double area = (hi.x - lo.x + cs) * (hi.y - lo.y + cs);
  const double placed =
      d > 0 ? std::min(expected, (1 - std::exp(-lambda * kPi * d * d)) / (kPi * d * d) * area) : expected;
  checkMemory(std::uint64_t(expected * 1.2 + 64) * sizeof(Candidate) + std::uint64_t(cells + 1) * 8 +
                  std::uint64_t(placed * 1.1 + 64) * (sizeof(Placement) + 1200),
              "the scatter candidates and placements");
  const std::int64_t nx = std::int64_t(cx1 - cx0) + 1, nz = std::int64_t(cz1 - cz0) + 1;
  const std::int64_t ix0 = std::int64_t(cx0), iz0 = std::int64_t(cz0);
  const double mean = lambda * cs * cs;
  std::vector<std::uint64_t> start(std::size_t(nx * nz) + 1, 0);
  std::vector<Candidate> cand;
  cand.reserve(std::size_t(expected * 1.1 + 16));
  for (std::int64_t z = 0; z < nz; ++z)
    for (std::int64_t x = 0; x < nx; ++x) {
      const std::int64_t gx = ix0 + x, gz = iz0 + z;
      const int k = poisson(mean, rng::uniform(r.seed, gx, gz, kCountLevel));
      for (int i = 0; i < k; ++i) {
        const std::uint64_t h = rng::hash(r.seed, gx, gz, kCandidateLevel + 4 * std::uint64_t(i));
        const double u = rng::toUniform(h), v = rng::toUniform(rng::mix64(h));
        cand.push_back({dvec2((double(gx) + u) * cs, (double(gz) + v) * cs),
                        rng::hash(r.seed, gx, gz, kCandidateLevel + 4 * std::uint64_t(i) + 1)});
      }
      start[std::size_t(z * nx + x) + 1] = cand.size();
    }
  std::vector<Placement> out;
  const double d2 = d * d;
  const double cosSlope = std::cos(std::clamp(r.slopeMax, 0.0, 90.0) * kPi / 180.0);
  for (std::int64_t z = 0; z < nz; ++z)
    for (std::int64_t x = 0; x < nx; ++x)
      for (std::uint64_t ci = start[std::size_t(z * nx + x)]; ci < start[std::size_t(z * nx + x) + 1]; ++ci) {
        const Candidate& c = cand[ci];
        if (c.xz.x < surface.lo().x || c.xz.x > surface.hi().x || c.xz.y < surface.lo().y ||
            c.xz.y > surface.hi().y)
          continue;  // a neighbour only
        ++counts.candidates;
        bool keep = true;
        if (d > 0) {
          for (std::int64_t zz = std::max<std::int64_t>(z - 1, 0); keep && zz <= std::min(z + 1, nz - 1);
               ++zz)
            for (std::int64_t xx = std::max<std::int64_t>(x - 1, 0); keep && xx <= std::min(x + 1, nx - 1);
                 ++xx)
              for (std::uint64_t oi = start[std::size_t(zz * nx + xx)];
                   oi < start[std::size_t(zz * nx + xx) + 1]; ++oi) {
                if (oi == ci) continue;
                const Candidate& o = cand[oi];
                const dvec2 dd = o.xz - c.xz;
                if (glm::dot(dd, dd) >= d2) continue;
                // Higher priority wins; equal hashes (never seen) by position.
                if (o.priority > c.priority || (o.priority == c.priority &&
                                                (o.xz.x < c.xz.x || (o.xz.x == c.xz.x && o.xz.y < c.xz.y)))) {
                  keep = false;
                  break;
                }
              }
          if (!keep) {
            ++counts.spacing;
            continue;
          }
        }
        dvec3 p, n;
        if (!surface.sample(c.xz, p, n)) {
          ++counts.offSurface;
          continue;
        }
        if (n.y < cosSlope - 1e-12) {
          ++counts.slope;
          continue;
        }
        if (p.y < r.heightRange.x || p.y > r.heightRange.y) {
          ++counts.height;
          continue;
        }
        const std::uint64_t draws = rng::mix64(c.priority ^ 0xA0761D6478BD642Full);
        if (r.densityMap) {
          const double keepP = std::clamp(r.densityMap(c.xz), 0.0, 1.0);
          if (!(rng::toUniform(draws) < keepP)) {
            ++counts.map;
            continue;
          }
        }
        const std::uint64_t h2 = rng::mix64(draws), h3 = rng::mix64(h2), h4 = rng::mix64(h3);
        const double turn = r.randomTurn ? rng::toUniform(h2) * 2 * kPi : 0.0;
        const double scale = r.scaleRange.x + (r.scaleRange.y - r.scaleRange.x) * rng::toUniform(h3);
        glm::dmat4 M = glm::translate(glm::dmat4(1.0), p);
        if (r.alignNormal) {
          const dvec3 up(0, 1, 0), axis = glm::cross(up, n);
          const double s = glm::length(axis);
          if (s > 1e-12) M = glm::rotate(M, std::atan2(s, glm::dot(up, n)), axis / s);
        }
        M = glm::rotate(M, turn, dvec3(0, 1, 0));
        M = glm::scale(M, dvec3(scale));
        out.push_back({M, std::uint32_t(h4 % std::uint64_t(std::max(r.choices, 1))), c.priority});
      }
  return out;
}

}  // namespace

std::vector<Placement> scatter(const ScatterSurface& surface, const ScatterRules& r, Stats* stats,
                               std::vector<std::string>* warnings) {
  StageTimer timer(stats, "scatter");
  if (!(r.minDistance >= 0) || !std::isfinite(r.minDistance)) throwInput("min_distance must be finite, ≥ 0");
  if (!(r.scaleRange.x > 0) || !(r.scaleRange.y >= r.scaleRange.x) || !std::isfinite(r.scaleRange.y))
    throwInput("scale_range must be [lo, hi] with 0 < lo ≤ hi");
  const double maxDensity = maxScatterDensity(r.minDistance);
  const double area = std::max((surface.hi().x - surface.lo().x) * (surface.hi().y - surface.lo().y), 0.0);
  // The intensity of raw candidates that thins (Matérn II) to `density`:
  // density = (1 − e^{−λπd²}) / (πd²).
  auto lambdaFor = [&](double density) {
    if (r.minDistance <= 0) return density;
    const double a = kPi * r.minDistance * r.minDistance;
    return -std::log1p(-density * a) / a;
  };
  Counts counts;
  std::vector<Placement> out;
  if (r.count <= 0) {
    if (!(r.density > 0) || !std::isfinite(r.density)) throwInput("a scatter needs a density > 0 or a count");
    if (r.density > maxDensity)
      throwInput("density ", shortest(r.density), " is more than min_distance ", shortest(r.minDistance),
                 " allows (at most ", shortest(maxDensity), " per square unit)");
    out = scatterAt(surface, r, lambdaFor(r.density), counts);
  } else {
    if (!(area > 0)) throwInput("the scatter surface has no area seen from above");
    // The fraction of the surface the rules keep, on a 128² lattice.
    int kept = 0;
    constexpr int kN = 128;
    const double cosSlope = std::cos(std::clamp(r.slopeMax, 0.0, 90.0) * kPi / 180.0);
    double mapSum = 0;
    for (int j = 0; j < kN; ++j)
      for (int i = 0; i < kN; ++i) {
        const dvec2 xz = surface.lo() + (dvec2(i, j) + 0.5) / double(kN) * (surface.hi() - surface.lo());
        dvec3 p, n;
        if (!surface.sample(xz, p, n) || n.y < cosSlope - 1e-12 || p.y < r.heightRange.x ||
            p.y > r.heightRange.y)
          continue;
        ++kept;
        mapSum += r.densityMap ? std::clamp(r.densityMap(xz), 0.0, 1.0) : 1.0;
      }
    const double fraction = std::max(mapSum, 0.5) / double(kN * kN);
    double density = std::min(1.1 * double(r.count) / (area * fraction), maxDensity);
    (void)kept;
    for (int attempt = 0; attempt < 4; ++attempt) {
      counts = Counts{};
      out = scatterAt(surface, r, lambdaFor(density), counts);
      if (std::int64_t(out.size()) >= r.count || density >= maxDensity) break;
      density =
          std::min(density * 1.2 * double(r.count) / std::max<double>(double(out.size()), 1.0), maxDensity);
    }
    if (std::int64_t(out.size()) > r.count) {
      std::nth_element(out.begin(), out.begin() + r.count, out.end(),
                       [](const Placement& a, const Placement& b) { return a.priority > b.priority; });
      out.resize(std::size_t(r.count));
    } else if (std::int64_t(out.size()) < r.count && warnings) {
      warnings->push_back(cat("scatter: ", out.size(), " of ", r.count,
                              " placed: the surface rules and min_distance allow no more"));
    }
  }
  std::sort(out.begin(), out.end(),
            [](const Placement& a, const Placement& b) { return a.priority > b.priority; });
  if (stats) {
    stats->addCount("scatter.candidates", counts.candidates);
    stats->addCount("scatter.placed", std::int64_t(out.size()));
    stats->addCount("scatter.spacing", counts.spacing);
    stats->addCount("scatter.off_surface", counts.offSurface);
    stats->addCount("scatter.slope", counts.slope);
    stats->addCount("scatter.height", counts.height);
    stats->addCount("scatter.map", counts.map);
  }
  return out;
}

}  // namespace proc::scene
