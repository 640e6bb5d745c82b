// sRGB transfer functions (IEC 61966-2-1), for colours that cross between
// linear light (where shading and interpolation happen) and display files.
#pragma once

#include <cstdint>

namespace proc {

/// sRGB-encoded value in [0, 1] → linear light.
float srgbToLinear(float c);
/// Linear light → sRGB-encoded value, clamped to [0, 1] first.
float linearToSrgb(float c);
/// The same rounded to the nearest 8-bit code, as code / 255: found among
/// the 255 code boundaries in linear light (no pow per value). NaN → 0.
float linearToSrgb8(float c);
/// The 8-bit sRGB code of linear light c: lround(linearToSrgb8(c) · 255), in
/// 0 … 255 (NaN → 0). For byte images written without a float stage.
std::uint8_t linearToSrgbCode(float c);

}  // namespace proc
