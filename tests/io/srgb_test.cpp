// io::encodeSrgb: the one linear → sRGB conversion of colour images.
#include "proc/io/srgb.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "proc/core/color.hpp"

namespace proc::io {
namespace {

Image sweep(std::int64_t n) {
  Image img;
  img.width = n, img.height = 1, img.channels = 1;
  for (std::int64_t i = 0; i < n; ++i) img.pixels.push_back(float(i) / float(n - 1) * 1.2f - 0.1f);
  return img;
}

TEST(Srgb, FloatPrecisionIsThePowerCurve) {
  Image img = sweep(300000);  // several TBB chunks
  const Image linear = img;
  encodeSrgb(img, SrgbPrecision::kFloat);
  EXPECT_EQ(img.colorSpace, "sRGB");
  for (std::size_t i = 0; i < img.pixels.size(); ++i) {
    const float v = std::clamp(linear.pixels[i], 0.0f, 1.0f);
    const float expected = v <= 0.0031308f ? v * 12.92f : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
    ASSERT_EQ(img.pixels[i], expected) << i;
  }
}

TEST(Srgb, Code8PrecisionGivesRoundedCodes) {
  Image img = sweep(300000);
  img.pixels.push_back(std::numeric_limits<float>::quiet_NaN());
  img.width += 1;
  const Image linear = img;
  encodeSrgb(img, SrgbPrecision::kCode8);
  for (std::size_t i = 0; i + 1 < img.pixels.size(); ++i) {
    const long code = std::lround(double(linearToSrgb(linear.pixels[i])) * 255.0);
    ASSERT_EQ(img.pixels[i], float(code) / 255.0f) << i;
  }
  EXPECT_EQ(img.pixels.back(), 0.0f);
}

TEST(Srgb, LeavesBytesAndShapeAlone) {
  Image img;
  img.width = 1, img.height = 1, img.channels = 3;
  img.pixels = {0.0f, 1.0f, 0.5f};
  img.bytes = {1, 2, 3};
  encodeSrgb(img, SrgbPrecision::kCode8);
  EXPECT_EQ(img.bytes, (std::vector<std::uint8_t>{1, 2, 3}));
  EXPECT_EQ(img.pixels[0], 0.0f);
  EXPECT_EQ(img.pixels[1], 1.0f);
  EXPECT_EQ(img.pixels[2], 188.0f / 255.0f);  // sRGB(0.5) = 0.7354 → code 188
}

}  // namespace
}  // namespace proc::io
