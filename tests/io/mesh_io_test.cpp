#include "proc/io/mesh_io.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <cstring>
#include <fstream>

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

// ---- hostile GLBs: a valid file from writeMesh, its JSON chunk patched ----

struct Glb {
  std::string json, bin;
};

Glb splitGlb(const std::string& file) {
  auto u32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    std::memcpy(&v, file.data() + at, 4);
    return v;
  };
  const std::uint32_t jsonLength = u32(12);
  Glb g;
  g.json = file.substr(20, jsonLength);
  const std::size_t binAt = 20 + jsonLength;
  g.bin = file.substr(binAt + 8, u32(binAt));
  return g;
}

std::string joinGlb(Glb g) {
  while (g.json.size() % 4) g.json += ' ';
  auto u32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  const std::uint32_t total = std::uint32_t(12 + 8 + g.json.size() + 8 + g.bin.size());
  return "glTF" + u32(2) + u32(total) + u32(std::uint32_t(g.json.size())) + "JSON" + g.json +
         u32(std::uint32_t(g.bin.size())) + std::string("BIN\0", 4) + g.bin;
}

// Position of the k-th object of the top-level array `key` ("accessors" …).
std::size_t objectOf(const std::string& json, const std::string& key, int k) {
  std::size_t p = json.find("\"" + key + "\":[");
  EXPECT_NE(p, std::string::npos) << key;
  p = json.find('{', p);
  for (int i = 0; i < k; ++i) {
    int depth = 0;
    for (;; ++p) {
      if (json[p] == '{') ++depth;
      if (json[p] == '}' && --depth == 0) break;
    }
    p = json.find('{', p);
  }
  return p;
}

// Sets "field": value in the k-th object of `key` (replacing a number or a
// string, or inserting the field).
void setField(std::string& json, const std::string& key, int k, const std::string& field,
              const std::string& value) {
  const std::size_t obj = objectOf(json, key, k);
  std::size_t end = obj;
  for (int depth = 0;; ++end) {
    if (json[end] == '{') ++depth;
    if (json[end] == '}' && --depth == 0) break;
  }
  const std::size_t at = json.find("\"" + field + "\":", obj);
  if (at == std::string::npos || at > end) {
    json.insert(obj + 1, "\"" + field + "\":" + value + ",");
    return;
  }
  const std::size_t v = at + field.size() + 3;
  std::size_t e = v;
  if (json[v] == '"')
    e = json.find('"', v + 1) + 1;
  else
    while (std::isalnum(static_cast<unsigned char>(json[e])) || json[e] == '-' || json[e] == '.') ++e;
  json.replace(v, e - v, value);
}

