// Stochastic fractals: their measurable statistics.
#include <gtest/gtest.h>

#include <cmath>

#include "proc/core/error.hpp"
#include "proc/fractal/geometric.hpp"
#include "proc/fractal/stochastic.hpp"

namespace proc::fractal {
namespace {

TEST(Stochastic, CoastlineDimensionIsTwoMinusH) {
  // (Below H ≈ 0.4 box counting at 2^14 points is biased low: 1.55 for H = 0.3.)
  for (double H : {0.5, 0.8}) {
    // Average over seeds: one coastline's estimate scatters.
    double sum = 0;
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      auto line = coastline(14, H, 0.3, seed);
      // Box counting needs the graph in a square of its own extent: stretch y.
      double lo = 1e300, hi = -1e300;
      for (const dvec2& p : line) lo = std::min(lo, p.y), hi = std::max(hi, p.y);
      for (dvec2& p : line) p.y = (p.y - lo) / (hi - lo);
      sum += boxCountingDimension(samplePolyline(line, 4), 2, 4, 9).dimension;
    }
    EXPECT_NEAR(sum / 4, 2 - H, 0.1) << "H = " << H;
  }
  EXPECT_EQ(coastline(10, 0.5, 0.1, 7), coastline(10, 0.5, 0.1, 7));
  EXPECT_THROW(coastline(10, 1.5, 0.1, 7), Error);
}

TEST(Stochastic, DiffusionLimitedAggregateHasDimensionNearOnePointSevenOne) {
  Stats stats;
  const Grid<std::uint8_t> g = diffusionLimitedAggregation(8000, 512, 3, &stats);
  EXPECT_EQ(stats.count("particles"), 8000);
  std::int64_t n = 0;
  for (std::int64_t i = 0; i < g.size(); ++i) n += g.data()[i];
  EXPECT_EQ(n, 8000);
  // Mass–radius over r = 6 … 64 cells; the accepted value for 2D DLA is
  // 1.71 (box counting on a cluster this small reads ~1.45: biased low).
  EXPECT_NEAR(massRadiusDimension(g, {256, 256}, 6, 64), 1.71, 0.1);
  // Issue 14: the fit over the radii the cluster resolves, 4 cells to its
  // radius of gyration, with an interval that holds the accepted 1.71
  // (on-lattice 2-D DLA: 1.70 ± 0.02 at this size, Meakin 1983; 1.715
  // off-lattice, Tolman & Meakin 1989).
  const auto fit = dlaDimension(g);
  ASSERT_TRUE(fit);
  EXPECT_EQ(fit->scaleMin, 4.0);
  EXPECT_NEAR(fit->scaleMax, radiusOfGyration(g), 1e-9);
  EXPECT_GT(fit->scaleMax, 32.0);  // at least three octaves
  EXPECT_LE(std::abs(fit->dimension - 1.71), fit->confidence) << fit->dimension << " ± " << fit->confidence;
  EXPECT_LT(fit->confidence, 0.25);
  EXPECT_GT(fit->confidence, 0.0);
  // Deterministic per seed.
  const Grid<std::uint8_t> again = diffusionLimitedAggregation(2000, 256, 3),
                           other = diffusionLimitedAggregation(2000, 256, 3);
  EXPECT_TRUE(std::equal(again.data(), again.data() + again.size(), other.data()));
}

TEST(Stochastic, RadiusOfGyrationAndTooSmallAClusterForADimension) {
  Grid<std::uint8_t> g(64, 64, std::uint8_t(0), 1.0);
  EXPECT_EQ(radiusOfGyration(g), 0.0);
  g(10, 20) = g(14, 20) = 1;  // two cells 4 apart: each 2 from their centre
  EXPECT_DOUBLE_EQ(radiusOfGyration(g), 2.0);
  EXPECT_FALSE(dlaDimension(g));  // rMax = 2 < 4 · rMin: not two octaves
  g(32, 32) = 1;
  EXPECT_THROW(massRadiusFit(g, {32, 32}, 4, 6, 5), Error);  // less than one octave
  const Grid<std::uint8_t> small = diffusionLimitedAggregation(100, 64, 1);
  EXPECT_FALSE(dlaDimension(small));
}

TEST(Stochastic, FlamesParseRenderAndStayFinite) {
  const Flame f = parseFlame(
      "map 0.5 0 0 0.5 0 0 0.5\nvar sinusoidal 1\ncolor 0.2\nmap 0.5 0.3 -0.3 0.5 0.4 0.1 0.5\nvar spherical "
      "0.6\nvar swirl 0.4\n",
      "f.ifs");
  ASSERT_EQ(f.maps.size(), 2u);
  EXPECT_EQ(f.maps[1].variations.size(), 2u);
  EXPECT_DOUBLE_EQ(f.maps[0].color, 0.2);
  const FlameImage img = renderFlame(f, 200000, 64, 64, 1, {vec3(1, 0, 0), vec3(0, 0, 1)});
  EXPECT_GT(img.plotted, 100000);
  for (std::int64_t i = 0; i < img.rgb.size(); ++i) EXPECT_TRUE(std::isfinite(img.rgb.data()[i]));
  const FlameImage again = renderFlame(f, 200000, 64, 64, 1, {vec3(1, 0, 0), vec3(0, 0, 1)});
  EXPECT_TRUE(std::equal(img.rgb.data(), img.rgb.data() + img.rgb.size(), again.rgb.data()));
  // Repeated variations of a map add up: one evaluation per kind.
  const Flame merged =
      parseFlame("map 0.5 0 0 0.5 0 0 1\nvar swirl 0.25\nvar linear 1\nvar swirl 0.5\n", "f.ifs");
  ASSERT_EQ(merged.maps[0].variations.size(), 2u);
  EXPECT_EQ(merged.maps[0].variations[0].second, 0.75);
  EXPECT_THROW(parseFlame("map 0.5 0 0 0.5 0 0 1\nvar swirl 1e308\nvar swirl 1e308\n", "f.ifs"), Error);
  try {
    parseFlame("map 0.5 0 0 0.5 0 0 1\nvar swril 1\n", "f.ifs");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("f.ifs:2:1: unknown variation 'swril'", 0), 0u) << e.what();
  }
}

