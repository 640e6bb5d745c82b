// Slow cases (ctest label "slow", outside CI): the fractal bounds over 10^7
// random samples.
#include <gtest/gtest.h>

#include "proc/core/rng.hpp"
#include "proc/noise/fractal_sum.hpp"

namespace proc::noise {
namespace {

TEST(SlowNoise, FbmBoundsHoldOverTenMillionSamples) {
  for (FractalType t :
       {FractalType::kFbm, FractalType::kTurbulence, FractalType::kBillow, FractalType::kRidged}) {
    FractalParams p;
    p.type = t;
    p.octaves = 8;
    p.frequency = 1.3;
    const Fractal f(p);
    for (int k = 0; k < 10000000; ++k) {
      const double v = f.value(rng::uniform(1, k, 0, 0) * 512, rng::uniform(1, k, 1, 0) * 512,
                               rng::uniform(1, k, 2, 0) * 512);
      ASSERT_GE(v, f.boundMin());
      ASSERT_LE(v, f.boundMax());
    }
  }
}

}  // namespace
}  // namespace proc::noise
