#include "proc/noise/cellular.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "proc/core/rng.hpp"

namespace proc::noise {
namespace {

// A second implementation: brute force over a 9×9 block of cells, with the
// feature points placed by the same documented rule.
double bruteF(std::uint64_t seed, double x, double y, Distance m, int which) {
  std::vector<double> d;
  const double fx = std::floor(x), fy = std::floor(y);
  for (int i = -4; i <= 4; ++i)
    for (int j = -4; j <= 4; ++j) {
      const auto cx = std::int64_t(fx) + i, cy = std::int64_t(fy) + j;
      // Same hash layout as cellular.cpp: rng::hash(seed, cx, cy, "CELL").
      const std::uint64_t h = rng::hash(seed, cx, cy, 0x43454C4C);
      const double px = double(cx) + rng::toUniform(rng::mix64(h)),
                   py = double(cy) + rng::toUniform(rng::mix64(h + rng::kGolden));
      const double dx = x - px, dy = y - py;
      d.push_back(m == Distance::kEuclidean   ? std::hypot(dx, dy)
                  : m == Distance::kManhattan ? std::fabs(dx) + std::fabs(dy)
                                              : std::max(std::fabs(dx), std::fabs(dy)));
    }
  std::sort(d.begin(), d.end());
  return d[std::size_t(which)];
}

TEST(Cellular, ExactSearchMatchesBruteForce) {
  for (Distance m : {Distance::kEuclidean, Distance::kManhattan, Distance::kChebyshev})
    for (int k = 0; k < 3000; ++k) {
      const double x = (rng::uniform(1, k, 0, 0) - 0.5) * 100, y = (rng::uniform(1, k, 1, 0) - 0.5) * 100;
      const Cellular c = cellular2(3, x, y, m);
      ASSERT_NEAR(c.f1, bruteF(3, x, y, m, 0), 1e-12) << x << " " << y;
      ASSERT_NEAR(c.f2, bruteF(3, x, y, m, 1), 1e-12) << x << " " << y;
    }
}

TEST(Cellular, BoundsOrderAndGradients) {
  const double h = 1e-7;
  for (Distance m : {Distance::kEuclidean, Distance::kManhattan, Distance::kChebyshev})
    for (int dims : {2, 3}) {
      double maxF1 = 0, maxF2 = 0;
      for (int k = 0; k < 20000; ++k) {
        const double x = rng::uniform(2, k, 0, 0) * 50, y = rng::uniform(2, k, 1, 0) * 50,
                     z = rng::uniform(2, k, 2, 0) * 50;
        const Cellular c = dims == 2 ? cellular2(8, x, y, m) : cellular3(8, x, y, z, m);
        ASSERT_LE(c.f1, c.f2);
        maxF1 = std::max(maxF1, c.f1);
        maxF2 = std::max(maxF2, c.f2);
        if (k < 200) {
          const Cellular cx = dims == 2 ? cellular2(8, x + h, y, m) : cellular3(8, x + h, y, z, m);
          const Cellular cm = dims == 2 ? cellular2(8, x - h, y, m) : cellular3(8, x - h, y, z, m);
          if (std::fabs((cx.f1 - c.f1) - (c.f1 - cm.f1)) < 1e-9) {  // not on a cell edge
            EXPECT_NEAR(c.g1[0], (cx.f1 - cm.f1) / (2 * h), 1e-5);
          }
        }
      }
      EXPECT_LE(maxF1, cellularBound(dims, m, CellularReturn::kF1));
      EXPECT_LE(maxF2, cellularBound(dims, m, CellularReturn::kF2));
    }
}

TEST(Cellular, PeriodicTiles) {
  const Period p{4, 6, 3, 0};
  for (int k = 0; k < 500; ++k) {
    const double x = rng::uniform(3, k, 0, 0) * 4, y = rng::uniform(3, k, 1, 0) * 6,
                 z = rng::uniform(3, k, 2, 0) * 3;
    EXPECT_NEAR(cellular2(1, x, y, Distance::kEuclidean, p).f1,
                cellular2(1, x + 4, y - 12, Distance::kEuclidean, p).f1, 1e-12);
    EXPECT_NEAR(cellular3(1, x, y, z, Distance::kEuclidean, p).f2,
                cellular3(1, x - 8, y + 6, z + 3, Distance::kEuclidean, p).f2, 1e-12);
  }
}

TEST(Cellular, HugeAndNonFiniteCoordinates) {
  for (double base : {1e9, 1e12, -1e12, 1e300}) {
    const Cellular c = cellular2(1, base, 0.5, Distance::kEuclidean);
    EXPECT_TRUE(std::isfinite(c.f1) && std::isfinite(c.f2)) << base;
  }
  EXPECT_EQ(cellular2(1, std::nan(""), 0, Distance::kEuclidean).f1, 0.0);
}

}  // namespace
}  // namespace proc::noise
