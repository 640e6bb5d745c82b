// The checks readMesh runs on OBJ, STL, OFF and PLY bytes before OpenMesh
// reads them (src/io/mesh_check.cpp), through readMesh.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include "../test_util.hpp"
#include "proc/core/error.hpp"
#include "proc/io/mesh_io.hpp"

namespace proc::io {
namespace {

const std::string kObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
const std::string kOff = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";

std::string binaryStl(std::uint32_t claimed, int triangles, float x = 1) {
  std::string s(80, '\0');
  s.append(reinterpret_cast<const char*>(&claimed), 4);
  const float v[12] = {0, 0, 1, 0, 0, 0, x, 0, 0, 0, 1, 0};
  for (int t = 0; t < triangles; ++t) {
    s.append(reinterpret_cast<const char*>(v), sizeof v);
    s.append(2, '\0');
  }
  return s;
}

class MeshCheck : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& bytes) {
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
    return dir_ / name;
  }
  // The message of the input error readMesh throws for `bytes`, without the path.
  std::string error(const std::string& name, const std::string& bytes) {
    const std::string path = write(name, bytes);
    try {
      const mesh::TriMesh m = readMesh(path);
      return cat("read ", m.triangleCount(), " triangles");
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kInput) << e.what();
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(path, 0), 0u) << what;
      return what.substr(path.size());
    }
  }
  test::TempDir dir_;
};

TEST_F(MeshCheck, ValidFilesOfEachFormatAreRead) {
  EXPECT_EQ(error("a.obj", kObj), "read 1 triangles");
  EXPECT_EQ(error("a.off", kOff), "read 1 triangles");
  EXPECT_EQ(error("a.stl", binaryStl(1, 1)), "read 1 triangles");
  EXPECT_EQ(error("b.stl",
                  "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                  "endloop\nendfacet\nendsolid t\n"),
            "read 1 triangles");
  // Comments, negative (relative) indices, v/vt/vn faces and a quad.
  EXPECT_EQ(error("c.obj",
                  "# c\nv 0 0 0\nv 1 0 0\nv 1 1 0 # c\nv 0 1 0\nvt 0 0\nvn 0 0 1\n"
                  "f -4/1/1 -3/1/1 -2/1/1 -1/1/1\n"),
            "read 2 triangles");
}

TEST_F(MeshCheck, ObjMaterialLibrariesAreNeverOpened) {
  // mtllib names /dev/zero: OpenMesh would read it to the end of memory.
  const std::string path = write("m.obj", "mtllib ../../../../../../../../dev/zero\nusemtl red\n" + kObj);
  const mesh::TriMesh m = readMesh(path);
  EXPECT_EQ(m.triangleCount(), 1u);
  EXPECT_TRUE(m.materials.empty());  // OBJ materials are not read
}

TEST_F(MeshCheck, ObjErrorsHaveLineAndColumn) {
  EXPECT_EQ(error("a.obj", ""), ": no faces (an OBJ mesh needs 'f' lines; is this an OBJ file?)");
  EXPECT_EQ(error("a.obj", "root:x:0:0:root:/root:/bin/bash\n"),
            ": no faces (an OBJ mesh needs 'f' lines; is this an OBJ file?)");
  EXPECT_EQ(error("a.obj", "v 0 0 0\nv 1 0\n"), ":2:6: a vertex needs 3 numbers, got 2");
  EXPECT_EQ(error("a.obj", kObj + "f 1 2\n"), ":5:1: a face needs at least 3 vertices, got 2");
  EXPECT_EQ(error("a.obj", kObj + "f 1 2 4\n"),
            ":5:7: vertex index 4 is out of range (the file has 3 vertices)");
  EXPECT_EQ(error("a.obj", kObj + "f -1 -2 -4\n"),
            ":5:9: vertex index -4 reaches before the first vertex (3 so far)");
  EXPECT_EQ(error("a.obj", kObj + "f 1/1 2/1 3/1\n"),
            ":5:5: texture coordinate index 1 is out of range (the file has 0 texture coordinates)");
  EXPECT_EQ(error("a.obj", "v nan 0 0\n" + kObj), ":1:3: 'nan' is not a finite number");
  EXPECT_EQ(error("a.obj", "v 1e39 0 0\n" + kObj), ":1:3: '1e39' is beyond single precision (3.4e38)");
  // Vertex colours outside 0 … 1 would overflow OpenMesh's byte cast (UB).
  EXPECT_EQ(error("a.obj", "v 0 0 0 0 8 0\n" + kObj), ":1:11: vertex colour '8' is outside 0 … 1");
  EXPECT_EQ(error("a.obj", kObj + "f 1 2 three\n"),
            ":5:7: 'three' is not a vertex index (1, 2, … or -1, -2, …)");
}

TEST_F(MeshCheck, StlCountsAreCheckedAgainstTheSize) {
  EXPECT_EQ(error("a.stl", ""), ": empty file");
  EXPECT_EQ(error("a.stl", binaryStl(0xFFFFFFFFu, 1)),
            ": a binary STL of 4294967295 triangles (the count at byte 80) is 84 + 50 × 4294967295 = "
            "214748364834 bytes, but the file has 134 (truncated, or not an STL)");
  EXPECT_EQ(error("a.stl", binaryStl(2, 2).substr(0, 150)).substr(0, 29), ": a binary STL of 2 triangles");
  EXPECT_EQ(error("a.stl", binaryStl(1, 1, std::numeric_limits<float>::quiet_NaN())),
            ": triangle 0 has a coordinate that is not a finite number (nan)");
  EXPECT_EQ(error("a.stl", std::string(40, '\0')),
            ": 40 bytes is too short for a binary STL (84 at least) and it is no ASCII STL ('solid …')");
  EXPECT_EQ(error("a.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"),
            ":4:1: an ASCII STL ends with 'endsolid' (the file is truncated, or not an STL)");
}

TEST_F(MeshCheck, OffAndPlyDeclarationsAreChecked) {
  EXPECT_EQ(error("a.off", kOff.substr(0, kOff.size() - 8) + "# a long comment line\n"),
            ":2:1: the file ends after 0 of the 1 faces it declares");
  EXPECT_EQ(
      error("a.off", "OFF\n2000000000 1 0\n"),
      ":2:1: the header declares 2000000000 vertices and 1 faces, more than the 0 bytes after it can hold "
      "(truncated?)");
  EXPECT_EQ(error("a.off", kOff + "junk"), "read 1 triangles");  // after the declared faces: ignored
  EXPECT_EQ(error("b.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"),
            ":6:7: vertex index '3' is out of range (0 … 2)");
  EXPECT_EQ(error("c.off", "OFF BINARY\n"),
            ":1:5: binary OFF is not supported (write it as ASCII OFF, PLY or GLB)");
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  std::string body(36, '\0');
  const char face[13] = {3, 0, 0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0};
  body.append(face, 13);
  EXPECT_EQ(error("a.ply", header + body), "read 1 triangles");
  EXPECT_EQ(
      error("b.ply", header + body.substr(0, 40)),
      ": the header declares 3 vertices and 1 faces, more than the 40 bytes after it can hold (truncated?)");
  EXPECT_EQ(error("c.ply", "ply\nformat ascii 1.0\n"),
            ": the PLY header has no 'end_header' (truncated, or not a PLY file)");
}

}  // namespace
}  // namespace proc::io
