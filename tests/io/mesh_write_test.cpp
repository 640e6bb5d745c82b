// Our OBJ / PLY / STL / OFF writers (io/mesh_write.cpp): what they write is
// read back by the OpenMesh readers, in the shortest form or a fixed
// precision, the same bytes for any thread count, and nothing is left when a
// write fails.
#include <gtest/gtest.h>

#include <algorithm>

#include <vector>

#include <map>

#include <signal.h>
#include <sys/resource.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <regex>
#include <sstream>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "../test_util.hpp"
#include "proc/core/error.hpp"
#include "proc/core/parallel.hpp"
#include "proc/io/atomic_file.hpp"
#include "proc/io/mesh_io.hpp"
#include "proc/mesh/heightfield_mesh.hpp"

namespace proc::io {
namespace {

// Full-mantissa floats in a box symmetric about 0, so that readMesh's origin
// (the centre of the bounds) is exactly 0 and its float offsets are the very
// floats written. Normals, UVs, colours and two materials on every vertex.
mesh::TriMesh awkwardMesh(std::size_t n) {
  mesh::TriMesh m;
  m.positions = {vec3(-100.f), vec3(100.f)};
  for (std::size_t i = 2; i < n; ++i) {
    const double t = double(i);
    m.positions.emplace_back(float(99 * std::sin(t * 1.3)), float(0.37 * std::cos(t * 0.7)),
                             float(1e-3 * std::sin(t * 2.9)));
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double t = double(i);
    m.normals.push_back(
        glm::normalize(vec3(float(std::sin(t)), float(std::cos(t * 1.1)), float(0.3 + std::sin(t * 0.1)))));
    m.uvs.emplace_back(float(std::fmod(t * 0.618034, 1.0)), float(std::fmod(t * 0.414214, 1.0)));
    m.colors.emplace_back(std::uint8_t(i * 7), std::uint8_t(i * 13), std::uint8_t(i * 29), 255);
  }
  // A triangle strip, consistently oriented (OpenMesh splits non-manifold vertices).
  for (std::uint32_t i = 0; i + 2 < n; ++i) {
    if (i % 2 == 0)
      m.indices.insert(m.indices.end(), {i, i + 1, i + 2});
    else
      m.indices.insert(m.indices.end(), {i + 1, i, i + 2});
  }
  m.materials = {mesh::Material{"bark", vec3(0.4f, 0.2f, 0.8f)},
                 mesh::Material{"leaf", vec3(0.2f, 0.6f, 0.4f)}};
  for (std::size_t t = 0; t < m.triangleCount(); ++t) m.materialIds.push_back(std::uint32_t((t / 5) % 2));
  return m;
}

mesh::TriMesh terrainMesh(std::int64_t w, std::int64_t h, dvec2 origin) {
  Grid<float> g(w, h, 0.5);
  for (std::int64_t y = 0; y < h; ++y)
    for (std::int64_t x = 0; x < w; ++x) g(x, y) = float(std::sin(0.1 * x) * 7.3 + std::cos(0.07 * y) * 3.1);
  g.setOrigin(origin);
  return mesh::heightfieldToMesh(g);
}

std::uint32_t rgb(u8vec4 c) { return std::uint32_t(c.r) << 16 | std::uint32_t(c.g) << 8 | c.b; }

double ulpFloat(double v) {
  const float f = float(std::abs(v));
  return double(std::nextafter(f, std::numeric_limits<float>::infinity()) - f);
}

class MeshWriteRoundTrip : public ::testing::TestWithParam<const char*> {};

TEST_P(MeshWriteRoundTrip, FloatPositionsNormalsUvsAndColoursAreBitIdentical) {
  const std::string ext = GetParam();
  test::TempDir dir;
  const mesh::TriMesh m = awkwardMesh(500);
  const std::string path = dir / ("m." + ext);
  writeMesh(path, m);
  const mesh::TriMesh back = readMesh(path);
  ASSERT_EQ(back.origin, dvec3(0.0)) << path;
  ASSERT_EQ(back.vertexCount(), m.vertexCount());
  EXPECT_EQ(back.indices, m.indices);
  EXPECT_EQ(dir.listing(), ext == "obj" ? "m.mtl m.obj " : "m." + ext + " ");
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < m.vertexCount(); ++i) wrong += back.positions[i] != m.positions[i];
  EXPECT_EQ(wrong, 0u) << path;
  // OFF: the file has normals and colours (ShortestFormIsShortest), but
  // OpenMesh's OFF reader, as used by readMesh, returns positions only (so it
  // did with OpenMesh's own OFF files); OFF has no UVs.
  if (ext == "off") return;
  EXPECT_EQ(back.normals, m.normals) << path;
  EXPECT_EQ(back.uvs, m.uvs) << path;
  if (ext == "ply") {  // OBJ carries materials instead
    ASSERT_EQ(back.colors.size(), m.colors.size()) << path;
    for (std::size_t i = 0; i < m.vertexCount(); ++i)
      ASSERT_EQ(rgb(back.colors[i]), rgb(m.colors[i])) << path << " vertex " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, MeshWriteRoundTrip, ::testing::Values("obj", "ply", "off"),
                         [](const auto& p) { return std::string(p.param); });

// World positions at 1e6 whose doubles are not floats (origin + offset):
// the text formats keep the doubles, and every reader gets them back within
// the float precision of its own storage.
class MeshWriteFarOrigin : public ::testing::TestWithParam<const char*> {};

TEST_P(MeshWriteFarOrigin, WorldPositionsSurviveWithinFloatPrecision) {
  test::TempDir dir;
  mesh::TriMesh m = terrainMesh(23, 17, {1.0e6 + 0.3, -2.5e6 + 0.1});
  m.origin.y += 0.7;
  const std::string path = dir / (std::string("far.") + GetParam());
  writeMesh(path, m);
  const mesh::TriMesh back = readMesh(path);
  ASSERT_EQ(back.vertexCount(), m.vertexCount());
  // One float ulp at the axis' largest magnitude: half for the reader's
  // float storage (PLY, STL: the file's), the rest for readMesh's re-centring.
  dvec3 ulp(0.0);
  for (std::size_t i = 0; i < m.vertexCount(); ++i)
    for (int a = 0; a < 3; ++a) ulp[a] = std::max(ulp[a], ulpFloat(m.worldPosition(i)[a]));
  for (std::size_t i = 0; i < m.vertexCount(); ++i) {
    const dvec3 d = glm::abs(back.worldPosition(i) - m.worldPosition(i)) / ulp;
    ASSERT_LE(std::max({d.x, d.y, d.z}), 1.0) << path << " vertex " << i;
  }
}

// STL is not in the test above: readMesh refuses a terrain's STL ("the normal
// of vertex 73 is not finite"), OpenMesh's own files as much as ours.
INSTANTIATE_TEST_SUITE_P(Formats, MeshWriteFarOrigin, ::testing::Values("obj", "ply", "off"),
                         [](const auto& p) { return std::string(p.param); });

// The binary STL read back by hand: the count, per triangle the unit normal
// and the float32 world positions, a zero attribute.
TEST(MeshWrite, StlHoldsFloat32WorldPositionsAndUnitNormals) {
  test::TempDir dir;
  mesh::TriMesh m = terrainMesh(23, 17, {1.0e6 + 0.3, -2.5e6 + 0.1});
  writeMesh(dir / "far.stl", m);
  const std::string bytes = test::readText(dir / "far.stl");
  ASSERT_EQ(bytes.size(), 84 + 50 * m.triangleCount());
  EXPECT_EQ(bytes.substr(0, 15), "binary stl file");
  std::uint32_t count = 0;
  std::memcpy(&count, bytes.data() + 80, 4);
  ASSERT_EQ(count, m.triangleCount());
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    float f[12];
    std::memcpy(f, bytes.data() + 84 + 50 * t, sizeof f);
    EXPECT_NEAR(glm::length(vec3(f[0], f[1], f[2])), 1.0f, 1e-6f) << t;
    for (std::size_t k = 0; k < 3; ++k)
      ASSERT_EQ(vec3(f[3 + 3 * k], f[4 + 3 * k], f[5 + 3 * k]), vec3(m.worldPosition(m.indices[3 * t + k])))
          << "triangle " << t << " corner " << k;
    EXPECT_EQ(bytes[84 + 50 * t + 48], 0);
    EXPECT_EQ(bytes[84 + 50 * t + 49], 0);
  }
}

std::vector<std::vector<double>> numbersOf(const std::string& text, const std::string& key) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key + " ", 0) != 0) continue;
    std::vector<double> row;
    const char* p = line.data() + key.size() + 1;
    const char* end = line.data() + line.size();
    while (p < end) {
      double v = 0;
      const auto r = std::from_chars(p, end, v);
      if (r.ec != std::errc()) break;
      row.push_back(v);
      p = r.ptr + (r.ptr < end ? 1 : 0);
    }
    rows.push_back(row);
  }
  return rows;
}

