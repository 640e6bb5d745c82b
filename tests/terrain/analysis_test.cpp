// The analysis functions are checked against fields whose answer is known
// independently: analytic ramps, white noise, and fBm made by spectral
// synthesis (inverse FFT of k^-(H+1) amplitudes with random phases, a second
// construction that shares nothing with the subdivision generators).
#include "proc/terrain/analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <kiss_fftnd.h>

#include "proc/core/rng.hpp"

namespace proc::terrain {
namespace {

Grid<float> spectralField(std::int64_t m, double hurst, std::uint64_t seed) {
  std::vector<kiss_fft_cpx> spectrum(std::size_t(m * m)), field(spectrum.size());
  for (std::int64_t ky = 0; ky < m; ++ky)
    for (std::int64_t kx = 0; kx < m; ++kx) {
      const double fx = double(kx <= m / 2 ? kx : kx - m), fy = double(ky <= m / 2 ? ky : ky - m);
      const double k = std::sqrt(fx * fx + fy * fy);
      const double amp = k > 0 ? std::pow(k, -(hurst + 1.0)) * rng::gaussian(seed, kx, ky, 0) : 0.0;
      const double phase = 2 * M_PI * rng::uniform(seed, kx, ky, 1);
      spectrum[std::size_t(ky * m + kx)] = {float(amp * std::cos(phase)), float(amp * std::sin(phase))};
    }
  const int dims[2] = {int(m), int(m)};
  kiss_fftnd_cfg cfg = kiss_fftnd_alloc(dims, 2, 1, nullptr, nullptr);
  kiss_fftnd(cfg, spectrum.data(), field.data());
  kiss_fft_free(cfg);
  Grid<float> g(m, m);
  for (std::int64_t i = 0; i < m * m; ++i) g.data()[i] = field[std::size_t(i)].r;  // real part: a real fBm
  return g;
}

TEST(Analysis, StructureFunctionOfARampIsOne) {
  Grid<float> g(256, 256);
  for (std::int64_t y = 0; y < 256; ++y)
    for (std::int64_t x = 0; x < 256; ++x) g(x, y) = float(0.5 * x + 0.25 * y);
  EXPECT_NEAR(hurstFromStructureFunction(g, 2, 16), 1.0, 1e-6);
}

TEST(Analysis, WhiteNoiseHasHurstZeroAndNoCreases) {
  double structure = 0, spectrum = 0, crease = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    Grid<float> g(512, 512);
    for (std::int64_t i = 0; i < g.size(); ++i) g.data()[i] = float(rng::gaussian(seed, i, 0, 0));
    structure += hurstFromStructureFunction(g, 2, 32) / 4;
    spectrum += hurstFromSpectrum(g, 8, 64) / 4;
    crease += creaseScore(g, 0, 0) / 4;
  }
  EXPECT_NEAR(structure, 0.0, 0.01);
  // White noise spectrum is flat: slope 0 = −(2H + 2) → H = −1.
  EXPECT_NEAR(spectrum, -1.0, 0.04);
  EXPECT_NEAR(crease, 1.0, 0.03);
}

TEST(Analysis, SpectralSynthesisRecoversHurst) {
  for (double h : {0.3, 0.5, 0.8}) {
    double spectral = 0, structure = 0;
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const Grid<float> g = spectralField(512, h, seed);
      spectral += hurstFromSpectrum(g, 8, 64) / 4;
      structure += hurstFromStructureFunction(g, 2, 32) / 4;
    }
    EXPECT_NEAR(spectral, h, 0.05) << "H " << h;
    EXPECT_NEAR(structure, h, 0.08) << "H " << h;
  }
}

// The subsampled fit against an independent construction (spectral synthesis,
// 512²: lags 2 … 64): the analytic law S ∝ r^(2H) says measured = requested.
// Same tolerance as the exhaustive estimator above (4 seeds, ±0.08).
TEST(Analysis, SubsampledStructureFunctionRecoversSpectralHurst) {
  for (double h : {0.3, 0.5, 0.8}) {
    double structure = 0;
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const auto fit = structureFunctionFit(spectralField(512, h, seed));
      ASSERT_TRUE(fit.has_value());
      EXPECT_EQ(fit->lags, (std::vector<std::int64_t>{2, 4, 8, 16, 32, 64}));
      EXPECT_EQ(fit->pairsPerLag, 100000);
      structure += fit->hurst / 4;
    }
    EXPECT_NEAR(structure, h, 0.08) << "H " << h;
  }
}

// A ramp 0.5·x: the pairs along x differ by r/2, those along y (the odd runs
// of 128 on a 256² grid: 49 952 of the 10^5) by 0, so S(r) = 0.50048 · r²/4
// exactly:
// H = 1 with no residual. Too small a
// grid (fewer than three lags), or a flat one, has no fit.
TEST(Analysis, SubsampledStructureFunctionOfARampAndItsLimits) {
  Grid<float> g(256, 256);
  for (std::int64_t y = 0; y < 256; ++y)
    for (std::int64_t x = 0; x < 256; ++x) g(x, y) = float(0.5 * x);
  const auto fit = structureFunctionFit(g);
  ASSERT_TRUE(fit.has_value());
  EXPECT_NEAR(fit->hurst, 1.0, 1e-6);
  EXPECT_NEAR(fit->structure[0], 0.50048, 1e-6);
  EXPECT_LT(fit->confidence, 1e-6);
  EXPECT_FALSE(structureFunctionFit(Grid<float>(63, 200)).has_value());
  EXPECT_FALSE(structureFunctionFit(Grid<float>(256, 256, 3.0f, 1.0)).has_value());
}

// A V-shaped valley along row 64: the only non-zero second difference is on
// that row. 31 of the 254 interior rows (and 31 of the 254 interior columns)
// are lattice lines, so the score is (254 + 254) / (31 + 31) = 8.19 when row 64
// is one of them and 0 when the world is shifted so that it is not.
TEST(Analysis, CreaseScoreOfASingleKink) {
  Grid<float> g(256, 256);
  for (std::int64_t y = 0; y < 256; ++y)
    for (std::int64_t x = 0; x < 256; ++x) g(x, y) = float(0.125 * std::abs(double(y - 64)));
  EXPECT_NEAR(creaseScore(g, 0, 0), 508.0 / 62.0, 1e-9);
  EXPECT_EQ(creaseScore(g, 0, 3), 0.0);
}

}  // namespace
}  // namespace proc::terrain
