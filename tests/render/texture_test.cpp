#include "proc/render/texture.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <glm/geometric.hpp>

#include "proc/core/error.hpp"
#include "proc/noise/texture.hpp"

namespace proc::render {
namespace {

// Moved from raytrace_test.cpp.
TEST(Texture, FiltersAgreeOnTexelCentresAndOneTexel) {
  std::vector<float> v(16);
  for (int i = 0; i < 16; ++i) v[std::size_t(i)] = float(i) / 15;
  const ImageTexture t(4, 4, 1, v);
  TexCoord c;
  // Texel (2, 1) centre: u = 2.5/4, v = 1 − 1.5/4.
  c.uv = {2.5 / 4, 1 - 1.5 / 4};
  for (Filter f :
       {Filter::kNearest, Filter::kBilinear, Filter::kBicubic, Filter::kTrilinear, Filter::kAnisotropic})
    EXPECT_NEAR(t.eval(c, f).x, 6.0 / 15, 1e-6) << filterName(f);
  // A 1×1 texture is constant for every filter, coordinate and footprint.
  const ImageTexture one(1, 1, 3, {0.2f, 0.4f, 0.6f});
  for (Filter f :
       {Filter::kNearest, Filter::kBilinear, Filter::kBicubic, Filter::kTrilinear, Filter::kAnisotropic})
    for (double u : {-3.7, 0.0, 0.5, 1e9}) {
      c.uv = {u, 0.3};
      c.dx = {0.5f, 0.0f}, c.dy = {0.0f, 0.01f};
      EXPECT_NEAR(glm::length(one.eval(c, f) - vec3(0.2f, 0.4f, 0.6f)), 0, 1e-6);
    }
}

TEST(Texture, CoordinatesOf1e9WrapInDouble) {
  const auto checker = checkerTexture(64, 8);
  TexCoord c;
  for (double big : {1e9, -1e9, 1e12}) {
    // A square's centre, 1e9 periods away: the same square as near 0.
    c.uv = {big + 1.0 / 16, big + 1.0 / 16};
    const dvec2 near{1.0 / 16, 1.0 / 16};
    TexCoord n;
    n.uv = near;
    for (Filter f : {Filter::kNearest, Filter::kBilinear, Filter::kBicubic, Filter::kTrilinear})
      EXPECT_EQ(checker->eval(c, f).x, checker->eval(n, f).x) << big;
  }
}

TEST(Texture, TrilinearHasNoSeamsBetweenLevels) {
  const auto checker = checkerTexture(256, 32);
  TexCoord c;
  c.uv = {0.3, 0.6};
  for (float lod : {1.0f, 2.0f, 3.0f, 4.0f}) {
    auto at = [&](float l) {
      c.dx = {std::exp2(l) / 256.0f, 0.0f};
      c.dy = {0.0f, std::exp2(l) / 256.0f};
      return checker->eval(c, Filter::kTrilinear).x;
    };
    EXPECT_NEAR(ImageTexture::lodOf({std::exp2(lod) / 256.0f, 0}, {0, std::exp2(lod) / 256.0f}, 256, 256),
                lod, 1e-5);
    EXPECT_NEAR(at(lod - 1e-3f), at(lod + 1e-3f), 2e-3) << "a jump at level " << lod;
  }
}

TEST(Texture, AnisotropicProbesFollowTheFootprint) {
  EXPECT_EQ(ImageTexture::probesOf({0.01f, 0}, {0, 0.01f}, 1024, 1024), 1);
  EXPECT_EQ(ImageTexture::probesOf({0.04f, 0}, {0, 0.01f}, 1024, 1024), 4);
  EXPECT_EQ(ImageTexture::probesOf({1.0f, 0}, {0, 0.001f}, 1024, 1024), 16);  // capped
}

// ---- the contract of texture.hpp ---------------------------------------------

constexpr Filter kFilters[] = {Filter::kNearest, Filter::kBilinear, Filter::kBicubic, Filter::kTrilinear,
                               Filter::kAnisotropic};

TexCoord at(double u, double v) {
  TexCoord c;
  c.uv = {u, v};
  return c;
}

// Texel centre (x, y), row 0 at the top (v = 1).
TexCoord centreOf(std::int64_t x, std::int64_t y, std::int64_t w, std::int64_t h) {
  return at((double(x) + 0.5) / double(w), 1 - (double(y) + 0.5) / double(h));
}

TEST(ImageTexture, FilterNamesRoundTrip) {
  for (Filter f : kFilters) EXPECT_EQ(parseFilter(filterName(f)), f);
  EXPECT_FALSE(parseFilter("lanczos"));
}

TEST(ImageTexture, BilinearAtTheCentreOfATwoByTwoIsTheMean) {
  const ImageTexture t(2, 2, 3, {1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1});
  const vec3 mean = vec3(2, 2, 2) / 4.0f;
  EXPECT_NEAR(glm::length(t.eval(at(0.5, 0.5), Filter::kBilinear) - mean), 0, 1e-6);
  // Halfway from the top-left texel's centre (0.25, 0.75) to the middle, a
  // quarter texel along each axis: weights 9/16, 3/16, 3/16, 1/16.
  const vec3 tl(1, 0, 0), tr(0, 1, 0), bl(0, 0, 1), br(1, 1, 1);
  const vec3 want = (9.0f * tl + 3.0f * tr + 3.0f * bl + 1.0f * br) / 16.0f;
  EXPECT_NEAR(glm::length(t.eval(at(0.375, 0.625), Filter::kBilinear) - want), 0, 1e-6);
}

TEST(ImageTexture, NearestReturnsExactTexels) {
  const std::int64_t w = 5, h = 3;
  std::vector<float> v;
  for (int i = 0; i < w * h; ++i) v.push_back(float(i) * 0.1f + 0.05f);
  const ImageTexture t(w, h, 1, v);
  for (std::int64_t y = 0; y < h; ++y)
    for (std::int64_t x = 0; x < w; ++x) {
      EXPECT_EQ(t.eval(centreOf(x, y, w, h), Filter::kNearest).x, v[std::size_t(y * w + x)]);
      // Anywhere inside the texel, not only at its centre.
      TexCoord c = centreOf(x, y, w, h);
      c.uv += dvec2(0.4 / double(w), -0.4 / double(h));
      EXPECT_EQ(t.eval(c, Filter::kNearest).x, v[std::size_t(y * w + x)]);
    }
}

TEST(ImageTexture, RepeatWrapsAndClampHoldsTheEdge) {
  const std::int64_t w = 4, h = 4;
  std::vector<float> v;
  for (int i = 0; i < w * h; ++i) v.push_back(float((i * 7) % 16) / 15.0f);
  const ImageTexture repeat(w, h, 1, v, Wrap::kRepeat), clamp(w, h, 1, v, Wrap::kClamp);
  for (Filter f : {Filter::kNearest, Filter::kBilinear, Filter::kBicubic})
    for (double u : {0.1, 0.37, 0.5, 0.93})
      for (double s : {-2.0, -1.0, 1.0, 3.0}) {
        EXPECT_NEAR(repeat.eval(at(u + s, 0.3), f).x, repeat.eval(at(u, 0.3), f).x, 1e-6) << filterName(f);
        EXPECT_NEAR(repeat.eval(at(0.3, u + s), f).x, repeat.eval(at(0.3, u), f).x, 1e-6) << filterName(f);
      }
  // Clamp: outside the image the edge texel continues.
  for (std::int64_t y = 0; y < h; ++y) {
    const double vv = 1 - (double(y) + 0.5) / double(h);
    for (Filter f : kFilters) {
      EXPECT_NEAR(clamp.eval(at(-0.7, vv), f).x, v[std::size_t(y * w)], 1e-6) << filterName(f);
      EXPECT_NEAR(clamp.eval(at(5.2, vv), f).x, v[std::size_t(y * w + w - 1)], 1e-6) << filterName(f);
    }
  }
  // Bilinear between the last and first texel: repeat blends them, clamp does not.
  const TexCoord seam = at(1.0, 1 - 0.5 / double(h));
  EXPECT_NEAR(repeat.eval(seam, Filter::kBilinear).x, 0.5f * (v[0] + v[3]), 1e-6);
  EXPECT_NEAR(clamp.eval(seam, Filter::kBilinear).x, v[3], 1e-6);
}

TEST(ImageTexture, LinearAndBicubicReproduceALinearRamp) {
  // Bilinear and Catmull-Rom both reproduce linear functions exactly away
  // from the edges (clamp keeps the edges from wrapping).
  const std::int64_t w = 16, h = 8;
  std::vector<float> v;
  for (std::int64_t y = 0; y < h; ++y)
    for (std::int64_t x = 0; x < w; ++x) v.push_back(float(0.25 * double(x) + 0.5 * double(y)));
  const ImageTexture t(w, h, 1, v, Wrap::kClamp);
  for (double px = 2.0; px <= 12.0; px += 0.37)
    for (double py = 2.0; py <= 5.0; py += 0.41) {
      const TexCoord c = at((px + 0.5) / double(w), 1 - (py + 0.5) / double(h));
      const double want = 0.25 * px + 0.5 * py;
      EXPECT_NEAR(t.eval(c, Filter::kBilinear).x, want, 1e-5);
      EXPECT_NEAR(t.eval(c, Filter::kBicubic).x, want, 1e-4);
    }
}

TEST(ImageTexture, UniformImageIsTheSameColourAtEveryMipLevel) {
  const std::int64_t w = 37, h = 20;  // odd sizes: levels round up
  std::vector<float> v;
  for (int i = 0; i < w * h; ++i) v.insert(v.end(), {0.2f, 0.5f, 0.7f});
  const ImageTexture t(w, h, 3, v);
  EXPECT_EQ(t.levels(), 1);  // not built before a lookup needs them
  for (float lod : {0.0f, 0.5f, 1.0f, 2.7f, 4.0f, 5.5f, 9.0f}) {
    TexCoord c = at(0.3, 0.8);
    c.dx = {std::exp2(lod) / float(w), 0.0f};
    c.dy = {0.0f, 0.5f * std::exp2(lod) / float(h)};
    for (Filter f : {Filter::kTrilinear, Filter::kAnisotropic})
      EXPECT_NEAR(glm::length(t.eval(c, f) - vec3(0.2f, 0.5f, 0.7f)), 0, 1e-6) << lod << " " << filterName(f);
  }
  // 37×20 → 19×10 → 10×5 → 5×3 → 3×2 → 2×1 → 1×1.
  EXPECT_EQ(t.levels(), 7);
}

TEST(ImageTexture, TopMipLevelIsTheMeanOfAPowerOfTwoImage) {
  // The 2×2 box filter of a 2^k image ends in the mean of all texels.
  const std::int64_t n = 16;
  std::vector<float> v;
  double sum = 0;
  for (int i = 0; i < n * n; ++i) {
    v.push_back(float((i * 37) % 101) / 100.0f);
    sum += v.back();
  }
  const ImageTexture t(n, n, 1, v);
  TexCoord c = at(0.61, 0.17);
  c.dx = {100.0f, 0.0f}, c.dy = {0.0f, 100.0f};  // a footprint larger than the image
  EXPECT_NEAR(t.eval(c, Filter::kTrilinear).x, sum / double(n * n), 1e-5);
  EXPECT_EQ(t.levels(), 5);  // 16, 8, 4, 2, 1
}

TEST(ImageTexture, LodIsLog2OfTheLongerFootprintSideInTexels) {
  EXPECT_NEAR(ImageTexture::lodOf({4.0f / 256, 0}, {0, 1.0f / 256}, 256, 256), 2.0, 1e-6);
  EXPECT_NEAR(ImageTexture::lodOf({0, 0}, {0, 8.0f / 64}, 128, 64), 3.0, 1e-6);
  EXPECT_NEAR(ImageTexture::lodOf({3.0f / 512, 4.0f / 512}, {0, 0}, 512, 512), std::log2(5.0), 1e-6);
  EXPECT_EQ(ImageTexture::lodOf({0, 0}, {0, 0}, 256, 256), 0.0f);  // unknown footprint: level 0
}

TEST(ImageTexture, BadSizesAndChannelsAreRefused) {
  EXPECT_THROW(ImageTexture(0, 4, 1, {}), Error);
  EXPECT_THROW(ImageTexture(2, 2, 2, std::vector<float>(8)), Error);
  EXPECT_THROW(ImageTexture(2, 2, 1, std::vector<float>(3)), Error);
  EXPECT_EQ(ImageTexture(3, 2, 1, std::vector<float>(6)).resolution(), 3.0);
}

TEST(ImageTexture, CheckerSquaresAlternate) {
  const auto c = checkerTexture(64, 8, 0.25f, 0.75f);
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) {
      // Square (i, j) counted from the top-left; its centre.
      const TexCoord t = at((i + 0.5) / 8, 1 - (j + 0.5) / 8);
      EXPECT_EQ(c->eval(t, Filter::kNearest).x, (i + j) % 2 ? 0.75f : 0.25f) << i << " " << j;
    }
}

TEST(ProceduralTexture, EvaluatesItsFunctionWhateverTheFilter) {
  // A marble solid texture bound as scene binds it: eval is the noise
  // texture's pattern at the same point, for every filter and footprint.
  const noise::Texture marble(noise::Preset::kMarble, noise::presetFractal(noise::Preset::kMarble, 4));
  const ProceduralTexture t(
      [&](const TexCoord& c) { return vec3(float(marble.pattern(c.p.x, c.p.y, c.p.z).value)); });
  EXPECT_EQ(t.resolution(), 0.0);
  for (int i = 0; i < 20; ++i) {
    TexCoord c;
    c.p = {0.11 * i, -0.07 * i, 0.3 + 0.05 * i};
    c.uv = {0.9, 0.1};
    c.dx = {0.5f, 0.0f}, c.dy = {0.0f, 0.25f};
    for (Filter f : kFilters) EXPECT_EQ(t.eval(c, f).x, float(marble.pattern(c.p.x, c.p.y, c.p.z).value));
  }
}

}  // namespace
}  // namespace proc::render
