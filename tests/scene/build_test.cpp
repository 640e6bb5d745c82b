// buildScene generates the rendered objects, and only those.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "../test_util.hpp"
#include "proc/io/image.hpp"

#include "fixtures.hpp"
#include "proc/core/stats.hpp"
#include "proc/render/renderer.hpp"
#include "proc/scene/scene.hpp"

namespace proc::scene {
namespace {

using test::kScene;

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

TEST(Scene, ImageEnvironmentLoadsItsImage) {
  // validate(Settings) ran at parse time and refused every image environment
  // ("an image environment needs an image") before the image was loaded.
  proc::test::TempDir dir;
  io::Image sky;
  sky.width = 8, sky.height = 4, sky.channels = 3;
  sky.pixels.assign(8 * 4 * 3, 0.5f);
  io::writeImage(dir / "sky.png", sky, io::PixelType::kUInt8);
  std::ofstream(dir / "s.toml")
      << "[render]\nsize = [16, 8]\n[environment]\ntype = \"image\"\nfile = \"sky.png\"\n"
         "[object.ball]\ntype = \"sphere\"\n";
  const SceneDesc s = loadScene(dir / "s.toml");
  const render::Settings st = resolveSettings(s);
  ASSERT_NE(st.environment.image, nullptr);
  render::Scene r;
  buildScene(s, r);
  r.commit();
  const render::Frame frame = r.render(resolveCamera(s, r.bounds()), resolveLights(s), st);
  EXPECT_EQ(frame.width, 16);
  // Without its image the render itself refuses.
  render::Settings none = st;
  none.environment.image = nullptr;
  EXPECT_NO_THROW(render::validate(none));
  EXPECT_THROW(r.render(resolveCamera(s, r.bounds()), resolveLights(s), none), Error);
}

}  // namespace
}  // namespace proc::scene
