// Slow case (ctest label "slow", outside CI): a 16384 × 16384 texture (1 GiB
// of float texels) mip-mapped to 1 × 1 and sampled at every footprint.
#include <gtest/gtest.h>

#include <cmath>

#include "proc/render/texture.hpp"

namespace proc::render {
namespace {

TEST(SlowRender, A16384SquaredTextureMipMapsDownToItsMean) {
  const auto t = checkerTexture(16384, 8192);  // 2×2-texel squares of 0 and 1
  TexCoord c;
  c.uv = {0.3, 0.7};
  // A footprint of the whole texture: the 1×1 level, the exact mean 0.5.
  c.dx = {1.0f, 0.0f}, c.dy = {0.0f, 1.0f};
  EXPECT_FLOAT_EQ(t->eval(c, Filter::kTrilinear).x, 0.5f);
  EXPECT_EQ(t->levels(), 15);  // 16384 … 1
  // A 2-texel footprint sees level 1, where the 2×2 squares are single texels.
  c.uv = {3.0 / 16384, 1 - 1.0 / 16384};  // the centre of level-1 texel (1, 0)
  c.dx = {2.0f / 16384, 0.0f}, c.dy = {0.0f, 2.0f / 16384};
  const float v = t->eval(c, Filter::kTrilinear).x;
  EXPECT_TRUE(v == 0.0f || v == 1.0f) << v;
  for (double u : {1e9, -1e9}) {
    c.uv = {u, u};
    EXPECT_TRUE(std::isfinite(t->eval(c, Filter::kAnisotropic).x));
  }
}

}  // namespace
}  // namespace proc::render