TEST(MeshWrite, ObjTextHoldsTheWorldDoublesExactly) {
  test::TempDir dir;
  mesh::TriMesh m = terrainMesh(9, 7, {1.0e6 + 0.3, -2.5e6 + 0.1});
  writeMesh(dir / "far.obj", m);
  const auto rows = numbersOf(test::readText(dir / "far.obj"), "v");
  ASSERT_EQ(rows.size(), m.vertexCount());
  std::size_t doubles = 0;
  for (std::size_t i = 0; i < m.vertexCount(); ++i) {
    const dvec3 w = m.worldPosition(i);
    ASSERT_EQ(rows[i].size(), 3u);
    for (int a = 0; a < 3; ++a) {
      // A world value that is a float is written as the shortest float (it
      // reads back exactly as a float); any other as the shortest double.
      if (double(float(w[a])) == w[a]) {
        ASSERT_EQ(float(rows[i][a]), float(w[a])) << "vertex " << i << " axis " << a;
      } else {
        ASSERT_EQ(rows[i][a], w[a]) << "vertex " << i << " axis " << a;
        ++doubles;
      }
    }
  }
  EXPECT_GE(doubles, 2 * m.vertexCount());  // x and z at 1e6 + 0.3 … are not floats
}

TEST(MeshWrite, ShortestFormIsShortest) {
  test::TempDir dir;
  mesh::TriMesh m;
  m.positions = {vec3(1.f, 0.5f, 0.1f), vec3(-2.f, 0.f, 1e-7f), vec3(0.f, 3.f, 1e6f)};
  m.normals = {vec3(0.f, 1.f, 0.f), vec3(0.f, 1.f, 0.f), vec3(0.6f, 0.8f, 0.f)};
  m.uvs = {vec2(0.25f, 0.f), vec2(1.f, 0.1f), vec2(0.f, 1.f)};
  m.indices = {0, 1, 2};
  writeMesh(dir / "s.obj", m);
  writeMesh(dir / "s.off", m);
  EXPECT_EQ(test::readText(dir / "s.obj"),
            "# 3 vertices, 1 faces\n"
            "v 1 0.5 0.1\nvt 0.25 0\nvn 0 1 0\n"
            "v -2 0 1e-07\nvt 1 0.1\nvn 0 1 0\n"
            "v 0 3 1e+06\nvt 0 1\nvn 0.6 0.8 0\n"
            "f 1/1/1 2/2/2 3/3/3\n");
  EXPECT_EQ(test::readText(dir / "s.off"),
            "NOFF\n3 1 0\n1 0.5 0.1 0 1 0\n-2 0 1e-07 0 1 0\n0 3 1e+06 0.6 0.8 0\n3 0 1 2\n");
}

