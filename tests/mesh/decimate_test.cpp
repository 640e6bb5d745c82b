#include "proc/mesh/decimate.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <vector>

#include <glm/geometric.hpp>

#include "proc/core/error.hpp"
#include "proc/mesh/heightfield_mesh.hpp"
#include "proc/terrain/diamond_square.hpp"

namespace proc::mesh {
namespace {

TEST(Decimate, PlaneCollapsesToItsLockedBoundary) {
  Grid<float> h(17, 17, 1.0);
  for (std::int64_t y = 0; y < 17; ++y)
    for (std::int64_t x = 0; x < 17; ++x) h(x, y) = float(0.25 * x - 0.5 * y);
  const TriMesh full = heightfieldToMesh(h);
  const TriMesh d = decimateHeightfield(full, 1.0, 1e-4);
  // All 64 boundary vertices stay; the plane needs no interior vertex. A
  // greedy edge-collapse decimater under OpenMesh's topology rules leaves a
  // few stuck next to the boundary, but not more than a tenth of the 225.
  std::int64_t border = 0;
  for (const vec3& v : d.positions) border += v.x == 0.0f || v.z == 0.0f || v.x == 16.0f || v.z == 16.0f;
  EXPECT_EQ(border, 64);
  EXPECT_LE(d.vertexCount(), 64u + 22u);
  // Euler for a disc: T = 2V − B − 2.
  EXPECT_EQ(d.triangleCount(), 2 * d.vertexCount() - 64 - 2);
  const VerticalError e = measureVerticalError(h, 1.0, d);
  EXPECT_EQ(e.uncovered, 0);
  EXPECT_LT(e.max, 1e-5);
}

TEST(Decimate, KeepsItsVerticalBoundOnTerrain) {
  terrain::TerrainParams p;
  p.latticeLog2 = 7;
  p.seed = 4;
  p.amplitude = 20;
  const Grid<float> h = terrain::generate(p, {0, 0, 129, 129});
  const TriMesh full = heightfieldToMesh(h);
  for (double tol : {0.05, 0.5, 2.0}) {
    Stats stats;
    const TriMesh d = decimateHeightfield(full, 1.0, tol, &stats);
    const VerticalError e = measureVerticalError(h, 1.0, d);
    EXPECT_EQ(e.uncovered, 0) << tol;
    EXPECT_EQ(e.points, 129 * 129);
    EXPECT_LE(e.max, tol * (1 + 1e-6)) << tol;
    EXPECT_LT(d.triangleCount(), full.triangleCount());
    EXPECT_EQ(stats.count("triangles_after"), std::int64_t(d.triangleCount()));
    // The boundary is locked: every border sample is still a vertex.
    std::int64_t border = 0;
    for (const vec3& v : d.positions) border += v.x == 0.0f || v.z == 0.0f || v.x == 128.0f || v.z == 128.0f;
    EXPECT_EQ(border, 4 * 128);
  }
  // The measurement is independent: the undecimated mesh has zero error.
  EXPECT_EQ(measureVerticalError(h, 1.0, full).max, 0.0);
  EXPECT_THROW(decimateHeightfield(full, 1.0, -1.0), Error);
}

// ---- an independent measurement: plan-view point location + barycentrics ------

struct Measured {
  double max = 0;
  std::int64_t uncovered = 0;
};

// Height of the decimated surface below every grid sample, by brute-force
// point location in plan view (X, Z), against the sample's own height.
Measured verticalError(const Grid<float>& h, double s, const TriMesh& d) {
  Measured out;
  for (std::int64_t y = 0; y < h.height(); ++y)
    for (std::int64_t x = 0; x < h.width(); ++x) {
      const dvec2 q(double(x) * s, double(y) * s);
      bool found = false;
      for (std::size_t t = 0; t < d.triangleCount() && !found; ++t) {
        const dvec3 a = d.positions[d.indices[3 * t]], b = d.positions[d.indices[3 * t + 1]],
                    c = d.positions[d.indices[3 * t + 2]];
        const dvec2 pa(a.x, a.z), pb(b.x, b.z), pc(c.x, c.z);
        const double det = (pb.x - pa.x) * (pc.y - pa.y) - (pc.x - pa.x) * (pb.y - pa.y);
        if (det == 0) continue;
        const double l1 = ((q.x - pa.x) * (pc.y - pa.y) - (pc.x - pa.x) * (q.y - pa.y)) / det;
        const double l2 = ((pb.x - pa.x) * (q.y - pa.y) - (q.x - pa.x) * (pb.y - pa.y)) / det;
        const double l0 = 1 - l1 - l2, eps = -1e-9;
        if (l0 < eps || l1 < eps || l2 < eps) continue;
        found = true;
        out.max = std::max(out.max, std::fabs(l0 * a.y + l1 * b.y + l2 * c.y - double(h(x, y))));
      }
      out.uncovered += !found;
    }
  return out;
}

Grid<float> wavy(std::int64_t w, std::int64_t hgt, double s) {
  Grid<float> h(w, hgt, 0.0f, s);
  for (std::int64_t y = 0; y < hgt; ++y)
    for (std::int64_t x = 0; x < w; ++x)
      h(x, y) = float(3 * std::sin(double(x) / 5) * std::cos(double(y) / 7) + 0.02 * double(x * y));
  return h;
}

bool onBorder(const vec3& v, double s, std::int64_t w, std::int64_t h) {
  return v.x == 0.0f || v.z == 0.0f || v.x == float(double(w - 1) * s) || v.z == float(double(h - 1) * s);
}

TEST(Decimate, EveryOriginalSampleStaysWithinTheToleranceBySecondMeasurement) {
  const double s = 2.0;
  const Grid<float> h = wavy(41, 33, s);
  const TriMesh full = heightfieldToMesh(h);
  for (double tol : {0.01, 0.1, 0.5}) {
    Stats stats;
    const TriMesh d = decimateHeightfield(full, s, tol, &stats);
    EXPECT_LT(d.triangleCount(), full.triangleCount()) << tol;
    EXPECT_EQ(stats.count("triangles_before"), std::int64_t(full.triangleCount()));
    EXPECT_EQ(stats.count("triangles_after"), std::int64_t(d.triangleCount()));
    const Measured m = verticalError(h, s, d);
    EXPECT_EQ(m.uncovered, 0) << tol;
    EXPECT_LE(m.max, tol * (1 + 1e-6) + 1e-6) << tol;
    // The library's own measurement agrees with this one.
    EXPECT_NEAR(measureVerticalError(h, 1.0, d).max, m.max, 1e-5) << tol;
  }
}

TEST(Decimate, PlanViewIsTiledWithoutFlipsGapsOrOverlaps) {
  const double s = 2.0;
  const Grid<float> h = wavy(41, 33, s);
  const TriMesh d = decimateHeightfield(heightfieldToMesh(h), s, 0.2);
  double area = 0;
  for (std::size_t t = 0; t < d.triangleCount(); ++t) {
    const vec3 a = d.positions[d.indices[3 * t]], b = d.positions[d.indices[3 * t + 1]],
               c = d.positions[d.indices[3 * t + 2]];
    const double up = glm::cross(b - a, c - a).y;  // twice the plan-view area, positive facing up
    ASSERT_GT(up, 0.0) << "triangle " << t << " flipped in plan view";
    area += 0.5 * up;
  }
  EXPECT_NEAR(area, 40 * s * 32 * s, 1e-3);
}

TEST(Decimate, BoundaryVerticesAreKeptUnchanged) {
  const double s = 2.0;
  const Grid<float> h = wavy(41, 33, s);
  const TriMesh full = heightfieldToMesh(h);
  const TriMesh d = decimateHeightfield(full, s, 1.0);
  std::map<std::array<float, 3>, int> border;
  for (const vec3& v : full.positions)
    if (onBorder(v, s, 41, 33)) border[{v.x, v.y, v.z}] = 0;
  ASSERT_EQ(border.size(), std::size_t(2 * 41 + 2 * 33 - 4));
  for (const vec3& v : d.positions)
    if (onBorder(v, s, 41, 33)) {
      auto it = border.find({v.x, v.y, v.z});
      ASSERT_NE(it, border.end()) << "border vertex moved: " << v.x << " " << v.y << " " << v.z;
      ++it->second;
    }
  for (const auto& [p, n] : border) EXPECT_EQ(n, 1) << p[0] << " " << p[2];
}

TEST(Decimate, AdjacentTilesStillMeet) {
  // Two tiles sharing the column x = 24, decimated independently.
  const double s = 1.0;
  const Grid<float> h = wavy(49, 25, s);
  const TriMesh left = decimateHeightfield(heightfieldToMesh(crop(h, 0, 0, 25, 25)), s, 0.3);
  const TriMesh right = decimateHeightfield(heightfieldToMesh(crop(h, 24, 0, 25, 25)), s, 0.3);
  std::vector<std::pair<float, float>> a, b;  // (z, height) along the shared column
  for (const vec3& v : left.positions)
    if (v.x == 24.0f) a.push_back({v.z, v.y});
  for (const vec3& v : right.positions)
    if (v.x == 0.0f) b.push_back({v.z, v.y});
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  EXPECT_EQ(a.size(), 25u);
  EXPECT_EQ(a, b);
}

TEST(Decimate, KeepsUvsAndGivesUnitNormals) {
  const double s = 2.0;
  const Grid<float> h = wavy(41, 33, s);
  const TriMesh d = decimateHeightfield(heightfieldToMesh(h), s, 0.2);
  ASSERT_EQ(d.uvs.size(), d.vertexCount());
  ASSERT_EQ(d.normals.size(), d.vertexCount());
  EXPECT_NO_THROW(validateMesh(d));
  for (std::size_t i = 0; i < d.vertexCount(); ++i) {
    // The heightfield layout: u = x / (W − 1), v = 1 − y / (H − 1).
    EXPECT_NEAR(d.uvs[i].x, d.positions[i].x / (40 * s), 1e-6) << i;
    EXPECT_NEAR(d.uvs[i].y, 1 - d.positions[i].z / (32 * s), 1e-6) << i;
    EXPECT_NEAR(glm::length(d.normals[i]), 1.0f, 1e-5) << i;
    EXPECT_GT(d.normals[i].y, 0.0f) << i;
  }
}

TEST(Decimate, TiltedPlaneHasItsAnalyticNormalAndFewTriangles) {
  // h = 0.25 x − 0.5 y at spacing 0.5: world slope dY/dX = 0.5, dY/dZ = −1,
  // so the normal is (−0.5, 1, 1) / 1.5.
  const double s = 0.5;
  Grid<float> h(33, 33, 0.0f, s);
  for (std::int64_t y = 0; y < 33; ++y)
    for (std::int64_t x = 0; x < 33; ++x) h(x, y) = float(0.25 * double(x) - 0.5 * double(y));
  const TriMesh full = heightfieldToMesh(h);
  const TriMesh d = decimateHeightfield(full, s, 1e-4);
  for (const vec3& n : d.normals) EXPECT_NEAR(glm::length(n - vec3(-0.5f, 1.0f, 1.0f) / 1.5f), 0.0f, 1e-4);
  // The locked boundary has 128 vertices; a plane needs no interior one, so
  // the mesh is close to the minimum 128 − 2 triangles (a fan of the
  // boundary) and far below the 2048 of the grid. Allow a tenth of the 961
  // interior vertices to remain.
  EXPECT_LE(d.triangleCount(), std::size_t(128 - 2 + 2 * 96));
  EXPECT_LE(verticalError(h, s, d).max, 1e-4);
}

TEST(Decimate, NegativeToleranceIsAnInputError) {
  const TriMesh full = heightfieldToMesh(wavy(5, 5, 1.0));
  try {
    decimateHeightfield(full, 1.0, -0.1);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
  }
  // Tolerance 0 keeps the surface exact.
  const Grid<float> h = wavy(17, 17, 1.0);
  EXPECT_LE(verticalError(h, 1.0, decimateHeightfield(heightfieldToMesh(h), 1.0, 0.0)).max, 1e-6);
}

}  // namespace
}  // namespace proc::mesh
