#include "proc/mesh/polygon.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace proc::mesh {

namespace {
double signedArea2(const dvec2& a, const dvec2& b, const dvec2& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}
}  // namespace

std::vector<std::uint32_t> triangulatePolygon(const std::vector<dvec3>& v) {
  std::vector<std::uint32_t> out;
  if (v.size() < 3) return out;
  // Newell normal: its length is twice the area.
  dvec3 n(0);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const dvec3& a = v[i];
    const dvec3& b = v[(i + 1) % v.size()];
    n += dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
  }
  double extent = 0;
  for (const dvec3& p : v) extent = std::max(extent, glm::length(p - v[0]));
  const double len = glm::length(n);
  if (!(len > 1e-12 * extent * extent)) return out;
  n /= len;
  const dvec3 e1 =
      glm::normalize(std::fabs(n.x) < 0.9 ? glm::cross(n, dvec3(1, 0, 0)) : glm::cross(n, dvec3(0, 1, 0)));
  const dvec3 e2 = glm::cross(n, e1);  // (e1, e2, n) right-handed: polygon counter-clockwise in (e1, e2)
  std::vector<dvec2> p(v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    p[i] = dvec2(glm::dot(v[i] - v[0], e1), glm::dot(v[i] - v[0], e2));
  const double eps = 1e-12 * extent * extent;
  std::vector<std::uint32_t> ring(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) ring[i] = std::uint32_t(i);
  auto inside = [&](const dvec2& q, const dvec2& a, const dvec2& b, const dvec2& c) {
    return signedArea2(a, b, q) > eps && signedArea2(b, c, q) > eps && signedArea2(c, a, q) > eps;
  };
  std::size_t guard = 0;
  while (ring.size() >= 3 && guard++ < 4 * v.size() * v.size() + 16) {
    const std::size_t m = ring.size();
    bool clipped = false;
    for (std::size_t i = 0; i < m && !clipped; ++i) {
      const std::uint32_t ia = ring[(i + m - 1) % m], ib = ring[i], ic = ring[(i + 1) % m];
      const double area = signedArea2(p[ia], p[ib], p[ic]);
      // Collinear or repeated: not an ear. Dropping it now would leave a
      // T-junction on the boundary (found extruding the Koch snowflake);
      // it is dropped only when no real ear is left.
      if (std::fabs(area) <= eps) continue;
      if (area < 0) continue;  // reflex
      bool ear = true;
      for (std::size_t k = 0; k < m && ear; ++k) {
        const std::uint32_t q = ring[k];
        if (q == ia || q == ib || q == ic) continue;
        if (inside(p[q], p[ia], p[ib], p[ic])) ear = false;
        // A vertex on the new diagonal would become a T-junction.
        const dvec2 d = p[ic] - p[ia], w = p[q] - p[ia];
        const double t = glm::dot(w, d) / std::max(glm::dot(d, d), 1e-300);
        if (std::fabs(signedArea2(p[ia], p[ic], p[q])) <= eps && t > 0 && t < 1) ear = false;
      }
      if (!ear) continue;
      out.insert(out.end(), {ia, ib, ic});
      ring.erase(ring.begin() + std::ptrdiff_t(i));
      clipped = true;
    }
    if (!clipped) {
      for (std::size_t i = 0; i < m && !clipped; ++i) {
        const double area = signedArea2(p[ring[(i + m - 1) % m]], p[ring[i]], p[ring[(i + 1) % m]]);
        if (std::fabs(area) <= eps) {
          ring.erase(ring.begin() + std::ptrdiff_t(i));
          clipped = true;
        }
      }
      if (clipped) continue;
      // Self-intersecting: clip the most convex vertex to make progress.
      std::size_t bestI = 0;
      double best = -1e300;
      for (std::size_t i = 0; i < m; ++i) {
        const double a = signedArea2(p[ring[(i + m - 1) % m]], p[ring[i]], p[ring[(i + 1) % m]]);
        if (a > best) best = a, bestI = i;
      }
      if (best > eps) out.insert(out.end(), {ring[(bestI + m - 1) % m], ring[bestI], ring[(bestI + 1) % m]});
      ring.erase(ring.begin() + std::ptrdiff_t(bestI));
    }
  }
  return out;
}

TriMesh extrudePolygon(const std::vector<dvec2>& outline, double height) {
  std::vector<dvec2> ring = outline;
  if (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
  TriMesh m;
  if (ring.size() < 3 || !(height > 0)) return m;
  std::vector<dvec3> flat;
  for (const dvec2& p : ring) flat.push_back({p.x, p.y, 0.0});
  std::vector<std::uint32_t> cap = triangulatePolygon(flat);
  // Orient the outline counter-clockwise (seen from +Z) so walls face out.
  double area2 = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const dvec2 a = ring[i], b = ring[(i + 1) % ring.size()];
    area2 += a.x * b.y - b.x * a.y;
  }
  const bool ccw = area2 > 0;
  const auto n = std::uint32_t(ring.size());
  // Y up: the outline lies in XZ (x, −y), extruded along +Y.
  auto put = [&](const dvec2& p, double y) {
    m.positions.push_back(vec3(float(p.x), float(y), float(-p.y)));
  };
  for (const dvec2& p : ring) put(p, 0.0);
  for (const dvec2& p : ring) put(p, height);
  for (std::size_t t = 0; t < cap.size(); t += 3) {
    // Counter-clockwise in (x, y) is counter-clockwise seen from +Y in the
    // (x, z = −y) plane: the top keeps that winding, the bottom flips it.
    std::uint32_t a = cap[t], b = cap[t + 1], c = cap[t + 2];
    const dvec2 e1 = ring[b] - ring[a], e2 = ring[c] - ring[a];
    if (e1.x * e2.y - e1.y * e2.x < 0) std::swap(b, c);
    m.indices.insert(m.indices.end(), {n + a, n + b, n + c});  // top, facing +Y
    m.indices.insert(m.indices.end(), {a, c, b});              // bottom, facing −Y
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    std::uint32_t j = (i + 1) % n, a = i, b = j;
    if (!ccw) std::swap(a, b);
    // Walls: the outward side is to the right of a counter-clockwise edge.
    m.indices.insert(m.indices.end(), {a, b, n + b, a, n + b, n + a});
  }
  computeVertexNormals(m);
  return m;
}

}  // namespace proc::mesh