// One triangle: accessor 0 POSITION (bufferView 0, 36 bytes), accessor 1
// indices (bufferView 1, 12 bytes at 36).
class HostileGlb : public ::testing::Test {
 protected:
  void SetUp() override {
    mesh::TriMesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.indices = {0, 1, 2};
    writeMesh(dir / "ok.glb", m);
    glb = splitGlb(test::readText(dir / "ok.glb"));
    ASSERT_EQ(glb.bin.size(), 48u);
  }
  // Writes the patched file and expects Error(kInput) containing `what`.
  void expectInputError(const Glb& g, const std::string& what) {
    const std::string path = dir / "x.glb";
    std::ofstream(path, std::ios::binary) << joinGlb(g);
    try {
      readMesh(path);
      ADD_FAILURE() << "no error for " << what;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kInput) << e.what();
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
      EXPECT_NE(message.find(what), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  }
  test::TempDir dir;
  Glb glb;
};

TEST_F(HostileGlb, UnpatchedAndExplicitStrideRead) {
  Glb g = glb;
  setField(g.json, "bufferViews", 0, "byteStride", "12");
  std::ofstream(dir / "s.glb", std::ios::binary) << joinGlb(g);
  const mesh::TriMesh m = readMesh(dir / "s.glb");
  ASSERT_EQ(m.vertexCount(), 3u);
  EXPECT_EQ(m.positions[2], vec3(0, 1, 0));
  EXPECT_EQ(m.indices, (std::vector<std::uint32_t>{0, 1, 2}));
}

TEST_F(HostileGlb, CountsAndOffsetsPastTheBufferAreInputErrors) {
  for (const char* count : {"4", "4000000000", "4611686018427387904", "18446744073709551615"}) {
    Glb g = glb;
    setField(g.json, "accessors", 0, "count", count);
    expectInputError(g, cat("accessor 0 (POSITION): count ", count));
    g = glb;
    setField(g.json, "accessors", 1, "count", count);
    expectInputError(g, "accessor 1 (indices): count ");
  }
  for (const char* offset : {"4", "4611686018427387904", "18446744073709551612"}) {
    Glb g = glb;
    setField(g.json, "accessors", 0, "byteOffset", offset);
    expectInputError(g,
                     cat("accessor 0 (POSITION): count 3 at byteOffset ", offset, " exceeds bufferView 0"));
  }
  for (const char* offset : {"40", "4611686018427387904", "18446744073709551612"}) {
    Glb g = glb;
    setField(g.json, "bufferViews", 1, "byteOffset", offset);
    expectInputError(g, cat("accessor 1 (indices): bufferView 1 (byteOffset ", offset));
  }
  Glb g = glb;
  setField(g.json, "bufferViews", 0, "byteLength", "4611686018427387904");
  expectInputError(g, "bufferView 0");
}

TEST_F(HostileGlb, TypesStridesAndIndicesAreChecked) {
  Glb g = glb;
  setField(g.json, "accessors", 0, "componentType", "5121");
  expectInputError(g, "accessor 0 (POSITION): componentType 5121");
  g = glb;
  setField(g.json, "accessors", 0, "type", "\"VEC2\"");
  expectInputError(g, "accessor 0 (POSITION): type");
  g = glb;
  setField(g.json, "accessors", 1, "componentType", "5126");
  expectInputError(g, "accessor 1 (indices): componentType 5126");
  g = glb;
  setField(g.json, "bufferViews", 0, "byteStride", "4");
  expectInputError(g, "accessor 0 (POSITION): byteStride 4 of bufferView 0 is below the element size 12");
  g = glb;
  setField(g.json, "accessors", 1, "count", "2");
  expectInputError(g, "accessor 1 (indices): count 2 is not a multiple of 3");
  g = glb;
  setField(g.json, "accessors", 0, "bufferView", "7");
  expectInputError(g, "accessor 0 (POSITION): bufferView 7 out of range");
  g = glb;
  setField(g.json, "primitives", 0, "indices", "9");
  expectInputError(g, "accessor");  // tinygltf checks this one itself
  g = glb;
  setField(g.json, "nodes", 0, "mesh", "5");
  expectInputError(g, "a node names mesh 5");
  // An index value past the vertices: the last index of the BIN chunk.
  g = glb;
  const std::uint32_t seven = 7;
  g.bin.replace(44, 4, reinterpret_cast<const char*>(&seven), 4);
  expectInputError(g, "accessor 1 (indices): index 7 at 2 is out of range (POSITION has 3 vertices)");
  // JSON nested 10^5 deep in extras (tinygltf converts extras recursively).
  g = glb;
  setField(g.json, "nodes", 0, "extras", std::string(100000, '[') + std::string(100000, ']'));
  expectInputError(g, "JSON nested deeper than 64 levels");
}

TEST(MeshIo, OutOfRangeFaceIndexInAnObjIsAnInputError) {
  test::TempDir dir;
  std::ofstream(dir / "bad.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\nf 1 2 3\n";
  // OpenMesh's OBJ reader would drop the face with the bad index and go on:
  // the file is refused, at the index.
  try {
    readMesh(dir / "bad.obj");
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput) << e.what();
    EXPECT_EQ(std::string(e.what()),
              dir / "bad.obj" + ":4:7: vertex index 9 is out of range (the file has 3 vertices)");
  }
}

}  // namespace
}  // namespace proc::io