TEST(MeshWrite, PrecisionGivesFixedDecimalsAndBoundedRounding) {
  test::TempDir dir;
  const mesh::TriMesh m = terrainMesh(31, 23, {1.0e6 + 0.3, -2.5e6 + 0.1});
  MeshWriteResult result;
  writeMesh(dir / "p.obj", m, {}, nullptr, nullptr, {3}, &result);
  const std::string obj = test::readText(dir / "p.obj");
  const std::regex number("-?[0-9]+\\.[0-9]{3}");
  std::istringstream in(obj);
  std::size_t checked = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("v", 0) != 0) continue;
    std::istringstream words(line);
    std::string word;
    words >> word;  // v, vt, vn
    while (words >> word) {
      ASSERT_TRUE(std::regex_match(word, number)) << "'" << word << "' in '" << line << "'";
      ++checked;
    }
  }
  EXPECT_EQ(checked, m.vertexCount() * 8);
  EXPECT_GT(result.rounding, 0.0);
  EXPECT_LE(result.rounding, 0.0005);
  EXPECT_EQ(result.bytes, obj.size());
  const mesh::TriMesh back = readMesh(dir / "p.obj");
  for (std::size_t i = 0; i < m.vertexCount(); ++i) {
    const dvec3 d = back.worldPosition(i) - m.worldPosition(i);
    // 0.0005 of rounding plus the float storage of OpenMesh's reader at 2.5e6 (0.25 / 2).
    ASSERT_LE(std::abs(d.x), 0.0005 + 0.0625) << i;
    ASSERT_LE(std::abs(d.z), 0.0005 + 0.125) << i;
  }
  // Near the origin the reader's floats are finer: 0.0005 is the bound.
  writeMesh(dir / "n.obj", terrainMesh(31, 23, {0.3, 0.1}), {}, nullptr, nullptr, {3}, &result);
  const mesh::TriMesh nearM = terrainMesh(31, 23, {0.3, 0.1});
  const mesh::TriMesh nearBack = readMesh(dir / "n.obj");
  for (std::size_t i = 0; i < nearM.vertexCount(); ++i) {
    const dvec3 d = nearBack.worldPosition(i) - nearM.worldPosition(i);
    ASSERT_LE(std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)}), 0.0005 + 1e-5) << i;
  }
}

