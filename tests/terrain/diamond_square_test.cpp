#include "proc/terrain/diamond_square.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "proc/core/error.hpp"
#include "proc/core/memory.hpp"
#include "proc/terrain/analysis.hpp"

namespace proc::terrain {
namespace {

bool allFinite(const Grid<float>& g) {
  for (std::int64_t i = 0; i < g.size(); ++i)
    if (!std::isfinite(g.data()[i])) return false;
  return true;
}

TerrainParams params(Method method, double hurst, std::uint64_t seed) {
  TerrainParams p;
  p.method = method;
  p.hurst = hurst;
  p.seed = seed;
  p.latticeLog2 = 10;
  return p;
}

// The published variance laws, measured on 1025² terrains (4 seeds each):
// the structure function E|h(x+d) − h(x)|² ∝ d^(2H) over lags 2…N/16 and the
// radially averaged power spectrum ∝ k^−(2H+2).
class HurstLaw : public ::testing::TestWithParam<std::tuple<Method, double>> {};

TEST_P(HurstLaw, StructureFunctionAndSpectrumFollowH) {
  const auto [method, hurst] = GetParam();
  double structure = 0, spectrum = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const Grid<float> g = generate(params(method, hurst, seed), {0, 0, 1025, 1025});
    structure += hurstFromStructureFunction(g, 2, 1024 / 16) / 4;
    spectrum += hurstFromSpectrum(g, 8, 128) / 4;
  }
  EXPECT_NEAR(structure, hurst, 0.06);
  EXPECT_NEAR(spectrum, hurst, 0.08);
}

INSTANTIATE_TEST_SUITE_P(Terrain, HurstLaw,
                         ::testing::Combine(::testing::Values(Method::kDiamondSquare, Method::kSquareSquare),
                                            ::testing::Values(0.3, 0.5, 0.8)),
                         [](const auto& p) {
                           const bool ds = std::get<0>(p.param) == Method::kDiamondSquare;
                           return std::string(ds ? "DiamondSquare" : "SquareSquare") + "_H0" +
                                  std::to_string(int(std::get<1>(p.param) * 10));
                         });

// The accuracy figure every `proc terrain` run reports: the subsampled
// structure-function fit (10^5 seeded pairs per lag, lags 2 … 128) of
// default-size 1025² diamond-square terrains, 4 seeds per H. Expected: the
// analytic S(r) ∝ r^(2H), so measured H = requested H. Tolerance ±0.1 on the
// mean of 4: over 24 seeds the fit is biased by −0.003, −0.03 and −0.064 at
// H = 0.3, 0.5, 0.8 — the generator's bias, not the subsample's: the
// exhaustive estimator over the same lags shows −0.002, −0.026, −0.058 — and
// scatters by 0.010, 0.017, 0.028 per terrain (0.014 for a mean of 4 at
// H = 0.8), so ±0.1 leaves over 2.5 standard deviations past the bias. The
// three means must also be ordered: the figure tracks H.
TEST(Terrain, SubsampledStructureFunctionTracksRequestedHurst) {
  std::vector<double> measured;
  for (const double hurst : {0.3, 0.5, 0.8}) {
    double mean = 0;
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const auto fit =
          structureFunctionFit(generate(params(Method::kDiamondSquare, hurst, seed), {0, 0, 1025, 1025}));
      ASSERT_TRUE(fit.has_value());
      EXPECT_EQ(fit->lags.front(), 2);
      EXPECT_EQ(fit->lags.back(), 128);
      EXPECT_GT(fit->confidence, 0.0);
      EXPECT_LT(fit->confidence, 0.05) << "H " << hurst;
      mean += fit->hurst / 4;
    }
    EXPECT_NEAR(mean, hurst, 0.1) << "H " << hurst;
    measured.push_back(mean);
  }
  EXPECT_LT(measured[0], measured[1]);
  EXPECT_LT(measured[1], measured[2]);
}

