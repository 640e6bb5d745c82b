// sRGB transfer functions (IEC 61966-2-1) and the 8-bit code search.
#include "proc/core/color.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace proc {

float srgbToLinear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }

float linearToSrgb(float c) {
  c = std::clamp(c, 0.0f, 1.0f);
  return c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

namespace {
// The linear values halfway between consecutive 8-bit sRGB codes.
const std::array<float, 255> kSrgbBounds = [] {
  std::array<float, 255> b{};
  for (int k = 1; k <= 255; ++k) b[std::size_t(k - 1)] = srgbToLinear((float(k) - 0.5f) / 255.0f);
  return b;
}();
}  // namespace

float linearToSrgb8(float c) {
  if (!(c > kSrgbBounds[0])) return 0.0f;  // also NaN
  // Branch-free binary search over the 255 bounds (256 slots).
  std::size_t lo = 0;
  for (std::size_t step = 128; step > 0; step >>= 1)
    if (lo + step <= 255 && kSrgbBounds[lo + step - 1] <= c) lo += step;
  return float(lo) / 255.0f;
}

std::uint8_t linearToSrgbCode(float c) { return std::uint8_t(std::lround(linearToSrgb8(c) * 255.0f)); }

}  // namespace proc
