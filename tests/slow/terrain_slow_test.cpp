// Slow cases (ctest label "slow", outside CI): large terrains.
#include <gtest/gtest.h>

#include <cmath>

#include "proc/terrain/analysis.hpp"
#include "proc/terrain/diamond_square.hpp"

namespace proc::terrain {
namespace {

// A 16385² terrain (1 GiB of heights) is finite everywhere and a window of
// it far from its centre matches the crop.
TEST(SlowTerrain, LargeTerrainIsFiniteAndWindowed) {
  TerrainParams p;
  p.latticeLog2 = 14;
  p.seed = 99;
  const Grid<float> g = generate(p, {0, 0, 16385, 16385});
  for (std::int64_t i = 0; i < g.size(); ++i) ASSERT_TRUE(std::isfinite(g.data()[i]));
  const Grid<float> w = generate(p, {16000, 9000, 385, 300});
  for (std::int64_t y = 0; y < 300; ++y)
    for (std::int64_t x = 0; x < 385; ++x) ASSERT_EQ(w(x, y), g(16000 + x, 9000 + y));
  EXPECT_NEAR(hurstFromStructureFunction(crop(g, 0, 0, 4097, 4097), 2, 256), 0.8, 0.08);
}

}  // namespace
}  // namespace proc::terrain