TEST(MeshWrite, ShortestFormReportsNoRoundingAndCountsObjAndMtlBytes) {
  test::TempDir dir;
  MeshWriteResult result;
  writeMesh(dir / "m.obj", awkwardMesh(300), {}, nullptr, nullptr, {}, &result);
  EXPECT_EQ(result.rounding, 0.0);
  EXPECT_EQ(result.bytes, fileSize(dir / "m.obj") + fileSize(dir / "m.mtl"));
  EXPECT_GT(result.seconds, 0.0);
  const std::string mtl = test::readText(dir / "m.mtl");
  EXPECT_EQ(mtl,
            "newmtl mat0\nKa 0.5 0.5 0.5\nKd 0.4 0.2 0.8\nillum 1\n"
            "newmtl mat1\nKa 0.5 0.5 0.5\nKd 0.2 0.6 0.4\nillum 1\n");
  const std::string obj = test::readText(dir / "m.obj");
  EXPECT_EQ(obj.find("mtllib m.mtl\n"), obj.find('\n') + 1);
  EXPECT_NE(obj.find("usemtl mat0\nf 1/1/1 2/2/2 3/3/3\n"), std::string::npos);
  EXPECT_NE(obj.find("usemtl mat1\nf 7/7/7 6/6/6 8/8/8\n"), std::string::npos);
}

TEST(MeshWrite, PrecisionOutsideTheRangeIsAUsageError) {
  test::TempDir dir;
  for (int p : {-2, 18}) {
    try {
      writeMesh(dir / "m.obj", awkwardMesh(10), {}, nullptr, nullptr, {p});
      FAIL() << p;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kUsage) << p;
    }
  }
  EXPECT_EQ(dir.listing(), "");
}

// Several chunks of vertices and of faces (16384 each).
class MeshWriteThreads : public ::testing::TestWithParam<const char*> {};