// Miller (1986): diamond-square creases along its early subdivision lines;
// square-square subdivision does not.
TEST(Terrain, CreaseScore) {
  double ds = 0, ss = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    ds += creaseScore(generate(params(Method::kDiamondSquare, 0.8, seed), {0, 0, 1025, 1025}), 0, 0) / 4;
    ss += creaseScore(generate(params(Method::kSquareSquare, 0.8, seed), {0, 0, 1025, 1025}), 0, 0) / 4;
  }
  EXPECT_LE(ss, 1.10);
  EXPECT_GT(ds, 1.15);
}

TEST(Terrain, CornersAreHonouredOnTheLattice) {
  TerrainParams p = params(Method::kDiamondSquare, 0.5, 3);
  p.latticeLog2 = 4;
  p.corners = std::array<double, 4>{1.0, 2.0, 3.0, 4.0};
  const Grid<float> g = generate(p, {0, 0, 17, 17});
  EXPECT_EQ(g(0, 0), 1.0f);
  EXPECT_EQ(g(16, 0), 2.0f);
  EXPECT_EQ(g(0, 16), 3.0f);
  EXPECT_EQ(g(16, 16), 4.0f);
}

TEST(Terrain, WrapIsPeriodic) {
  for (Method m : {Method::kDiamondSquare, Method::kSquareSquare}) {
    TerrainParams p = params(m, 0.7, 5);
    p.latticeLog2 = 6;
    p.wrap = true;
    const Grid<float> g = generate(p, {0, 0, 129, 129});
    for (std::int64_t i = 0; i < 129; ++i) {
      EXPECT_EQ(g(i, 0), g(i, 64));
      EXPECT_EQ(g(0, i), g(64, i));
    }
    // And a far window equals the origin tile.
    const Grid<float> far = generate(p, {64 * 1000, -64 * 7, 65, 65});
    for (std::int64_t y = 0; y < 65; ++y)
      for (std::int64_t x = 0; x < 65; ++x) ASSERT_EQ(far(x, y), g(x, y));
  }
}

TEST(TerrainExtremes, HurstZeroAndOneAreFiniteAndOrdered) {
  for (Method m : {Method::kDiamondSquare, Method::kSquareSquare}) {
    const Grid<float> rough = generate(params(m, 0.0, 1), {0, 0, 257, 257});
    const Grid<float> smooth = generate(params(m, 1.0, 1), {0, 0, 257, 257});
    EXPECT_TRUE(allFinite(rough));
    EXPECT_TRUE(allFinite(smooth));
    EXPECT_LT(hurstFromStructureFunction(rough, 2, 16), hurstFromStructureFunction(smooth, 2, 16));
  }
}

TEST(TerrainExtremes, SmallestSize) {
  TerrainParams p = params(Method::kDiamondSquare, 0.8, 1);
  p.latticeLog2 = coveringLatticeLog2(3, false);
  EXPECT_EQ(p.latticeLog2, 1);
  const Grid<float> g = generate(p, {0, 0, 3, 3});
  EXPECT_EQ(g.size(), 9);
  EXPECT_TRUE(allFinite(g));
  EXPECT_EQ(coveringLatticeLog2(1025, false), 10);
  EXPECT_EQ(coveringLatticeLog2(1026, false), 11);
  EXPECT_EQ(coveringLatticeLog2(1024, true), 10);
}

TEST(TerrainExtremes, FlatTerrain) {
  TerrainParams p = params(Method::kDiamondSquare, 0.8, 1);
  p.amplitude = 0;
  const Grid<float> g = generate(p, {0, 0, 65, 65});
  for (std::int64_t i = 0; i < g.size(); ++i) ASSERT_EQ(g.data()[i], 0.0f);
}

TEST(TerrainExtremes, SeedsZeroAndMaxDiffer) {
  const Grid<float> a = generate(params(Method::kDiamondSquare, 0.8, 0), {0, 0, 65, 65});
  const Grid<float> b = generate(
      params(Method::kDiamondSquare, 0.8, std::numeric_limits<std::uint64_t>::max()), {0, 0, 65, 65});
  EXPECT_TRUE(allFinite(a));
  EXPECT_TRUE(allFinite(b));
  int same = 0;
  for (std::int64_t i = 0; i < a.size(); ++i) same += a.data()[i] == b.data()[i];
  EXPECT_LT(same, 10);
}

