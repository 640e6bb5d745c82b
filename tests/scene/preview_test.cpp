// sceneForFile: the one-object scene `proc preview FILE` renders, chosen by
// the file's extension.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "../test_util.hpp"
#include "proc/core/error.hpp"
#include "proc/core/grid.hpp"
#include "proc/io/height_map.hpp"
#include "proc/scene/scene.hpp"

namespace proc::scene {
namespace {

std::string previewError(const std::string& path) {
  try {
    sceneForFile(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Preview, MeshHeightMapAndGrammarAreChosenByExtension) {
  proc::test::TempDir dir;
  // A mesh is only named here (buildScene reads it), so any bytes will do.
  for (const std::string name : {"m.obj", "m.ply", "m.stl", "m.off", "m.glb"}) {
    std::ofstream(dir / name) << "";
    const SceneDesc s = sceneForFile(dir / name);
    ASSERT_EQ(s.objects.size(), 1u) << name;
    EXPECT_EQ(s.objects[0].type, ObjectType::kMesh) << name;
    EXPECT_EQ(s.objects[0].path, dir / name);
    EXPECT_EQ(s.rendered, std::vector<std::string>{s.objects[0].name});
    EXPECT_TRUE(s.cameraAuto);
  }
  const std::string grammar = proc::test::grammarPath("abop-1.10a");
  const SceneDesc g = sceneForFile(grammar);
  ASSERT_EQ(g.objects.size(), 1u);
  EXPECT_EQ(g.objects[0].type, ObjectType::kLsystem);
  EXPECT_EQ(g.objects[0].path, grammar);
  // A height map gets its cell size from the file's proc:cell_size, else the default 1.
  Grid<float> heights(4, 3);
  heights(1, 1) = 1.0f;
  io::writeHeightMap(dir / "h.png", heights, {{"proc:cell_size", "2.5"}});
  io::writeHeightMap(dir / "plain.exr", heights, {});
  const SceneDesc h = sceneForFile(dir / "h.png");
  ASSERT_EQ(h.objects.size(), 1u);
  EXPECT_EQ(h.objects[0].type, ObjectType::kHeightmap);
  EXPECT_EQ(h.objects[0].cell, 2.5);
  const SceneDesc plain = sceneForFile(dir / "plain.exr");
  EXPECT_EQ(plain.objects[0].type, ObjectType::kHeightmap);
  EXPECT_EQ(plain.objects[0].cell, 1.0);
}

TEST(Preview, OtherExtensionsAndMissingFilesAreRefused) {
  proc::test::TempDir dir;
  for (const std::string name : {"notes.txt", "scene.toml", "noextension"}) {
    std::ofstream(dir / name) << "x";
    const std::string e = previewError(dir / name);
    EXPECT_EQ(e.rfind(dir / name, 0), 0u) << e;  // names the file
    // … and what it would have taken: every mesh, image and grammar extension.
    for (const char* ext : {".obj", ".ply", ".stl", ".off", ".glb", ".png", ".exr", ".tif", ".r16", ".lsys"})
      EXPECT_NE(e.find(ext), std::string::npos) << ext << " missing from: " << e;
  }
  const std::string missing = previewError(dir / "absent.obj");
  EXPECT_EQ(missing, dir / "absent.obj" + ": file not found");
}

}  // namespace
}  // namespace proc::scene
