#include "proc/io/srgb.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "proc/core/color.hpp"

namespace proc::io {

void encodeSrgb(Image& image, SrgbPrecision precision) {
  image.colorSpace = "sRGB";
  float* v = image.pixels.data();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, image.pixels.size(), 1 << 16),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      if (precision == SrgbPrecision::kCode8)
                        for (std::size_t i = r.begin(); i < r.end(); ++i) v[i] = linearToSrgb8(v[i]);
                      else
                        for (std::size_t i = r.begin(); i < r.end(); ++i) v[i] = linearToSrgb(v[i]);
                    });
}

}  // namespace proc::io
