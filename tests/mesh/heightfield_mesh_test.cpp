#include "proc/mesh/heightfield_mesh.hpp"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "proc/core/error.hpp"
#include "proc/mesh/decimate.hpp"
#include "proc/terrain/fractal_terrain.hpp"

namespace proc::mesh {
namespace {

TEST(HeightfieldMesh, CountsLayoutAndWinding) {
  Grid<float> h(5, 4, 2.0);
  for (std::int64_t y = 0; y < 4; ++y)
    for (std::int64_t x = 0; x < 5; ++x) h(x, y) = float(x + 10 * y);
  h.setOrigin({100.0, -50.0});
  const TriMesh m = heightfieldToMesh(h);
  EXPECT_EQ(m.vertexCount(), 20u);
  EXPECT_EQ(m.triangleCount(), 2u * 4u * 3u);
  EXPECT_EQ(m.origin, dvec3(100.0, 0.0, -50.0));
  EXPECT_EQ(m.positions[7], vec3(4.0f, 12.0f, 2.0f));  // (x=2, y=1): (2·2, h, 1·2)
  EXPECT_EQ(m.uvs[0], vec2(0.0f, 1.0f));
  EXPECT_EQ(m.uvs[19], vec2(1.0f, 0.0f));
  // Every triangle faces up (+Y) on a gentle surface.
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    const vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]],
               c = m.positions[m.indices[3 * t + 2]];
    ASSERT_GT(glm::cross(b - a, c - a).y, 0.0f);
  }
}

TEST(HeightfieldMesh, FlatNormalsAreExactlyUp) {
  const TriMesh m = heightfieldToMesh(Grid<float>(9, 9, 3.0f, 1.0));
  for (const vec3& n : m.normals) ASSERT_EQ(n, vec3(0, 1, 0));
}

TEST(HeightfieldMesh, RefusesMoreVerticesThan32BitIndices) {
  EXPECT_THROW(heightfieldMeshBytes(70000, 70000, {}), Error);
  EXPECT_NO_THROW(heightfieldMeshBytes(65536, 65535, {}));
}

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
    for (const vec3& v : d.positions)
      border += v.x == 0.0f || v.z == 0.0f || v.x == 128.0f || v.z == 128.0f;
    EXPECT_EQ(border, 4 * 128);
  }
  // The measurement is independent: the undecimated mesh has zero error.
  EXPECT_EQ(measureVerticalError(h, 1.0, full).max, 0.0);
  EXPECT_THROW(decimateHeightfield(full, 1.0, -1.0), Error);
}

}  // namespace
}  // namespace proc::mesh
