#include "proc/io/mesh_io.hpp"

#include <gtest/gtest.h>

#include "../test_util.hpp"
#include "proc/core/error.hpp"
#include "proc/mesh/heightfield_mesh.hpp"

namespace proc::io {
namespace {

mesh::TriMesh sampleMesh(dvec2 origin) {
  Grid<float> h(11, 7, 0.5);
  for (std::int64_t y = 0; y < 7; ++y)
    for (std::int64_t x = 0; x < 11; ++x) h(x, y) = float(0.1 * x * x - 0.3 * y);
  h.setOrigin(origin);
  return mesh::heightfieldToMesh(h);
}

class MeshRoundTrip : public ::testing::TestWithParam<const char*> {};

TEST_P(MeshRoundTrip, CountsAndPositionsSurvive) {
  test::TempDir dir;
  // An origin far from zero: text formats must keep positions to 1e-6 at 1e6.
  const mesh::TriMesh m = sampleMesh({1.0e6, -2.5e6});
  const std::string path = dir / (std::string("m.") + GetParam());
  writeMesh(path, m, {{"proc:seed", "7"}});
  const mesh::TriMesh back = readMesh(path);
  EXPECT_EQ(back.vertexCount(), m.vertexCount()) << path;
  EXPECT_EQ(back.triangleCount(), m.triangleCount()) << path;
  // STL stores float32 absolute positions (0.25 apart at 2.5e6) and welds
  // vertices, so compare positions as sets; the others keep doubles.
  const bool float32 = std::string(GetParam()) == "stl";
  double worst = 0;
  for (std::size_t i = 0; i < m.vertexCount(); ++i) {
    double best = 1e300;
    for (std::size_t k = 0; k < back.vertexCount(); ++k) {
      const dvec3 d = back.worldPosition(k) - m.worldPosition(i);
      best = std::min(best, std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)}));
    }
    worst = std::max(worst, best);
  }
  EXPECT_LT(worst, float32 ? 0.25 : 1e-6) << path;
  EXPECT_EQ(dir.listing(), std::string("m.") + GetParam() + " ");
}

INSTANTIATE_TEST_SUITE_P(Formats, MeshRoundTrip, ::testing::Values("obj", "ply", "off", "stl", "glb"),
                         [](const auto& p) { return std::string(p.param); });

TEST(MeshIo, GlbKeepsNormalsUvsAndOrigin) {
  test::TempDir dir;
  const mesh::TriMesh m = sampleMesh({12.5, 3.0});
  writeMesh(dir / "m.glb", m);
  const mesh::TriMesh back = readMesh(dir / "m.glb");
  EXPECT_EQ(back.origin, m.origin);
  ASSERT_EQ(back.normals.size(), m.normals.size());
  ASSERT_EQ(back.uvs.size(), m.uvs.size());
  for (std::size_t i = 0; i < m.vertexCount(); ++i) {
    ASSERT_EQ(back.positions[i], m.positions[i]);
    ASSERT_EQ(back.normals[i], m.normals[i]);
    ASSERT_NEAR(back.uvs[i].y, m.uvs[i].y, 1e-7);
  }
  EXPECT_EQ(back.indices, m.indices);
}

TEST(MeshIo, ObjWithMaterialsWritesMtlBeside) {
  test::TempDir dir;
  mesh::TriMesh m = sampleMesh({0, 0});
  m.materials = {mesh::Material{"bark", vec3(0.4f, 0.2f, 0.1f)},
                 mesh::Material{"leaf", vec3(0.1f, 0.6f, 0.1f)}};
  m.materialIds.assign(m.triangleCount(), 0);
  for (std::size_t t = 0; t < m.triangleCount(); t += 2) m.materialIds[t] = 1;
  writeMesh(dir / "plant.obj", m);
  EXPECT_EQ(dir.listing(), "plant.mtl plant.obj ");
  const std::string obj = test::readText(dir / "plant.obj");
  EXPECT_NE(obj.find("mtllib plant.mtl"), std::string::npos);
  EXPECT_NE(obj.find("usemtl"), std::string::npos);
}

// The size check runs on counts alone, before any mesh exists.
TEST(MeshIo, GlbOverFourGibIsRefusedUpFront) {
  EXPECT_NO_THROW(checkGlbSize(1000000, 2000000, true, true, false));
  try {
    checkGlbSize(150000000, 300000000, true, true, false);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    EXPECT_NE(std::string(e.what()).find("4 GiB"), std::string::npos);
  }
}

TEST(MeshIo, UnknownFormatAndMissingFile) {
  test::TempDir dir;
  EXPECT_THROW(writeMesh(dir / "m.fbx", sampleMesh({0, 0})), Error);
  EXPECT_THROW(readMesh(dir / "none.obj"), Error);
  EXPECT_EQ(dir.listing(), "");
}

}  // namespace
}  // namespace proc::io
