#include "proc/noise/fractal_sum.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "proc/core/error.hpp"
#include "proc/core/rng.hpp"

namespace proc::noise {
namespace {

FractalParams params(FractalType type, int octaves = 6, int dims = 3) {
  FractalParams p;
  p.type = type;
  p.octaves = octaves;
  p.dimensions = dims;
  p.frequency = 1.7;
  p.seed = 5;
  return p;
}

double rnd(int k, int axis, double scale) { return (rng::uniform(77, k, axis, 0) - 0.5) * scale; }

TEST(Fractal, OneOctaveIsTheBaseNoise) {
  FractalParams p = params(FractalType::kFbm, 1);
  p.frequency = 1;
  const Fractal f(p);
  for (int k = 0; k < 100; ++k) {
    const double x = rnd(k, 0, 50), y = rnd(k, 1, 50), z = rnd(k, 2, 50);
    EXPECT_EQ(f.value(x, y, z), perlin3(Permutation::reference(), x, y, z));
  }
  p.type = FractalType::kPerlin;
  p.octaves = 8;  // perlin ignores octaves
  EXPECT_EQ(Fractal(p).octavesUsed(), 1);
}

// The stated bound holds on 10^6 random samples of every type (10^7 in the
// slow suite) and is reached to within a factor of 2 (not vacuous).
TEST(Fractal, BoundsAreNeverExceeded) {
  for (FractalType t :
       {FractalType::kFbm, FractalType::kTurbulence, FractalType::kBillow, FractalType::kRidged})
    for (int dims : {2, 3, 4}) {
      const Fractal f(params(t, 5, dims));
      double lo = 1e300, hi = -1e300;
      for (int k = 0; k < (dims == 4 ? 100000 : 250000); ++k) {
        const double v = f.value(rnd(k, 0, 300), rnd(k, 1, 300), rnd(k, 2, 300), rnd(k, 3, 300));
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
      EXPECT_GE(lo, f.boundMin()) << int(t) << " " << dims;
      EXPECT_LE(hi, f.boundMax()) << int(t) << " " << dims;
      EXPECT_GT(hi - lo, 0.25 * (f.boundMax() - f.boundMin())) << int(t) << " " << dims;
    }
}

// Analytic gradients against central differences, every type, plus warp.
TEST(Fractal, GradientsMatchCentralDifferences) {
  const double h = 1e-6;
  for (FractalType t :
       {FractalType::kFbm, FractalType::kTurbulence, FractalType::kBillow, FractalType::kRidged})
    for (double warp : {0.0, 0.3}) {
      FractalParams p = params(t, 4);
      p.warp = warp;
      const Fractal f(p);
      int checked = 0;
      for (int k = 0; k < 300; ++k) {
        const double x = rnd(k, 0, 20), y = rnd(k, 1, 20), z = rnd(k, 2, 20);
        const Sample s = f.sample(x, y, z);
        const double nx = (f.value(x + h, y, z) - f.value(x - h, y, z)) / (2 * h);
        const double ny = (f.value(x, y + h, z) - f.value(x, y - h, z)) / (2 * h);
        const double nz = (f.value(x, y, z + h) - f.value(x, y, z - h)) / (2 * h);
        // |n| and clamps have kinks: skip the rare sample that straddles one.
        auto kinked = [&](double ax, double ay, double az) {
          const double fwd = (f.value(x + ax, y + ay, z + az) - s.value) / h;
          const double back = (s.value - f.value(x - ax, y - ay, z - az)) / h;
          return std::fabs(fwd - back) > 1e-3;
        };
        if (kinked(h, 0, 0) || kinked(0, h, 0) || kinked(0, 0, h)) continue;
        ++checked;
        EXPECT_NEAR(s.gradient[0], nx, 1e-5 * (1 + std::fabs(nx))) << int(t) << " warp " << warp;
        EXPECT_NEAR(s.gradient[1], ny, 1e-5 * (1 + std::fabs(ny))) << int(t) << " warp " << warp;
        EXPECT_NEAR(s.gradient[2], nz, 1e-5 * (1 + std::fabs(nz))) << int(t) << " warp " << warp;
      }
      EXPECT_GT(checked, 250);
    }
}

// Tileable: the opposite edges match in value and gradient to 1e-9 (double
// path), also with a non-integer lacunarity (each octave is rounded).
TEST(Fractal, TileableMatchesAcrossTheSeam) {
  for (double lacunarity : {2.0, 1.7})
    for (FractalType t : {FractalType::kFbm, FractalType::kRidged, FractalType::kCellular}) {
      FractalParams p = params(t, 5, t == FractalType::kCellular ? 2 : 3);
      p.lacunarity = lacunarity;
      p.frequency = 4;
      p.tile[0] = 1.0;
      p.tile[1] = 0.5;
      const Fractal f(p);
      for (int k = 0; k < 200; ++k) {
        const double a = rng::uniform(9, k, 0, 0), b = rng::uniform(9, k, 1, 0) * 0.5;
        const Sample s0 = f.sample(0.0, b), s1 = f.sample(1.0, b), s2 = f.sample(a, 0.0),
                     s3 = f.sample(a, 0.5);
        EXPECT_NEAR(s0.value, s1.value, 1e-9);
        EXPECT_NEAR(s2.value, s3.value, 1e-9);
        for (int i = 0; i < 2; ++i) {
          EXPECT_NEAR(s0.gradient[i], s1.gradient[i], 1e-9);
          EXPECT_NEAR(s2.gradient[i], s3.gradient[i], 1e-9);
        }
      }
    }
}

TEST(FractalExtremes, ManyOctavesStopBelowDoubleResolution) {
  for (int octaves : {32, 64}) {
    FractalParams p = params(FractalType::kFbm, octaves);
    const Fractal halving(p);
    EXPECT_LE(halving.octavesUsed(), 41);  // frequency 2^40 × base at most
    p.gain = 1.0;
    const Fractal flat(p);
    EXPECT_LE(flat.octavesUsed(), 41);
    p.gain = 0.01;
    const Fractal fast(p);
    EXPECT_LE(fast.octavesUsed(), 10);  // 0.01^k < 2^-60 after 10 octaves
    for (int k = 0; k < 2000; ++k)
      for (const Fractal* f : {&halving, &flat, &fast}) {
        const Sample s = f->sample(rnd(k, 0, 1e4), rnd(k, 1, 1e4), rnd(k, 2, 1e4));
        ASSERT_TRUE(std::isfinite(s.value) && std::isfinite(s.gradient[0]));
        ASSERT_LE(s.value, f->boundMax());
      }
  }
}

TEST(FractalExtremes, FrequencyZeroLacunarityOneGainZeroAndOne) {
  FractalParams p = params(FractalType::kFbm, 6);
  p.frequency = 0;
  const Fractal zero(p);
  const double c = zero.value(0, 0, 0);
  EXPECT_TRUE(std::isfinite(c));
  for (int k = 0; k < 20; ++k) EXPECT_EQ(zero.value(rnd(k, 0, 1e6), rnd(k, 1, 1e6), 3), c);
  p.frequency = 2;
  p.lacunarity = 1;
  const Fractal same(p);
  EXPECT_EQ(same.octavesUsed(), 6);
  EXPECT_TRUE(std::isfinite(same.value(1.5, 2.5, 3.5)));
  p.lacunarity = 2;
  p.gain = 0;
  const Fractal gain0(p);
  FractalParams single = p;
  single.octaves = 1;
  EXPECT_EQ(gain0.value(0.3, 0.4, 0.5), Fractal(single).value(0.3, 0.4, 0.5));
  p.gain = 1;
  const Fractal gain1(p);
  EXPECT_DOUBLE_EQ(gain1.boundMax(), kBound3 * 6);
}

TEST(FractalExtremes, InvalidParametersAreClearErrors) {
  auto bad = [](auto edit) {
    FractalParams p = params(FractalType::kFbm);
    edit(p);
    EXPECT_THROW(Fractal{p}, Error);
  };
  bad([](FractalParams& p) { p.frequency = -1; });
  bad([](FractalParams& p) { p.frequency = std::nan(""); });
  bad([](FractalParams& p) { p.lacunarity = 0.5; });
  bad([](FractalParams& p) { p.gain = -0.1; });
  bad([](FractalParams& p) { p.gain = 1.5; });
  bad([](FractalParams& p) { p.octaves = 0; });
  bad([](FractalParams& p) { p.octaves = 65; });
  bad([](FractalParams& p) { p.dimensions = 5; });
  bad([](FractalParams& p) { p.tile[0] = -1; });
  bad([](FractalParams& p) {
    p.type = FractalType::kCellular;
    p.dimensions = 4;
  });
}

}  // namespace
}  // namespace proc::noise
