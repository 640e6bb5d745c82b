#include "proc/mesh/branch_mesh.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <unordered_map>

#include <glm/geometric.hpp>

#include "proc/core/error.hpp"
#include "proc/core/memory.hpp"

namespace proc::mesh {

namespace {

constexpr double kTwoPi = 6.283185307179586;
constexpr double kContinueDot = -0.17364817766693033;  // cos 100°: the sharpest bend a tube follows
constexpr double kMaxMitre = 2.0;
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

bool usable(const CurveSet& c, std::size_t s) {
  const std::uint32_t a = c.segmentStart[s];
  const vec3 p = c.points[a], q = c.points[a + 1];
  const float r0 = c.radii[a], r1 = c.radii[a + 1];
  return p != q && r0 > 0 && r1 > 0 && std::isfinite(r0) && std::isfinite(r1) &&
         std::isfinite(p.x + p.y + p.z + q.x + q.y + q.z);
}

struct JointKey {
  std::uint32_t x, y, z, r;
  bool operator==(const JointKey&) const = default;
};
struct JointHash {
  std::size_t operator()(const JointKey& k) const {
    std::uint64_t h = (std::uint64_t(k.x) << 32 | k.y) * 0x9E3779B97F4A7C15ull;
    h ^= (std::uint64_t(k.z) << 32 | k.r) + 0x632BE59BD9B4E019ull + (h << 6) + (h >> 2);
    return std::size_t(h ^ (h >> 29));
  }
};
JointKey keyOf(const CurveSet& c, std::uint32_t point) {
  const vec3 p = c.points[point] + vec3(0.0f);  // + 0 folds −0 into +0
  return {std::bit_cast<std::uint32_t>(p.x), std::bit_cast<std::uint32_t>(p.y),
          std::bit_cast<std::uint32_t>(p.z), std::bit_cast<std::uint32_t>(c.radii[point])};
}

// Tubes as chains of segment indices: next[s] continues s, kNone ends it.
struct Chains {
  std::vector<std::uint32_t> next;
  std::vector<std::uint32_t> heads;  // first segment of every tube
  std::int64_t skipped = 0;
  std::uint64_t rings = 0;  // points over all tubes
};

Chains chainsOf(const CurveSet& c) {
  const std::size_t n = c.segmentCount();
  for (std::size_t s = 0; s < n; ++s)
    if (std::size_t(c.segmentStart[s]) + 1 >= c.points.size() || c.radii.size() != c.points.size())
      throwInternal("CurveSet: segment ", s, " has no end point or radii are missing");
  Chains ch;
  ch.next.assign(n, kNone);
  std::vector<std::uint8_t> ok(n);
  for (std::size_t s = 0; s < n; ++s) {
    ok[s] = usable(c, s);
    ch.skipped += !ok[s];
  }
  // The segment each one may continue: the recorded parent (same radius at
  // the joint), or else the first segment ending at its start's position and
  // radius.
  const bool recorded = c.parents.size() == n;
  if (!c.parents.empty() && !recorded)
    throwInternal("CurveSet: ", c.parents.size(), " parents for ", n, " segments");
  std::unordered_map<JointKey, std::uint32_t, JointHash> ends;
  if (!recorded) {
    ends.reserve(n);
    for (std::size_t s = 0; s < n; ++s)
      if (ok[s]) ends.emplace(keyOf(c, c.segmentStart[s] + 1), std::uint32_t(s));
  }
  auto incoming = [&](std::size_t s) -> std::uint32_t {
    if (recorded) {
      const std::uint32_t p = c.parents[s];
      if (p == CurveSet::kNoParent || p >= n || !ok[p]) return kNone;
      const std::uint32_t a = c.segmentStart[s], e = c.segmentStart[p] + 1;
      return c.points[a] == c.points[e] && c.radii[a] == c.radii[e] ? p : kNone;
    }
    const auto it = ends.find(keyOf(c, c.segmentStart[s]));
    return it == ends.end() || it->second == s ? kNone : it->second;
  };
  auto dir = [&](std::size_t s) {
    const std::uint32_t a = c.segmentStart[s];
    return glm::normalize(dvec3(c.points[a + 1]) - dvec3(c.points[a]));
  };
  std::vector<double> best(n, kContinueDot);
  std::vector<std::uint8_t> hasPrev(n);
  for (std::size_t s = 0; s < n; ++s) {
    if (!ok[s]) continue;
    const std::uint32_t i = incoming(s);
    if (i == kNone) continue;
    const double d = glm::dot(dir(i), dir(s));
    if (d > best[i]) best[i] = d, ch.next[i] = std::uint32_t(s);
  }
  for (std::size_t s = 0; s < n; ++s)
    if (ch.next[s] != kNone) hasPrev[ch.next[s]] = 1;
  // Walk the chains from their heads; what is left are closed loops (a
  // Koch island), cut open where the walk started.
  std::vector<std::uint8_t> seen(n);
  auto walk = [&](std::uint32_t head) {
    ch.heads.push_back(head);
    ch.rings += 1;
    for (std::uint32_t k = head; k != kNone; k = ch.next[k]) {
      seen[k] = 1;
      ch.rings += 1;
      if (ch.next[k] != kNone && seen[ch.next[k]]) {
        ch.next[k] = kNone;
        break;
      }
    }
  };
  for (std::size_t s = 0; s < n; ++s)
    if (ok[s] && !hasPrev[s]) walk(std::uint32_t(s));
  for (std::size_t s = 0; s < n; ++s)
    if (ok[s] && !seen[s]) walk(std::uint32_t(s));
  return ch;
}

// Any unit vector perpendicular to t.
dvec3 perpendicular(const dvec3& t) {
  const dvec3 a = std::fabs(t.x) < 0.9 ? dvec3(1, 0, 0) : dvec3(0, 1, 0);
  return glm::normalize(glm::cross(t, a));
}

std::uint64_t vertexCount(std::uint64_t rings, int sides) { return mulSat(rings, std::uint64_t(sides + 1)); }

}  // namespace

std::uint64_t branchMeshBytes(const CurveSet& c, const BranchMeshOptions& o) {
  // Upper bound without building the chains: every segment its own tube.
  const std::uint64_t vertices = vertexCount(2 * std::uint64_t(c.segmentCount()), o.sides);
  const std::uint64_t triangles = mulSat(c.segmentCount(), 2 * std::uint64_t(o.sides));
  return addSat(meshBytes(vertices, triangles, true, true, false, true), mulSat(c.points.size(), 8));
}

TriMesh branchMesh(const CurveSet& c, const BranchMeshOptions& o, Stats* stats,
                   std::vector<std::uint32_t>* triangleSegment) {
  if (o.sides < 3 || o.sides > 256) throwInput("branch sides must be 3 … 256, got ", o.sides);
  checkMemory(mulSat(c.points.size(), 8), "the branch mesh's topology");
  StageTimer timer(stats, "branch mesh");
  const Chains ch = chainsOf(c);
  const int n = o.sides;
  const std::uint64_t vertices = vertexCount(ch.rings, n);
  if (vertices > std::numeric_limits<std::uint32_t>::max())
    throwInput("the branch mesh would have ", vertices,
               " vertices, more than 32-bit indices address; lower --sides");
  const std::uint64_t triangles = mulSat(ch.rings - ch.heads.size(), 2 * std::uint64_t(n));
  checkMemory(meshBytes(vertices, triangles, true, true, false, true), "the branch mesh");

  TriMesh m;
  m.origin = c.origin;
  m.positions.reserve(std::size_t(vertices));
  m.normals.reserve(std::size_t(vertices));
  m.uvs.reserve(std::size_t(vertices));
  m.indices.reserve(std::size_t(triangles) * 3);
  m.materialIds.reserve(std::size_t(triangles));
  if (triangleSegment) triangleSegment->clear(), triangleSegment->reserve(std::size_t(triangles));
  std::uint32_t maxMaterial = 0;

  // Unit direction tables for the ring: cos and sin of 2πj/n.
  std::vector<double> cosA(std::size_t(n) + 1), sinA(std::size_t(n) + 1);
  for (int j = 0; j <= n; ++j) {
    const double a = kTwoPi * double(j % n) / double(n);
    cosA[std::size_t(j)] = std::cos(a), sinA[std::size_t(j)] = std::sin(a);
  }

  std::vector<dvec3> pts, tangent, normal;
  std::vector<double> rad;
  std::vector<std::uint32_t> seg;
  for (const std::uint32_t head : ch.heads) {
    pts.clear(), rad.clear(), seg.clear();
    pts.emplace_back(c.points[c.segmentStart[head]]);
    rad.push_back(c.radii[c.segmentStart[head]]);
    for (std::uint32_t s = head; s != kNone; s = ch.next[s]) {
      pts.emplace_back(c.points[c.segmentStart[s] + 1]);
      rad.push_back(c.radii[c.segmentStart[s] + 1]);
      seg.push_back(s);
    }
    const std::size_t count = pts.size();
    tangent.resize(count), normal.resize(count);
    for (std::size_t k = 0; k < count; ++k) {
      const dvec3 in = k > 0 ? glm::normalize(pts[k] - pts[k - 1]) : dvec3(0);
      const dvec3 outDir = k + 1 < count ? glm::normalize(pts[k + 1] - pts[k]) : dvec3(0);
      tangent[k] = glm::normalize(in + outDir);
    }
    // Rotation-minimising frames by double reflection.
    normal[0] = perpendicular(tangent[0]);
    for (std::size_t k = 0; k + 1 < count; ++k) {
      const dvec3 v1 = pts[k + 1] - pts[k];
      const double c1 = glm::dot(v1, v1);
      const dvec3 rL = normal[k] - (2.0 / c1) * glm::dot(v1, normal[k]) * v1;
      const dvec3 tL = tangent[k] - (2.0 / c1) * glm::dot(v1, tangent[k]) * v1;
      const dvec3 v2 = tangent[k + 1] - tL;
      const double c2 = glm::dot(v2, v2);
      dvec3 r = c2 > 1e-24 ? rL - (2.0 / c2) * glm::dot(v2, rL) * v2 : rL;
      r -= glm::dot(r, tangent[k + 1]) * tangent[k + 1];
      const double len = glm::length(r);
      normal[k + 1] = len > 1e-12 ? r / len : perpendicular(tangent[k + 1]);
    }
    const auto base = std::uint32_t(m.positions.size());
    const double circumference = kTwoPi * rad[0];
    double along = 0;
    for (std::size_t k = 0; k < count; ++k) {
      if (k > 0) along += glm::length(pts[k] - pts[k - 1]);
      const dvec3 b = glm::cross(tangent[k], normal[k]);
      // Mitre: stretch across the bend so the ring lies on both cylinders.
      dvec3 bend(0);
      double stretch = 0;
      if (k > 0 && k + 1 < count) {
        const dvec3 in = glm::normalize(pts[k] - pts[k - 1]), outDir = glm::normalize(pts[k + 1] - pts[k]);
        const dvec3 d = outDir - in;
        const double len = glm::length(d);
        const double half = glm::dot(tangent[k], in);  // cos(θ/2)
        if (len > 1e-12 && half > 0) {
          bend = d / len;
          stretch = std::min(1.0 / half, kMaxMitre) - 1.0;
        }
      }
      for (int j = 0; j <= n; ++j) {
        const dvec3 dir = cosA[std::size_t(j)] * normal[k] + sinA[std::size_t(j)] * b;
        const dvec3 offset = dir + (stretch * glm::dot(dir, bend)) * bend;
        m.positions.push_back(vec3(pts[k] + rad[k] * offset));
        m.normals.push_back(vec3(dir));
        m.uvs.emplace_back(float(double(j) / double(n)), float(along / circumference));
      }
    }
    for (std::size_t k = 0; k + 1 < count; ++k) {
      const std::uint32_t r0 = base + std::uint32_t(k) * std::uint32_t(n + 1), r1 = r0 + std::uint32_t(n + 1);
      const std::uint32_t s = seg[k];
      const std::uint32_t mat = c.materialIds.empty() ? 0 : c.materialIds[s];
      maxMaterial = std::max(maxMaterial, mat);
      for (int j = 0; j < n; ++j) {
        const std::uint32_t a = r0 + std::uint32_t(j), b = a + 1, cN = r1 + std::uint32_t(j), d = cN + 1;
        // The ring runs counter-clockwise about the tangent: (a, b, c) faces outwards.
        m.indices.insert(m.indices.end(), {a, b, cN, b, d, cN});
        m.materialIds.push_back(mat);
        m.materialIds.push_back(mat);
        if (triangleSegment) triangleSegment->push_back(s), triangleSegment->push_back(s);
      }
    }
  }
  m.materials.resize(m.indices.empty() ? 0 : std::size_t(maxMaterial) + 1);
  if (m.materials.empty()) m.materialIds.clear();
  if (stats) {
    stats->setCount("tubes", std::int64_t(ch.heads.size()));
    stats->setCount("triangles", std::int64_t(m.triangleCount()));
    stats->setCount("skipped_degenerate", ch.skipped);
  }
  return m;
}

double cylinderError(const CurveSet& c, const TriMesh& tubes,
                     const std::vector<std::uint32_t>& triangleSegment) {
  if (triangleSegment.size() != tubes.triangleCount())
    throwInternal("cylinderError: ", triangleSegment.size(), " segment ids for ", tubes.triangleCount(),
                  " triangles");
  double worst = 0;
  for (std::size_t t = 0; t < tubes.triangleCount(); ++t) {
    const dvec3 a(tubes.positions[tubes.indices[3 * t]]), b(tubes.positions[tubes.indices[3 * t + 1]]),
        d(tubes.positions[tubes.indices[3 * t + 2]]);
    const std::uint32_t s = triangleSegment[t];
    const dvec3 p0(c.points[c.segmentStart[s]]), p1(c.points[c.segmentStart[s] + 1]);
    const double r0 = c.radii[c.segmentStart[s]], r1 = c.radii[c.segmentStart[s] + 1];
    const dvec3 axis = p1 - p0;
    const double len2 = glm::dot(axis, axis);
    const dvec3 samples[4] = {(a + b + d) / 3.0, (a + b) / 2.0, (b + d) / 2.0, (d + a) / 2.0};
    for (const dvec3& q : samples) {
      const double u = glm::dot(q - p0, axis) / len2;
      const double r = r0 + (r1 - r0) * std::clamp(u, 0.0, 1.0);
      worst = std::max(worst, std::fabs(glm::length(q - (p0 + u * axis)) - r) / r);
    }
  }
  return worst;
}

}  // namespace proc::mesh
