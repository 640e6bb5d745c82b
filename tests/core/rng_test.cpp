#include "proc/core/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

namespace proc::rng {
namespace {

TEST(Rng, HashChainEqualsDirectHash) {
  for (std::int64_t y : {-5, 0, 17}) {
    const std::uint64_t rk = rowKey(levelKey(42, 3), y);
    for (std::int64_t x : {-1000000000000ll, -1ll, 0ll, 7ll, 1ll << 40})
      EXPECT_EQ(cellHash(rk, x), hash(42, x, y, 3));
  }
}

TEST(Rng, SameCoordinatesSameValueDifferentSeedDifferentValue) {
  EXPECT_EQ(uniform(7, 3, 4, 1), uniform(7, 3, 4, 1));
  EXPECT_NE(uniform(7, 3, 4, 1), uniform(8, 3, 4, 1));
  EXPECT_NE(uniform(7, 3, 4, 1), uniform(7, 3, 4, 2));
  EXPECT_NE(uniform(7, 3, 4, 1), uniform(7, 4, 3, 1));  // not symmetric in x, y
}

// Mean and variance of U(0,1) are 1/2 and 1/12; with n = 10^6 samples the
// standard errors are 2.9e-4 and 2.6e-4; we allow 5 standard errors.
TEST(Rng, UniformMeanAndVariance) {
  const int n = 1000;
  double sum = 0, sumSq = 0;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double u = uniform(1, x, y, 0);
      ASSERT_GE(u, 0.0);
      ASSERT_LT(u, 1.0);
      sum += u;
      sumSq += u * u;
    }
  const double count = double(n) * n;
  const double mean = sum / count;
  const double var = sumSq / count - mean * mean;
  EXPECT_NEAR(mean, 0.5, 5 * 2.9e-4);
  EXPECT_NEAR(var, 1.0 / 12.0, 5 * 2.6e-4);
}

// Correlation between horizontal, vertical and level neighbours: for
// independent values the sample correlation has standard error 1/sqrt(n).
TEST(Rng, NoCorrelationBetweenNeighbours) {
  const int n = 1000;
  auto correlation = [&](auto other) {
    double sa = 0, sb = 0, sab = 0, saa = 0, sbb = 0;
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const double a = uniform(9, x, y, 0) - 0.5, b = other(x, y) - 0.5;
        sa += a, sb += b, sab += a * b, saa += a * a, sbb += b * b;
      }
    const double c = double(n) * n;
    return (sab / c - sa / c * sb / c) / std::sqrt((saa / c - sa * sa / c / c) * (sbb / c - sb * sb / c / c));
  };
  const double tol = 5.0 / 1000.0;
  EXPECT_NEAR(correlation([](int x, int y) { return uniform(9, x + 1, y, 0); }), 0.0, tol);
  EXPECT_NEAR(correlation([](int x, int y) { return uniform(9, x, y + 1, 0); }), 0.0, tol);
  EXPECT_NEAR(correlation([](int x, int y) { return uniform(9, x + 1, y + 1, 0); }), 0.0, tol);
  EXPECT_NEAR(correlation([](int x, int y) { return uniform(9, x, y, 1); }), 0.0, tol);
  EXPECT_NEAR(correlation([](int x, int y) { return uniform(10, x, y, 0); }), 0.0, tol);
}

// A hash that wrapped at 16 or 32 bits would repeat at these offsets.
TEST(Rng, NoRepetitionAtPowerOfTwoOffsets) {
  for (std::int64_t offset : {std::int64_t{1} << 16, std::int64_t{1} << 32, std::int64_t{1} << 48}) {
    int equal = 0;
    for (int i = 0; i < 10000; ++i) {
      equal += hash(3, i, 5, 0) == hash(3, i + offset, 5, 0);
      equal += hash(3, 5, i, 0) == hash(3, 5, i + offset, 0);
    }
    EXPECT_EQ(equal, 0) << "offset " << offset;
  }
  // And 10^6 consecutive cells give 10^6 distinct 64-bit values.
  std::set<std::uint64_t> values;
  for (int i = 0; i < 1000000; ++i) values.insert(hash(0, i, 0, 0));
  EXPECT_EQ(values.size(), 1000000u);
}

// The standard normal's moments: mean 0, variance 1, skewness 0, kurtosis 3,
// and the tail probability P(|x| > 3) = 0.0026998.
TEST(Rng, GaussianMoments) {
  const int n = 2000000;
  double m1 = 0, m2 = 0, m3 = 0, m4 = 0, tail = 0;
  for (int i = 0; i < n; ++i) {
    const double g = gaussian(5, i, 0, 0);
    ASSERT_TRUE(std::isfinite(g));
    m1 += g, m2 += g * g, m3 += g * g * g, m4 += g * g * g * g;
    tail += std::fabs(g) > 3.0;
  }
  m1 /= n, m2 /= n, m3 /= n, m4 /= n, tail /= n;
  EXPECT_NEAR(m1, 0.0, 5 / std::sqrt(double(n)));
  EXPECT_NEAR(m2, 1.0, 5 * std::sqrt(2.0 / n));
  EXPECT_NEAR(m3, 0.0, 5 * std::sqrt(15.0 / n));
  EXPECT_NEAR(m4, 3.0, 5 * std::sqrt(96.0 / n));
  EXPECT_NEAR(tail, 0.0026998, 5 * std::sqrt(0.0027 / n));
}

// The ziggurat's tail beyond R = 3.654 must be drawn too: P(|x| > 3.9) = 9.6e-5.
TEST(Rng, GaussianTailBeyondBaseLayer) {
  const int n = 4000000;
  int beyond = 0;
  double largest = 0;
  for (int i = 0; i < n; ++i) {
    const double g = gaussian(11, i, 1, 0);
    beyond += std::fabs(g) > 3.9;
    largest = std::max(largest, std::fabs(g));
  }
  const double expected = 9.6193e-5 * n;
  EXPECT_NEAR(beyond, expected, 5 * std::sqrt(expected));
  EXPECT_GT(largest, 4.5);
}

}  // namespace
}  // namespace proc::rng
