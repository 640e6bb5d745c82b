#include "proc/noise/permutation.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace proc::noise {
namespace {

const Permutation& ref() { return Permutation::reference(); }

// Moved from perlin_test.cpp.
TEST(Perlin, SeedsGiveDifferentDeterministicPermutations) {
  const Permutation a(1), b(1), c(2);
  int same = 0, differ = 0;
  for (int i = 0; i < 256; ++i) {
    EXPECT_EQ(a[i], b[i]);
    EXPECT_EQ(a[i], a[i + 256]);
    differ += a[i] != c[i];
  }
  EXPECT_GT(differ, 200);
  std::vector<int> seen(256, 0);
  for (int i = 0; i < 256; ++i) ++seen[std::size_t(a[i])];
  for (int v : seen) same += v == 1;
  EXPECT_EQ(same, 256);  // a permutation
  EXPECT_EQ(ref()[0], 151);
  EXPECT_EQ(ref()[255], 180);
}

TEST(Permutation, ReferenceIsPerlinsTableDoubled) {
  // The first entries of Ken Perlin's published table (ImprovedNoise.java).
  const int head[] = {151, 160, 137, 91, 90, 15, 131, 13, 201, 95, 96, 53, 194, 233, 7, 225};
  for (int i = 0; i < 16; ++i) EXPECT_EQ(ref()[i], head[i]) << i;
  std::vector<int> seen(256, 0);
  for (int i = 0; i < 256; ++i) {
    EXPECT_EQ(ref()[i + 256], ref()[i]) << i;
    ++seen[std::size_t(ref()[i])];
  }
  for (int v : seen) EXPECT_EQ(v, 1);
  EXPECT_EQ(ref().data()[300], ref()[300]);
}

TEST(Permutation, EverySeedGivesADoubledPermutation) {
  for (std::uint64_t seed : {0ull, 1ull, 42ull, 0xFFFFFFFFFFFFFFFFull}) {
    const Permutation p(seed);
    std::vector<int> seen(256, 0);
    for (int i = 0; i < 256; ++i) {
      ASSERT_EQ(p[i + 256], p[i]) << seed;
      ++seen[std::size_t(p[i])];
    }
    for (int v : seen) EXPECT_EQ(v, 1) << seed;
  }
}

}  // namespace
}  // namespace proc::noise
