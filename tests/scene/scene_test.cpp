// Scene files: validation messages point at the offending spot, saving
// makes every default explicit and renders the same image back.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "proc/core/error.hpp"
#include "proc/scene/scene.hpp"

namespace proc::scene {
namespace {

std::string errorOf(const std::string& text) {
  try {
    parseScene(text, "s.toml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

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
            "lsystem, sphere, plane)");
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

TEST(Scene, NonAsciiTextInStringsAndCommentsButNowhereElse) {
  // UTF-8 in strings survives (toml++ sees it as \u escapes) …
  const SceneDesc s = parseScene(
      "# café\n[material.\"café\"]\n[object.s]\ntype = \"sphere\"\nmaterial = \"café\"\n", "s.toml");
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].name, "café");
  EXPECT_EQ(s.objects[0].material, "café");
  // … and columns after it are still counted in characters of the file.
  EXPECT_EQ(errorOf("[object.s]\ntype = \"sphère\" x\n"), errorOf("[object.s]\ntype = \"sphere\" x\n"));
  EXPECT_EQ(
      errorOf("[object.sé]\n"),
      "s.toml:1:10: unexpected non-ASCII character (allowed only in strings and comments; quote the key)");
  EXPECT_EQ(errorOf("[object.s]\ntype = \"s\xff\"\n"), "s.toml:2:10: invalid UTF-8");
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

const char* kScene = R"(
[render]
size = [96, 64]
spp = 4
[camera]
fov = 30
[[light]]
type = "directional"
direction = [-1, -2, -0.5]
[[light]]
type = "spot"
position = [3, 4, 2]
direction = [-3, -4, -2]
cutoff = 25
exponent = 4
diffuse = [0.5, 0.4, 0.3]
[material.clay]
diffuse = [0.7, 0.4, 0.3]
specular = 0.3
shininess = 25
[object.ball]
type = "sphere"
radius = 0.7
center = [0, 0.7, 0]
material = "clay"
[object.floor]
type = "plane"
size = [6, 6]
[object.hill]
type = "terrain"
size = 33
amplitude = 0.3
cell = 0.1
seed = "12345678901234567890"
translate = [1, 0, -1]
rotate = [0, 30, 0]
)";

TEST(Scene, SavedSceneRendersTheSameImageAndSavesItselfAgain) {
  const SceneDesc s = parseScene(kScene, "s.toml");
  render::Scene a;
  buildScene(s, a);
  a.commit();
  const render::Bounds bounds = a.bounds();
  const render::Frame fa = a.render(resolveCamera(s, bounds), resolveLights(s), s.settings);

  const std::string saved = saveScene(s, &bounds);
  const SceneDesc s2 = parseScene(saved, "resolved.toml");
  EXPECT_FALSE(s2.cameraAuto);
  EXPECT_EQ(s2.objects.size(), 3u);
  render::Scene b;
  buildScene(s2, b);
  b.commit();
  const render::Frame fb = b.render(resolveCamera(s2, b.bounds()), resolveLights(s2), s2.settings);
  EXPECT_EQ(fa.color, fb.color);
  // The resolved scene is a fixed point.
  EXPECT_EQ(saveScene(s2, &bounds), saved);
}

TEST(Scene, RealismKeysAreValidated) {
  EXPECT_EQ(errorOf("[material.m]\ntexture = \"marbel\"\n"),
            "s.toml:2:11: 'texture' = \"marbel\" is neither a procedural texture (marble, wood, clouds, "
            "granite, checker) "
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

const char* kRealism = R"(
[render]
size = [48, 32]
spp = 4
[environment]
type = "sky"
[[light]]
type = "rect"
position = [0, 4, 2]
edge_u = [1, 0, 0]
edge_v = [0, 0, 1]
samples = 4
[material.floor]
texture = "checker"
mapping = "planar"
texture_filter = "anisotropic"
reflective = 0.2
[material.glass]
transmissive = 0.9
ior = 1.45
[material.clay]
bump = "granite"
bump_scale = 0.01
mapping = "spherical"
[object.floor]
type = "plane"
material = "floor"
[object.glass]
type = "sphere"
center = [-1, 1, 0]
material = "glass"
[object.clay]
type = "sphere"
center = [1.2, 1, 0]
material = "clay"
)";

TEST(Scene, RealismSceneSavesAndRendersTheSame) {
  const SceneDesc s = parseScene(kRealism, "s.toml");
  render::Scene a;
  buildScene(s, a);
  a.commit();
  const render::Bounds bounds = a.bounds();
  Stats stats;
  const render::Frame fa = a.render(resolveCamera(s, bounds), resolveLights(s), resolveSettings(s), &stats);
  EXPECT_GT(stats.count("rays.refraction"), 0);
  EXPECT_GT(stats.count("rays.reflection"), 0);
  const std::string saved = saveScene(s, &bounds);
  const SceneDesc s2 = parseScene(saved, "resolved.toml");
  render::Scene b;
  buildScene(s2, b);
  b.commit();
  const render::Frame fb = b.render(resolveCamera(s2, b.bounds()), resolveLights(s2), resolveSettings(s2));
  EXPECT_EQ(fa.color, fb.color);
  EXPECT_EQ(saveScene(s2, &bounds), saved);
  // textures = false: the same scene, untextured.
  SceneDesc off = s;
  off.settings.textures = false;
  render::Scene c;
  buildScene(off, c);
  c.commit();
  EXPECT_NE(c.render(resolveCamera(off, c.bounds()), resolveLights(off), resolveSettings(off)).color,
            fa.color);
}

TEST(Scene, OnlyRenderedObjectsAreGenerated) {
  const std::string text = std::string("objects = [\"ball\"]\n") + kScene;
  const SceneDesc s = parseScene(text, "s.toml");
  render::Scene r;
  Stats stats;
  buildScene(s, r, &stats);
  EXPECT_EQ(r.objectCount(), 1);
  EXPECT_EQ(stats.count("objects.sphere"), 1);
  EXPECT_EQ(stats.count("objects.terrain"), 0);
  EXPECT_EQ(stats.count("samples"), 0);  // the terrain generator never ran
}

}  // namespace
}  // namespace proc::scene
