// buildScene generates the rendered objects, and only those.
#include <gtest/gtest.h>

#include <string>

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

}  // namespace
}  // namespace proc::scene
