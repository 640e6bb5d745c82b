#include "proc/mesh/tri_mesh.hpp"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "proc/core/error.hpp"

namespace proc::mesh {
namespace {

TEST(TriMesh, VertexNormalsAreAreaWeighted) {
  // Two triangles sharing the edge 0–1: one of area 1 in z = 0 (normal −Z)
  // and one of area 2 in x = 0 (normal +X). At the shared vertices the
  // normal is (2, 0, −1) / √5: weights proportional to area.
  TriMesh m;
  m.positions = {{0, 0, 0}, {0, 1, 0}, {-2, 0, 0}, {0, 0, 4}, {7, 7, 7}};
  m.indices = {0, 2, 1, 0, 1, 3};
  const vec3 n0 = glm::cross(m.positions[2] - m.positions[0], m.positions[1] - m.positions[0]);
  const vec3 n1 = glm::cross(m.positions[1] - m.positions[0], m.positions[3] - m.positions[0]);
  ASSERT_EQ(n0, vec3(0, 0, -2));  // area 1, facing −Z
  ASSERT_EQ(n1, vec3(4, 0, 0));   // area 2, facing +X
  computeVertexNormals(m);
  ASSERT_EQ(m.normals.size(), 5u);
  const vec3 shared = glm::normalize(vec3(4, 0, -2));
  EXPECT_NEAR(glm::length(m.normals[0] - shared), 0, 1e-6);
  EXPECT_NEAR(glm::length(m.normals[1] - shared), 0, 1e-6);
  EXPECT_NEAR(glm::length(m.normals[2] - vec3(0, 0, -1)), 0, 1e-6);
  EXPECT_NEAR(glm::length(m.normals[3] - vec3(1, 0, 0)), 0, 1e-6);
  EXPECT_EQ(m.normals[4], vec3(0, 1, 0));  // in no triangle
  // A degenerate triangle contributes nothing.
  TriMesh d;
  d.positions = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}};
  d.indices = {0, 1, 2};
  computeVertexNormals(d);
  for (const vec3& n : d.normals) EXPECT_EQ(n, vec3(0, 1, 0));
}

TEST(TriMesh, LocalBoundsAndWorldPositions) {
  TriMesh m;
  EXPECT_EQ(localBounds(m), std::make_pair(vec3(0), vec3(0)));
  m.origin = {1e6, -2, 0.5};
  m.positions = {{1, -3, 2}, {-4, 5, 0}, {0, 0, 9}};
  const auto [lo, hi] = localBounds(m);
  EXPECT_EQ(lo, vec3(-4, -3, 0));
  EXPECT_EQ(hi, vec3(1, 5, 9));
  EXPECT_EQ(m.worldPosition(1), dvec3(1e6 - 4, 3, 0.5));
}

TEST(TriMesh, ValidateCatchesMismatchedArraysAndBadIndices) {
  TriMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.indices = {0, 1, 2};
  EXPECT_NO_THROW(validateMesh(m));
  TriMesh bad = m;
  bad.indices[2] = 3;
  EXPECT_THROW(validateMesh(bad), Error);
  bad = m;
  bad.indices.push_back(0);  // not a multiple of 3
  EXPECT_THROW(validateMesh(bad), Error);
  bad = m;
  bad.normals = {{0, 0, 1}, {0, 0, 1}};
  EXPECT_THROW(validateMesh(bad), Error);
  bad = m;
  bad.uvs = {{0, 0}};
  EXPECT_THROW(validateMesh(bad), Error);
  bad = m;
  bad.materialIds = {1};  // no material 1
  EXPECT_THROW(validateMesh(bad), Error);
  bad.materials.resize(2);
  EXPECT_NO_THROW(validateMesh(bad));
}

TEST(TriMesh, BytesAreTheSizesOfTheArrays) {
  const std::uint64_t v = 1000, t = 1900;
  const std::uint64_t bare = meshBytes(v, t, false, false, false, false);
  EXPECT_EQ(bare, v * sizeof(vec3) + t * 3 * sizeof(std::uint32_t));
  EXPECT_EQ(meshBytes(v, t, true, false, false, false) - bare, v * sizeof(vec3));
  EXPECT_EQ(meshBytes(v, t, false, true, false, false) - bare, v * sizeof(vec2));
  EXPECT_EQ(meshBytes(v, t, false, false, true, false) - bare, v * 4);
  EXPECT_EQ(meshBytes(v, t, false, false, false, true) - bare, t * sizeof(std::uint32_t));
  // Saturates instead of wrapping.
  EXPECT_EQ(meshBytes(~0ull, ~0ull, true, true, true, true), ~0ull);
}

}  // namespace
}  // namespace proc::mesh
