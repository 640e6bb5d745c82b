// Scene files: validation messages point at the offending spot
// (file:line:col) and say what was expected.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "fixtures.hpp"
#include "proc/core/error.hpp"
#include "proc/scene/scene.hpp"

namespace proc::scene {
namespace {

using test::errorOf;

TEST(Scene, ErrorsNameFileLineColumnAndWhatWasExpected) {
  // Unknown key, with a suggestion.
  EXPECT_EQ(errorOf("[render]\nsamples = 4\n"), "s.toml:2:1: unknown key 'samples' in [render]");
  EXPECT_EQ(errorOf("[render]\nshadow = true\n"),
            "s.toml:2:1: unknown key 'shadow' in [render] (did you mean 'shadows'?)");
  EXPECT_EQ(errorOf("[camera]\nfovy = 30\n"),
            "s.toml:2:1: unknown key 'fovy' in [camera] (did you mean 'fov'?)");
  // Wrong type.
  EXPECT_EQ(errorOf("[render]\nspp = \"four\"\n"), "s.toml:2:7: 'spp' must be an integer");
  EXPECT_EQ(errorOf("[camera]\nposition = [1, 2]\n"),
            "s.toml:2:12: 'position' must be an array of 3 numbers");
  // Out of range.
  EXPECT_EQ(errorOf("[render]\nspp = 3\n"),
            "s.toml:2:7: spp 3 must be a square number of samples per pixel (1, 4, 9, 16, … 4096)");
  EXPECT_EQ(errorOf("[material.m]\nshininess = 1e5\n"),
            "s.toml:2:13: 'shininess' = 1e+05 is out of range (0 … 10000)");
  EXPECT_EQ(errorOf("[[light]]\ntype = \"spot\"\nposition = [0, 1, 0]\ncutoff = 120\n"),
            "s.toml:4:10: 'cutoff' must be in 0 … 90 degrees, or 180 (no cone)");
  // Objects.
  EXPECT_EQ(errorOf("[object.a]\ntype = \"sphear\"\n"),
            "s.toml:2:8: unknown object type 'sphear' (did you mean 'sphere'?) (mesh, heightmap, terrain, "
            "lsystem, sphere, plane, fractal, instance, scatter)");
  EXPECT_EQ(errorOf("[object.a]\ntype = \"sphere\"\nsides = 8\n"),
            "s.toml:3:1: unknown key 'sides' in [object.a] (type sphere)");
  EXPECT_EQ(errorOf("[object.a]\ntype = \"mesh\"\n"), "s.toml:1:1: [object.a] (type mesh) needs a 'file'");
  EXPECT_EQ(errorOf("[object.a]\ntype = \"sphere\"\nmaterial = \"rock\"\n[material.rocks]\n"),
            "s.toml:1:1: object 'a' uses material 'rock', which no [material.rock] defines (did you mean "
            "'rocks'?)");
  EXPECT_EQ(errorOf("objects = [\"b\"]\n[object.a]\ntype = \"sphere\"\n"),
            "s.toml:1:12: 'objects' names 'b', which no [object.b] defines (did you mean 'a'?)");
  // TOML syntax errors keep toml++'s description and position.
  const std::string syntax = errorOf("[render\nspp = 1\n");
  EXPECT_EQ(syntax.rfind("s.toml:1:", 0), 0u) << syntax;
  // Seeds above 2^63 − 1 as strings.
  EXPECT_EQ(parseScene("[object.t]\ntype = \"terrain\"\nseed = \"18446744073709551615\"\n", "s.toml")
                .objects[0]
                .seed,
            18446744073709551615ull);
  EXPECT_EQ(errorOf("[object.t]\ntype = \"terrain\"\nseed = \"18446744073709551616\"\n"),
            "s.toml:3:8: 'seed' = 18446744073709551616 exceeds 2^64 − 1");
}

TEST(Scene, MissingFilesAreReportedWhereTheyAreNamed) {
  const auto dir = std::filesystem::temp_directory_path() / "proc_scene_missing";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "s.toml").string();
  std::ofstream(path) << "[object.m]\ntype = \"mesh\"\nfile = \"nothere.obj\"\n";
  try {
    loadScene(path);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), path + ":3:8: file 'nothere.obj' not found (looked for " +
                                         (dir / "nothere.obj").string() + ")");
  }
  // An object that is not rendered is not needed, so its file need not exist.
  std::ofstream(path) << "objects = [\"s\"]\n[object.m]\ntype = \"mesh\"\nfile = "
                         "\"nothere.obj\"\n[object.s]\ntype = \"sphere\"\n";
  EXPECT_NO_THROW(loadScene(path));
  std::filesystem::remove_all(dir);
}

TEST(Scene, RealismKeysAreValidated) {
  EXPECT_EQ(errorOf("[material.m]\ntexture = \"marbel\"\n"),
            "s.toml:2:11: 'texture' = \"marbel\" is neither a procedural texture (marble, wood, clouds, "
            "granite, checker, mandelbrot, julia, julia:RE,IM) "
            "(did you mean 'marble'?) nor an image (.png, .exr, .tif, .tiff, .r16, .raw)");
  EXPECT_EQ(errorOf("[material.m]\nior = 0.5\n"), "s.toml:2:7: 'ior' = 0.5 is out of range (1 … 10)");
  EXPECT_EQ(errorOf("[material.m]\ntexture_filter = \"linear\"\n"),
            "s.toml:2:18: 'texture_filter' must be nearest, bilinear, bicubic, trilinear or anisotropic");
  EXPECT_EQ(errorOf("[environment]\ntype = \"image\"\n"),
            "s.toml:1:1: an image environment needs a 'file' (equirectangular)");
  EXPECT_EQ(errorOf("[[light]]\ntype = \"point\"\nposition = [0, 1, 0]\nradius = 2\n"),
            "s.toml:4:10: 'radius' is for area lights (type sphere or rect)");
  EXPECT_EQ(errorOf("[[light]]\ntype = \"rect\"\nposition = [0, 1, 0]\nsamples = 8\n"),
            "s.toml:1:1: area light samples 8 must be a square (1, 4, 9, 16, … 1024)");
  EXPECT_EQ(errorOf("[render]\nmax_depth = 65\n"), "s.toml:2:13: 'max_depth' = 65 is out of range (0 … 64)");
}

}  // namespace
}  // namespace proc::scene
