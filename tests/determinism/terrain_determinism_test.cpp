#include <gtest/gtest.h>

#include <cstring>

#include "proc/core/parallel.hpp"
#include "proc/core/simd.hpp"
#include "proc/terrain/diamond_square.hpp"

namespace proc::terrain {
namespace {

Grid<float> run(Method m, std::uint64_t seed, Window w, int threads, int log2 = 10) {
  TerrainParams p;
  p.method = m;
  p.seed = seed;
  p.hurst = 0.7;
  p.latticeLog2 = log2;
  Grid<float> out;
  withThreads(threads, [&] { out = generate(p, w); });
  return out;
}

bool sameBytes(const Grid<float>& a, const Grid<float>& b) {
  return a.width() == b.width() && a.height() == b.height() &&
         std::memcmp(a.data(), b.data(), std::size_t(a.size()) * sizeof(float)) == 0;
}

class Determinism : public ::testing::TestWithParam<Method> {};

TEST_P(Determinism, SameSeedSameBytes) {
  EXPECT_TRUE(
      sameBytes(run(GetParam(), 7, {0, 0, 1025, 1025}, 2), run(GetParam(), 7, {0, 0, 1025, 1025}, 2)));
  EXPECT_FALSE(sameBytes(run(GetParam(), 7, {0, 0, 257, 257}, 2), run(GetParam(), 8, {0, 0, 257, 257}, 2)));
}

TEST_P(Determinism, OneAndTwoThreadsIdentical) {
  EXPECT_TRUE(
      sameBytes(run(GetParam(), 3, {0, 0, 1025, 1025}, 1), run(GetParam(), 3, {0, 0, 1025, 1025}, 2)));
}

TEST_P(Determinism, WindowEqualsCropOfLargerRun) {
  const Grid<float> full = run(GetParam(), 11, {0, 0, 1025, 1025}, 2);
  for (const Window w : {Window{0, 0, 1, 1}, Window{100, 200, 300, 400}, Window{513, 1, 512, 1024},
                         Window{1000, 1000, 25, 25}, Window{3, 700, 1022, 1}}) {
    const Grid<float> part = run(GetParam(), 11, w, 2);
    ASSERT_TRUE(sameBytes(part, crop(full, w.x0, w.y0, w.width, w.height)))
        << w.x0 << "," << w.y0 << "," << w.width << "," << w.height;
  }
  // Negative world coordinates: the window straddling the origin.
  const Grid<float> around = run(GetParam(), 11, {-300, -300, 600, 600}, 2);
  EXPECT_TRUE(sameBytes(crop(around, 300, 300, 300, 300), crop(full, 0, 0, 300, 300)));
}

// The SIMD kernels use the scalar path's float operations in the same order
// without FMA: the bits must match exactly.
TEST_P(Determinism, SimdMatchesScalarBitForBit) {
  for (const Window w :
       {Window{0, 0, 1025, 1025}, Window{-37, 11, 301, 77}, Window{(1ll << 32) - 100, 5, 300, 40}}) {
    setSimdMode(SimdMode::kScalar);
    const Grid<float> scalar = run(GetParam(), 5, w, 2);
    setSimdMode(SimdMode::kAuto);
    const Grid<float> simd = run(GetParam(), 5, w, 2);
    EXPECT_TRUE(sameBytes(scalar, simd)) << w.x0;
  }
}

INSTANTIATE_TEST_SUITE_P(Terrain, Determinism,
                         ::testing::Values(Method::kDiamondSquare, Method::kSquareSquare), [](const auto& p) {
                           return p.param == Method::kDiamondSquare ? "DiamondSquare" : "SquareSquare";
                         });

}  // namespace
}  // namespace proc::terrain
