// Linear light → sRGB for display images: the one conversion every writer of
// colour files uses (renders, fractal and noise colour images).
#pragma once

#include "proc/io/image.hpp"

namespace proc::io {

enum class SrgbPrecision {
  kFloat,  ///< each value becomes linearToSrgb(v) (for 16-bit files, or 8-bit where rounding happens at
           ///< write)
  kCode8,  ///< each value becomes linearToSrgb8(v): exactly the 8-bit code / 255 that rounding
           ///< linearToSrgb(v)·255 gives
};

/// Encodes image.pixels (linear light, any channel count, values clamped to
/// [0, 1]; NaN → 0 with kCode8) in place to sRGB and sets colorSpace to
/// "sRGB". Leaves `bytes` alone. Parallel (TBB); the result does not depend
/// on the thread count. kCode8 costs a binary search over 255 bounds per
/// value, kFloat one pow. Throws nothing.
void encodeSrgb(Image& image, SrgbPrecision precision);

}  // namespace proc::io