TEST(TerrainExtremes, WindowFarFromOrigin) {
  const std::int64_t far = std::int64_t{1} << 40;
  for (Method m : {Method::kDiamondSquare, Method::kSquareSquare}) {
    const TerrainParams p = params(m, 0.8, 9);
    const Grid<float> big = generate(p, {far, -far, 300, 200});
    const Grid<float> part = generate(p, {far + 100, -far + 50, 64, 64});
    EXPECT_TRUE(allFinite(big));
    for (std::int64_t y = 0; y < 64; ++y)
      for (std::int64_t x = 0; x < 64; ++x) ASSERT_EQ(part(x, y), big(100 + x, 50 + y));
    EXPECT_EQ(big.origin().x, double(far));
  }
}

TEST(TerrainExtremes, MemoryLimitCheckedBeforeAllocation) {
  const auto saved = memoryLimit();
  setMemoryLimit(64ull << 20);
  TerrainParams p = params(Method::kDiamondSquare, 0.8, 1);
  p.latticeLog2 = 11;
  EXPECT_NO_THROW(generate(p, {0, 0, 2049, 2049}));  // 16 MiB + levels
  p.latticeLog2 = 13;
  // 8193² floats = 256 MiB: refused before any allocation.
  try {
    generate(p, {0, 0, 8193, 8193});
    FAIL() << "expected a memory-limit error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    EXPECT_NE(std::string(e.what()).find("memory limit"), std::string::npos);
  }
  setMemoryLimit(saved);
  EXPECT_GT(estimateMemory(p, {0, 0, 8193, 8193}), 8193ull * 8193 * 4);
  EXPECT_LT(estimateMemory(p, {0, 0, 8193, 8193}), 8193ull * 8193 * 4 * 3 / 2);
}

TEST(TerrainExtremes, InvalidParametersAreClearErrors) {
  TerrainParams p = params(Method::kDiamondSquare, 1.5, 1);
  EXPECT_THROW(validate(p, {0, 0, 10, 10}), Error);
  p.hurst = std::nan("");
  EXPECT_THROW(validate(p, {0, 0, 10, 10}), Error);
  p.hurst = 0.5;
  p.amplitude = 1e300;
  EXPECT_THROW(validate(p, {0, 0, 10, 10}), Error);
  p.amplitude = -1;
  EXPECT_THROW(validate(p, {0, 0, 10, 10}), Error);
  p.amplitude = 1;
  EXPECT_THROW(validate(p, {0, 0, 0, 10}), Error);
  p.wrap = true;
  p.corners = std::array<double, 4>{0, 0, 0, 0};
  EXPECT_THROW(validate(p, {0, 0, 10, 10}), Error);
  p.wrap = false;
  p.corners.reset();
  EXPECT_NO_THROW(validate(p, {std::int64_t{1} << 60, -(std::int64_t{1} << 60), 10, 10}));
  EXPECT_THROW(validate(p, {std::int64_t{1} << 61, 0, 10, 10}), Error);
}

TEST(TerrainExtremes, HugeAndTinyAmplitudeStayFinite) {
  for (double a : {1e30, 1e-30}) {
    TerrainParams p = params(Method::kDiamondSquare, 0.0, 2);
    p.amplitude = a;
    p.latticeLog2 = 8;
    const Grid<float> g = generate(p, {0, 0, 257, 257});
    EXPECT_TRUE(allFinite(g)) << a;
    float biggest = 0;
    for (std::int64_t i = 0; i < g.size(); ++i) biggest = std::max(biggest, std::fabs(g.data()[i]));
    EXPECT_GT(biggest, a * 0.5);
    EXPECT_LT(biggest, a * 20);
  }
}

}  // namespace
}  // namespace proc::terrain