// Issue 14: a flame's first-half-vs-all density difference falls as 1/√n
// (ifs.hpp: it is distributed like the image's error): about 4× over 16×.
TEST(Stochastic, FlameDensityConvergenceFallsAsOneOverRootN) {
  const Flame f = parseFlame(
      "map 0.5 0 0 0.5 0 0 0.5\nvar sinusoidal 1\ncolor 0.2\nmap 0.5 0.3 -0.3 0.5 0.4 0.1 0.5\nvar spherical "
      "0.6\nvar swirl 0.4\n",
      "f.ifs");
  const FlameImage a = renderFlame(f, 100000, 64, 64, 1, {vec3(1, 0, 0), vec3(0, 0, 1)});
  const FlameImage b = renderFlame(f, 1600000, 64, 64, 1, {vec3(1, 0, 0), vec3(0, 0, 1)});
  EXPECT_EQ(a.convergence.allPoints, a.plotted);
  const double ratio = a.convergence.l1 / b.convergence.l1;
  EXPECT_GT(ratio, 2.0) << a.convergence.l1 << " " << b.convergence.l1;
  EXPECT_LT(ratio, 8.0) << a.convergence.l1 << " " << b.convergence.l1;
}

}  // namespace
}  // namespace proc::fractal

// Plasma and clouds: the terrain and noise fields through the ramp, computed
// here a second time from the modules they come from.
#include <algorithm>

#include "proc/noise/texture.hpp"
#include "proc/terrain/diamond_square.hpp"

namespace proc::fractal {
namespace {

TEST(Stochastic, PlasmaIsDiamondSquareThroughTheRamp) {
  const noise::Ramp ramp = *noise::Ramp::named("terrain");
  const std::int64_t w = 70, h = 40;
  const std::vector<float> rgb = plasma(w, h, 0.7, 42, ramp);
  terrain::TerrainParams tp;
  tp.hurst = 0.7, tp.amplitude = 1, tp.seed = 42;
  tp.latticeLog2 = 7;  // 128 ≥ 70
  const Grid<float> g = terrain::generate(tp, {0, 0, w, h});
  const auto [lo, hi] = std::minmax_element(g.data(), g.data() + g.size());
  ASSERT_EQ(rgb.size(), std::size_t(w * h * 3));
  int atLow = 0, atHigh = 0;
  for (std::int64_t i = 0; i < w * h; ++i) {
    const double t = double((g.data()[i] - *lo) / (*hi - *lo));
    const vec3 c = ramp.at(t);
    for (int k = 0; k < 3; ++k) ASSERT_EQ(rgb[std::size_t(i * 3 + k)], c[k]) << i;
    atLow += t == 0.0, atHigh += t == 1.0;
  }
  EXPECT_EQ(atLow, 1);  // the minimum maps to the ramp's start, the maximum to its end
  EXPECT_EQ(atHigh, 1);
  EXPECT_NE(plasma(w, h, 0.7, 43, ramp), rgb);
}

TEST(Stochastic, CloudsAreTheCloudsPattern) {
  const noise::Ramp grey = *noise::Ramp::named("grey");
  const std::vector<float> rgb = clouds(16, 8, 5, grey);
  const noise::Texture tex(noise::Preset::kClouds, noise::presetFractal(noise::Preset::kClouds, 5));
  for (std::int64_t y = 0; y < 8; ++y)
    for (std::int64_t x = 0; x < 16; ++x) {
      const float t = float(tex.pattern(double(x) / 16 * 4, double(y) / 16 * 4).value);
      ASSERT_EQ(rgb[std::size_t((y * 16 + x) * 3)], grey.at(double(t)).x);
    }
}

TEST(Stochastic, PaletteAndClusterImage) {
  const std::vector<vec3> pal = rampPalette(noise::Ramp::parse("0:#000000,1:#ffffff"));
  ASSERT_EQ(pal.size(), 256u);
  EXPECT_EQ(pal.front(), vec3(0.0f));
  EXPECT_EQ(pal.back(), vec3(1.0f));
  Grid<std::uint8_t> cluster(3, 3, std::uint8_t(0), 1.0);
  cluster(1, 2) = 1;
  const std::vector<float> img = clusterImage(cluster, 4, 3);
  ASSERT_EQ(img.size(), 36u);
  for (std::int64_t i = 0; i < 12; ++i)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(img[std::size_t(i * 3 + k)], i == 2 * 4 + 1 ? 0.0f : 1.0f);
}

}  // namespace
}  // namespace proc::fractal
