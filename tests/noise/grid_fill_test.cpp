#include "proc/noise/grid_fill.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "proc/core/parallel.hpp"
#include "proc/core/simd.hpp"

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
          EXPECT_LE(stats.metric("simd_max_deviation"), worst);  // it samples a subset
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
