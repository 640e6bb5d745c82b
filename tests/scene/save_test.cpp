// Saving makes every default explicit and renders the same image back.
#include <gtest/gtest.h>

#include <string>

#include "fixtures.hpp"
#include "proc/core/stats.hpp"
#include "proc/render/renderer.hpp"
#include "proc/scene/scene.hpp"

namespace proc::scene {
namespace {

using test::kScene;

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

}  // namespace
}  // namespace proc::scene