TEST_P(MeshWriteThreads, ParallelOutputIsByteIdenticalToOneThread) {
  test::TempDir dir;
  mesh::TriMesh m = terrainMesh(181, 157, {1.0e6 + 0.3, 0.1});
  m.colors.assign(m.vertexCount(), u8vec4(10, 20, 30, 255));
  m.materials = {mesh::Material{"a", vec3(0.4f, 0.2f, 0.1f)}, mesh::Material{"b", vec3(0.1f, 0.6f, 0.1f)}};
  // Material changes inside chunks and exactly at the first chunk boundary.
  for (std::size_t t = 0; t < m.triangleCount(); ++t)
    m.materialIds.push_back(std::uint32_t((t / 7000 + (t >= 16384 ? 1 : 0)) % 2));
  ASSERT_GT(m.vertexCount(), 16384u);
  const std::string ext = GetParam();
  // The same name in each folder (an OBJ names its MTL).
  auto write = [&](int threads, int precision) {
    const std::string sub = std::to_string(threads) + "-" + std::to_string(precision);
    std::filesystem::create_directory(dir / sub);
    withThreads(threads, [&] { writeMesh(dir / (sub + "/m." + ext), m, {}, nullptr, nullptr, {precision}); });
    std::string bytes = test::readText(dir / (sub + "/m." + ext));
    if (ext == "obj") bytes += test::readText(dir / (sub + "/m.mtl"));
    return bytes;
  };
  for (int precision : {-1, 4}) {
    const std::string one = write(1, precision);
    ASSERT_GT(one.size(), 100000u);
    // More threads than cores only makes TBB warn: 2, and all cores if more.
    for (int threads : {2, std::max(2, hardwareThreads())}) {
      // Not EXPECT_EQ: gtest's diff of megabytes takes minutes.
      EXPECT_TRUE(write(threads, precision) == one) << threads << " threads, precision " << precision;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, MeshWriteThreads, ::testing::Values("obj", "ply", "stl", "off"),
                         [](const auto& p) { return std::string(p.param); });

struct LastFraction : ProgressSink {
  double last = -1;
  bool finished = false;
  void update(std::string_view, double fraction) override { last = fraction; }
  void finish(std::string_view) override { finished = true; }
};

// Reading reports "check mesh" (OBJ) and "read mesh" as the bytes are
// consumed (both of OpenMesh's passes over an OBJ), never going back, and
// gives the same mesh as reading without a sink.
TEST(MeshRead, ProgressFollowsTheBytes) {
  struct Stages : ProgressSink {
    std::map<std::string, std::vector<double>> seen;
    std::vector<std::string> finished;
    void update(std::string_view stage, double f) override { seen[std::string(stage)].push_back(f); }
    void finish(std::string_view stage) override { finished.emplace_back(stage); }
  };
  test::TempDir dir;
  const mesh::TriMesh m = terrainMesh(301, 301, {0, 0});  // an OBJ of ~7 MB: several 1 MiB windows
  for (const char* ext : {"obj", "ply"}) {
    const std::string path = dir / (std::string("m.") + ext);
    writeMesh(path, m);
    Stages sink;
    const mesh::TriMesh a = readMesh(path, nullptr, &sink), b = readMesh(path);
    EXPECT_EQ(a.indices, b.indices) << ext;
    EXPECT_EQ(a.positions, b.positions) << ext;
    ASSERT_TRUE(sink.seen.count("read mesh")) << ext;
    for (const auto& [stage, fractions] : sink.seen) {
      for (std::size_t i = 1; i < fractions.size(); ++i) EXPECT_GE(fractions[i], fractions[i - 1]) << stage;
      // Up to the last 1 MiB window.
      EXPECT_GT(fractions.back(), 0.8) << ext << " " << stage;
      EXPECT_LE(fractions.back(), 1.0) << ext << " " << stage;
    }
    EXPECT_EQ(sink.seen.count("check mesh"), std::string(ext) == "obj" ? 1u : 0u);
    EXPECT_EQ(std::count(sink.finished.begin(), sink.finished.end(), "read mesh"), 1) << ext;
  }
}

TEST(MeshWrite, ProgressAdvancesToTheEnd) {
  test::TempDir dir;
  const mesh::TriMesh m = terrainMesh(181, 157, {0, 0});
  for (const char* ext : {"obj", "ply", "stl", "off"}) {
    LastFraction sink;
    writeMesh(dir / (std::string("m.") + ext), m, {}, &sink);
    EXPECT_DOUBLE_EQ(sink.last, 1.0) << ext;
    EXPECT_TRUE(sink.finished) << ext;
  }
}

// A file-size limit (RLIMIT_FSIZE, SIGXFSZ ignored) makes write(2) fail with
// EFBIG in the middle of the vertices: an I/O error, and no file at all.
TEST(MeshWrite, AFailedWriteLeavesNoFile) {
  test::TempDir dir;
  const mesh::TriMesh m = terrainMesh(181, 157, {0, 0});
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  auto* oldHandler = ::signal(SIGXFSZ, SIG_IGN);
  rlimit small = old;
  small.rlim_cur = 256 * 1024;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  std::vector<std::string> messages;
  for (const char* ext : {"obj", "ply", "stl", "off"}) {
    try {
      writeMesh(dir / (std::string("m.") + ext), m);
      messages.push_back(std::string(ext) + ": no error");
    } catch (const Error& e) {
      messages.push_back(e.kind() == ErrorKind::kIo ? "kIo" : e.what());
    }
  }
  ::setrlimit(RLIMIT_FSIZE, &old);
  ::signal(SIGXFSZ, oldHandler);
  EXPECT_EQ(messages, std::vector<std::string>(4, "kIo"));
  EXPECT_EQ(dir.listing(), "");
}

}  // namespace
}  // namespace proc::io
