#include "proc/mesh/heightfield_mesh.hpp"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "proc/core/error.hpp"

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

}  // namespace
}  // namespace proc::mesh
