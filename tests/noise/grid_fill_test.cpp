#include "proc/noise/grid_fill.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "proc/core/parallel.hpp"
#include "proc/core/simd.hpp"
#include "proc/noise/perlin.hpp"

namespace proc::noise {
namespace {

FractalParams fbm(int octaves, int dims = 3) {
  FractalParams p;
  p.type = FractalType::kFbm;
  p.octaves = octaves;
  p.dimensions = dims;
  p.frequency = 1.0;
  return p;
}

Grid<float> run(const Fractal& f, const Sampling& s, std::int64_t w, std::int64_t h, Stats* stats = nullptr,
                int threads = 2) {
  Grid<float> g(w, h);
  withThreads(threads, [&] { fill(f, s, g.view(), stats); });
  return g;
}

// The float SIMD path against the double path, at a smooth and a busy
// frequency (offset half a sample so samples avoid lattice points), for
// every Perlin-based type, 2D and 3D, plain and tiled.
TEST(GridFill, SimdWithinToleranceOfTheDoublePath) {
  for (FractalType t : {FractalType::kPerlin, FractalType::kFbm, FractalType::kTurbulence,
                        FractalType::kBillow, FractalType::kRidged})
    for (int dims : {2, 3})
      for (double step : {0.01, 1.37})
        for (bool tiled : {false, true}) {
          FractalParams p = fbm(t == FractalType::kPerlin ? 1 : 8, dims);
          p.type = t;
          if (tiled) p.tile[0] = p.tile[1] = step * 97;
          const Fractal f(p);
          Sampling s{0.5 * step, 0.5 * step, step, step, 0.37, 0};
          ASSERT_TRUE(simdApplies(f, s));
          Stats stats;
          const Grid<float> simd = run(f, s, 97, 23, &stats);
          EXPECT_EQ(stats.count("simd"), 1);
          double worst = 0;
          for (std::int64_t j = 0; j < 23; ++j)
            for (std::int64_t i = 0; i < 97; ++i) {
              const double ref = f.value(s.x0 + double(i) * s.dx, s.y0 + double(j) * s.dy, s.z);
              worst = std::max(worst, std::fabs(double(simd(i, j)) - ref));
            }
          EXPECT_LT(worst, 2e-5) << int(t) << " dims " << dims << " step " << step << " tiled " << tiled;
          EXPECT_GE(stats.metric("simd_max_deviation"), worst);  // a bound over every sample
        }
}

// Large images precompute per-octave code planes (a different table path):
// the same tolerance holds there, for 2D and 3D, plain and tiled.
TEST(GridFill, LargeImagesWithinToleranceToo) {
  for (int dims : {2, 3})
    for (bool tiled : {false, true}) {
      FractalParams p = fbm(8, dims);
      p.type = FractalType::kRidged;
      const double step = 1.37;
      if (tiled) p.tile[0] = p.tile[1] = step * 1024;
      const Fractal f(p);
      const Sampling s{0.5 * step, 0.5 * step, step, step, 0.37, 0};
      const Grid<float> g = run(f, s, 1024, 256);
      double worst = 0;
      for (std::int64_t j = 0; j < 256; j += 7)
        for (std::int64_t i = 0; i < 1024; i += 13)
          worst = std::max(worst, std::fabs(double(g(i, j)) -
                                            f.value(s.x0 + double(i) * step, s.y0 + double(j) * step, s.z)));
      EXPECT_LT(worst, 2e-5) << dims << " " << tiled;
    }
}

TEST(GridFill, ScalarModeUsesTheDoublePathExactly) {
  const Fractal f(fbm(6));
  const Sampling s{0.1, 0.2, 0.05, 0.05, 0.3, 0};
  setSimdMode(SimdMode::kScalar);
  Stats stats;
  const Grid<float> g = run(f, s, 40, 10, &stats);
  setSimdMode(SimdMode::kAuto);
  EXPECT_EQ(stats.count("simd"), 0);
  for (std::int64_t j = 0; j < 10; ++j)
    for (std::int64_t i = 0; i < 40; ++i)
      EXPECT_EQ(g(i, j), float(f.value(0.1 + double(i) * 0.05, 0.2 + double(j) * 0.05, 0.3)));
}

TEST(GridFill, DeterministicAcrossThreadCounts) {
  const Fractal f(fbm(8));
  const Sampling s{-3.3, 7.1, 0.013, 0.013, 2.0, 0};
  const Grid<float> a = run(f, s, 301, 203, nullptr, 1), b = run(f, s, 301, 203, nullptr, 2);
  EXPECT_EQ(std::memcmp(a.data(), b.data(), std::size_t(a.size()) * 4), 0);
}

// Huge origins on the batch path: finite, and continuous — neighbouring
// samples 1e-3 apart differ by < 0.01 (both paths).
TEST(GridFillExtremes, HugeOriginsStayContinuous) {
  const Fractal f(fbm(1));
  for (SimdMode mode : {SimdMode::kAuto, SimdMode::kScalar})
    for (double base : {1e6, 1e9, 1e12, -1e12}) {
      setSimdMode(mode);
      const Sampling s{base, base, 1e-3, 1e-3, 0.5, 0};
      const Grid<float> g = run(f, s, 200, 4);
      for (std::int64_t j = 0; j < 4; ++j)
        for (std::int64_t i = 0; i < 200; ++i) {
          ASSERT_TRUE(std::isfinite(g(i, j)));
          if (i > 0) {
            ASSERT_LT(std::fabs(g(i, j) - g(i - 1, j)), 0.01f) << base;
          }
        }
    }
  setSimdMode(SimdMode::kAuto);
}

// The largest |output − reference| over a grid, the reference computed here
// from the point functions (not the grid path).
template <class Ref>
double worstDeviation(const Grid<float>& g, const Sampling& s, Ref&& ref) {
  double worst = 0;
  for (std::int64_t j = 0; j < g.height(); ++j)
    for (std::int64_t i = 0; i < g.width(); ++i)
      worst =
          std::max(worst, std::fabs(double(g(i, j)) - ref(s.x0 + double(i) * s.dx, s.y0 + double(j) * s.dy)));
  return worst;
}

// Origins 1e6 … 1e15 (a step that is not a power of two, so the double
// path's coordinates round): every pixel equals the double-precision
// reference within the reported bound, and that bound stays within the
// stated tolerance 2e-5 — before the path choice, the SIMD path ran there,
// 0.20 (1e14) and 0.60 (1e15) away from it for the default fBm.
TEST(GridFillExtremes, HugeOriginsEqualTheDoublePathWithinTheReportedBound) {
  for (const double origin : {1e6, 1e8, 1e10, 1e12, 1e14, 1e15})
    for (const bool single : {true, false}) {
      FractalParams p = fbm(single ? 1 : 8);
      p.type = single ? FractalType::kPerlin : FractalType::kFbm;
      p.frequency = 4;
      const Fractal f(p);
      const Sampling s{origin + 0.37e-3, origin / 3, 1e-3, 1e-3, 0.5, 0};
      Stats stats;
      const Grid<float> g = run(f, s, 256, 6, &stats);
      const double bound = stats.metric("simd_max_deviation");
      EXPECT_EQ(stats.count("simd_deviation_measured"), 0);
      EXPECT_EQ(stats.count("simd_samples") + stats.count("double_samples"), 256 * 6);
      const double worst =
          single
              ? worstDeviation(
                    g, s, [&](double x, double y) { return perlin3(f.permutation(), x * 4, y * 4, 0.5 * 4); })
              : worstDeviation(g, s, [&](double x, double y) { return f.value(x, y, 0.5); });
      EXPECT_LE(worst, bound) << origin << " single " << single;
      EXPECT_LT(bound, 2e-5) << origin << " single " << single;
    }
}

// The SIMD path serves a column when every octave's amplitude-weighted
// lattice magnitude a_k·(f_k·(|x0| + |x|) + |offset_k|) is within 2^26
// cells. An overview of 0 … 1.2e8 at frequency 1 (one octave, no offset)
// straddles that: the left columns take the SIMD path, the right ones the
// double path, and the split is where the rule puts it.
TEST(GridFillExtremes, ATextureStraddlingTheLimitUsesBothPaths) {
  FractalParams p = fbm(1, 2);
  p.type = FractalType::kPerlin;
  const Fractal f(p);
  const std::int64_t width = 2048, height = 3;
  const double dx = 1.2e8 / double(width);
  const Sampling s{0.5 * dx, 0.5 * dx, dx, dx, 0, 0};
  Stats stats;
  const Grid<float> g = run(f, s, width, height, &stats);
  std::int64_t expected = 0;
  for (std::int64_t i = 0; i < width; ++i)
    if (std::fabs(s.x0) + std::fabs(s.x0 + double(i) * dx) <= 0x1p26) ++expected;
  ASSERT_GT(expected, 0);
  ASSERT_LT(expected, width);
  EXPECT_EQ(stats.count("simd"), 1);
  EXPECT_EQ(stats.count("simd_samples"), expected * height);
  EXPECT_EQ(stats.count("double_samples"), (width - expected) * height);
  EXPECT_EQ(stats.count("simd_segments"), height);
  EXPECT_EQ(stats.count("double_segments"), height);
  const FillPlan plan = planFill(f, s, width);
  EXPECT_EQ(plan.simdBegin, 0);
  EXPECT_EQ(plan.simdEnd, expected);
  // The double columns are the point function exactly (rounded to float).
  for (std::int64_t j = 0; j < height; ++j)
    for (std::int64_t i = expected; i < width; ++i)
      ASSERT_EQ(g(i, j), float(perlin2(f.permutation(), s.x0 + double(i) * dx, s.y0 + double(j) * dx)));
  const double worst =
      worstDeviation(g, s, [&](double x, double y) { return perlin2(f.permutation(), x, y); });
  EXPECT_LE(worst, stats.metric("simd_max_deviation"));
  // Centred on 0 and starting at |x0| = 5e7 (> 2^25), the SIMD columns are
  // the middle ones (|x| ≤ 2^26 − 5e7): two double pieces per row.
  const Sampling centred{-5e7, 0.5, 1e8 / double(width), dx, 0, 0};
  Stats both;
  run(f, centred, width, height, &both);
  EXPECT_GT(both.count("simd_samples"), 0);
  EXPECT_EQ(both.count("double_segments"), 2 * height);
}

// The reported deviation is a bound: at least the true maximum over every
// sample (computed here from Fractal::value), on ordinary cases of every
// Perlin-based type, 2D and 3D, plain and tiled, smooth to busy; and with
// exactDeviation the stats carry that true maximum itself. Forcing the SIMD
// path at origins past the limit checks the bound's magnitude term too.
TEST(GridFill, ReportedBoundCoversTheTrueDeviation) {
  for (FractalType t : {FractalType::kPerlin, FractalType::kFbm, FractalType::kTurbulence,
                        FractalType::kBillow, FractalType::kRidged})
    for (int dims : {2, 3})
      for (double step : {0.003, 0.37, 4.1})
        for (bool tiled : {false, true}) {
          FractalParams p = fbm(t == FractalType::kPerlin ? 1 : 6, dims);
          p.type = t;
          if (tiled) p.tile[0] = p.tile[1] = step * 131;
          const Fractal f(p);
          const Sampling s{0.31 * step - 20, 0.5 * step, step, step, 0.37, 0};
          Stats stats, measured;
          const Grid<float> g = run(f, s, 131, 9, &stats);
          FillOptions exact;
          exact.exactDeviation = true;
          Grid<float> h(131, 9);
          withThreads(2, [&] { fill(f, s, h.view(), &measured, nullptr, exact); });
          const double worst = worstDeviation(g, s, [&](double x, double y) { return f.value(x, y, 0.37); });
          const auto what = ::testing::Message()
                            << int(t) << " dims " << dims << " step " << step << " tiled " << tiled;
          EXPECT_EQ(stats.count("simd_samples"), 131 * 9) << what;
          EXPECT_GE(stats.metric("simd_max_deviation"), worst) << what;
          EXPECT_EQ(measured.count("simd_deviation_measured"), 1);
          EXPECT_EQ(measured.metric("simd_max_deviation"), worst) << what;
          EXPECT_EQ(measured.metric("simd_deviation_bound"), stats.metric("simd_max_deviation"));
        }
  FillOptions forced;
  forced.forceSimd = true;
  for (const double origin : {1e7, 1e9, 1e11, 1e13, 1e14}) {
    const Fractal f(fbm(4));
    const Sampling s{origin + 0.37e-3, 2.5, 1e-3, 1e-3, 0.37, 0};
    Stats stats;
    Grid<float> g(200, 4);
    withThreads(2, [&] { fill(f, s, g.view(), &stats, nullptr, forced); });
    ASSERT_EQ(stats.count("simd_samples"), 800);
    const double worst = worstDeviation(g, s, [&](double x, double y) { return f.value(x, y, 0.37); });
    EXPECT_GE(stats.metric("simd_max_deviation"), worst) << origin;
  }
}

TEST(GridFill, GradientsFillMatchesSample) {
  FractalParams p = fbm(5, 2);
  p.warp = 0.2;
  const Fractal f(p);
  EXPECT_FALSE(simdApplies(f, Sampling{}));
  Grid<float> v(16, 8);
  Grid<vec2> g(16, 8);
  fillWithGradient(f, Sampling{0, 0, 0.1, 0.1, 0, 0}, v.view(), g.view());
  const Sample s = f.sample(0.3, 0.5);
  EXPECT_FLOAT_EQ(v(3, 5), float(s.value));
  EXPECT_FLOAT_EQ(g(3, 5).x, float(s.gradient[0]));
}

}  // namespace
}  // namespace proc::noise
