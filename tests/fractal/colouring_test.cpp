// Escape-time colouring: the histogram CDF, the tabulated smooth path against
// per-pixel shading, supersample averaging.
#include "proc/fractal/colouring.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "proc/core/color.hpp"

namespace proc::fractal {
namespace {

TEST(Colouring, ParsesTheThreeModes) {
  EXPECT_EQ(parseColouring("smooth"), Colouring::kSmooth);
  EXPECT_EQ(parseColouring("histogram"), Colouring::kHistogram);
  EXPECT_EQ(parseColouring("distance"), Colouring::kDistance);
  EXPECT_FALSE(parseColouring("rainbow"));
}

TEST(Colouring, CdfCountsEscapedSamples) {
  Grid<float> count(5, 1, 1.0);
  const float n[] = {0, 1, 1, -1, 9};  // 9 is above maxIterations = 3: binned at 3
  for (int i = 0; i < 5; ++i) count.data()[i] = n[i];
  const std::vector<float> cdf = iterationCdf(count, 3);
  ASSERT_EQ(cdf.size(), 4u);
  EXPECT_FLOAT_EQ(cdf[0], 0.25f);
  EXPECT_FLOAT_EQ(cdf[1], 0.75f);
  EXPECT_FLOAT_EQ(cdf[2], 0.75f);
  EXPECT_FLOAT_EQ(cdf[3], 1.0f);
  Grid<float> inside(2, 2, -1.0f, 1.0);
  for (float c : iterationCdf(inside, 3)) EXPECT_EQ(c, 0.0f);
}

TEST(Colouring, TabulatedSmoothMatchesDirectShading) {
  View view;
  view.width = 96, view.height = 64;
  EscapeParams p;
  p.maxIterations = 200;
  const EscapeImage img = renderEscape(view, p);
  const noise::Ramp ramp = *noise::Ramp::named("fire");
  const std::vector<std::uint8_t> bytes = colourEscape(img, 1, ramp, Colouring::kSmooth, 200);
  ASSERT_EQ(bytes.size(), std::size_t(96 * 64 * 3));
  // The table quantises the phase to 1/8192 either way (t to 1/4096); fire's
  // steepest channel (blue 0 → 0xe0 over its last 0.15 of t, linear slope
  // ≈ 5) near black, where sRGB's slope is 12.92, moves a code by ≤ 4.
  int inside = 0;
  double diff = 0;
  for (std::int64_t j = 0; j < 64; ++j)
    for (std::int64_t i = 0; i < 96; ++i) {
      const vec3 c = shadeSample(img, i, j, ramp, Colouring::kSmooth, {}, 200);
      inside += img.count(i, j) < 0;
      for (int k = 0; k < 3; ++k) {
        const int got = bytes[std::size_t((j * 96 + i) * 3 + k)];
        if (img.count(i, j) < 0) {
          ASSERT_EQ(got, 0);
        }
        ASSERT_LE(std::abs(got - int(linearToSrgbCode(c[k]))), 4) << i << "," << j;
        diff += std::abs(got - int(linearToSrgbCode(c[k])));
      }
    }
  EXPECT_GT(inside, 0);
  EXPECT_LT(diff / (96 * 64 * 3), 0.25);
}

TEST(Colouring, SupersamplesAverageLinearColours) {
  View view;
  view.width = 40, view.height = 30;
  EscapeParams p;
  p.maxIterations = 100;
  const EscapeImage img = renderEscape(view, p);
  const noise::Ramp ramp = *noise::Ramp::named("terrain");
  for (Colouring mode : {Colouring::kSmooth, Colouring::kHistogram}) {
    const std::vector<std::uint8_t> bytes = colourEscape(img, 2, ramp, mode, 100);
    ASSERT_EQ(bytes.size(), std::size_t(20 * 15 * 3));
    const std::vector<float> cdf = iterationCdf(img.count, 100);
    for (std::int64_t j = 0; j < 15; ++j)
      for (std::int64_t i = 0; i < 20; ++i) {
        vec3 sum(0.0f);
        for (int b = 0; b < 2; ++b)
          for (int a = 0; a < 2; ++a) sum += shadeSample(img, 2 * i + a, 2 * j + b, ramp, mode, cdf, 100);
        for (int k = 0; k < 3; ++k)
          ASSERT_EQ(bytes[std::size_t((j * 20 + i) * 3 + k)], linearToSrgbCode(sum[k] / 4.0f));
      }
  }
}

TEST(Colouring, HistogramOfAllOneCountIsTheRampEnd) {
  EscapeImage img;
  img.count = Grid<float>(3, 2, 7.0f, 1.0);
  const noise::Ramp bw = noise::Ramp::parse("0:#000000,1:#ffffff");
  const std::vector<std::uint8_t> bytes = colourEscape(img, 1, bw, Colouring::kHistogram, 10);
  for (std::uint8_t b : bytes) EXPECT_EQ(b, 255);  // CDF(7) = 1 → white
}

TEST(Colouring, DensityThroughTheRamp) {
  Grid<float> d(2, 1, 1.0);
  d.data()[0] = 0.0f, d.data()[1] = 2.0f;  // clamped to 1
  const std::vector<float> rgb = colourDensity(d, noise::Ramp::parse("0:#000000,1:#ffffff"));
  EXPECT_EQ(rgb, (std::vector<float>{0, 0, 0, 1, 1, 1}));
}

}  // namespace
}  // namespace proc::fractal
