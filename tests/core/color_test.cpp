// sRGB transfer functions: the analytic points of IEC 61966-2-1 and the 8-bit
// code path against rounding the float curve.
#include "proc/core/color.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace proc {
namespace {

TEST(Color, SrgbEndpointsAndLinearSegmentBoundary) {
  EXPECT_EQ(linearToSrgb(0.0f), 0.0f);
  EXPECT_NEAR(linearToSrgb(1.0f), 1.0f, 1e-6f);
  // The two branches meet at 0.0031308 → 0.04045 (12.92 · 0.0031308).
  EXPECT_NEAR(linearToSrgb(0.0031308f), 0.04045f, 1e-6f);
  EXPECT_NEAR(1.055f * std::pow(0.0031308f, 1.0f / 2.4f) - 0.055f, 0.04045f, 1e-5f);
  // Published reference points: mid grey 0.5 → 0.735357, 18 % grey → 0.461356,
  // and back, sRGB 0.5 → 0.214041 linear.
  EXPECT_NEAR(linearToSrgb(0.5f), 0.735357f, 2e-6f);
  EXPECT_NEAR(linearToSrgb(0.18f), 0.461356f, 2e-6f);
  EXPECT_NEAR(srgbToLinear(0.5f), 0.214041f, 2e-6f);
  EXPECT_EQ(linearToSrgb(-1.0f), 0.0f);
  EXPECT_NEAR(linearToSrgb(2.0f), 1.0f, 1e-6f);
}

TEST(Color, CodeEqualsRoundedFloatCurve) {
  // Dense in the dark end (where the curve is steep) and across [0, 1]. The
  // code bounds are found in linear light (srgbToLinear of k − ½), the float
  // curve is a pow: the two may disagree by one code within float rounding
  // of a half-code, and nowhere else.
  int exact = 0, nearHalf = 0;
  for (int i = 0; i <= 200000; ++i) {
    const float v = i < 100000 ? float(i) / 100000.0f * 0.01f : float(i - 100000) / 100000.0f;
    const double scaled = double(linearToSrgb(v)) * 255.0;
    const long expected = std::lround(scaled);
    const int code = linearToSrgbCode(v);
    ASSERT_EQ(linearToSrgb8(v), float(code) / 255.0f);
    if (code == expected) {
      ++exact;
      continue;
    }
    ASSERT_EQ(std::abs(code - int(expected)), 1) << "v = " << v;
    ASSERT_LT(std::abs(scaled - std::floor(scaled) - 0.5), 1e-4) << "v = " << v;
    ++nearHalf;
  }
  EXPECT_GT(exact, 200001 - 10);
  EXPECT_LE(nearHalf, 10);
  EXPECT_EQ(linearToSrgbCode(std::numeric_limits<float>::quiet_NaN()), 0);
  EXPECT_EQ(linearToSrgbCode(-0.5f), 0);
  EXPECT_EQ(linearToSrgbCode(7.0f), 255);
}

TEST(Color, CodesAreMonotoneAndHitEveryValue) {
  int last = 0;
  bool seen[256] = {};
  for (int i = 0; i <= 1 << 20; ++i) {
    const int c = linearToSrgbCode(float(i) / float(1 << 20));
    ASSERT_GE(c, last);
    last = c;
    seen[c] = true;
  }
  for (int c = 0; c < 256; ++c) EXPECT_TRUE(seen[c]) << c;
}

}  // namespace
}  // namespace proc
