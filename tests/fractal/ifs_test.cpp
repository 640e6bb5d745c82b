// Iterated function systems: the fern's fixed points and bounds, the chaos
// game's determinism, the file format's errors.
#include <gtest/gtest.h>

#include <cmath>

#include "proc/core/error.hpp"
#include "proc/fractal/geometric.hpp"
#include "proc/fractal/ifs.hpp"

namespace proc::fractal {
namespace {

std::string grammar(const char* name) { return std::string(PROC_GRAMMARS) + "/ifs/" + name + ".ifs"; }

std::string errorOf(const std::string& text) {
  try {
    parseIfs(text, "t.ifs");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Ifs, FernTipIsTheFixedPointAndTheAttractorStaysInItsBox) {
  const Ifs fern = loadIfs(grammar("fern"));
  ASSERT_EQ(fern.maps.size(), 4u);
  EXPECT_EQ(fern.name, "Barnsley fern");
  const dvec2 tip = fixedPoint(fern.maps[1]);
  EXPECT_NEAR(tip.x, 640.0 / 241, 1e-12);
  EXPECT_NEAR(tip.y, 2400.0 / 241, 1e-12);
  // The known bounding box: −2.1820 < x < 2.6558, 0 ≤ y < 9.9983.
  ChaosOptions o;
  o.points = 2000000;
  o.width = o.height = 256;
  const Density d = chaosGame(fern, o);
  EXPECT_GE(d.orbitLo.x, -2.1820);
  EXPECT_LE(d.orbitHi.x, 2.6558);
  EXPECT_GE(d.orbitLo.y, 0.0);
  EXPECT_LE(d.orbitHi.y, 9.9983);
  EXPECT_GT(d.orbitHi.y, 9.9);  // and reaches near the tip
  for (const dvec2& q : iterateSeedSet(fern, 7)) {
    EXPECT_TRUE(q.x > -2.1821 && q.x < 2.6559 && q.y >= 0 && q.y < 9.9984) << q.x << "," << q.y;
  }
}

TEST(Ifs, ChaosGameIsDeterministicPerSeed) {
  const Ifs s = loadIfs(grammar("sierpinski"));
  ChaosOptions o;
  o.points = 200000;
  o.width = o.height = 64;
  const Density a = chaosGame(s, o), b = chaosGame(s, o);
  EXPECT_EQ(std::vector<float>(a.density.data(), a.density.data() + a.density.size()),
            std::vector<float>(b.density.data(), b.density.data() + b.density.size()));
  o.seed = 2;
  const Density c = chaosGame(s, o);
  EXPECT_NE(std::vector<float>(a.density.data(), a.density.data() + a.density.size()),
            std::vector<float>(c.density.data(), c.density.data() + c.density.size()));
}

TEST(Ifs, SierpinskiAttractorHasItsDimension) {
  const auto pts = iterateSeedSet(loadIfs(grammar("sierpinski")), 10);
  EXPECT_EQ(pts.size(), 59049u);
  EXPECT_NEAR(boxCountingDimension(pts, 2, 3, 7).dimension, std::log(3.0) / std::log(2.0), 0.03);
}

TEST(Ifs, FormatErrorsAndProbabilities) {
  EXPECT_EQ(errorOf("map 1 2 3 4 5\n"),
            "t.ifs:1:14: a map needs 6 coefficients a b c d e f (and a probability), got 5");
  EXPECT_EQ(errorOf("map 1 2 x 4 5 6\n"), "t.ifs:1:9: 'x' is not a finite number");
  EXPECT_EQ(errorOf("map 0.5 0 0 0.5 0 0 -0.1\n"), "t.ifs:1:21: probability -0.1 is negative");
  EXPECT_EQ(errorOf("mapp 0.5 0 0 0.5 0 0\n"),
            "t.ifs:1:1: expected 'map a b c d e f [p]' or 'ifs: name', got 'mapp' (did you mean 'map'?)");
  EXPECT_EQ(errorOf("# nothing\n"), "t.ifs:2:1: no maps (expected lines 'map a b c d e f [p]')");
  EXPECT_EQ(errorOf("map 0.5 0 0 0.5 0 0 0\nmap 0.5 0 0 0.5 1 0 0\n"),
            "t.ifs:1:1: the probabilities sum to 0");
  // Weights whose sum overflows were "normalised" to all zero.
  EXPECT_EQ(errorOf("map 0.5 0 0 0.5 0 0 1e308\nmap 0.5 0 0 0.5 1 0 1e308\n"),
            "t.ifs:2:1: the probabilities sum to inf (too large to normalise)");
  EXPECT_EQ(errorOf("map 1e200 0 0 1e200 0 0\nmap 0.5 0 0 0.5 1 0\n"),
            "t.ifs:1:1: the determinants of the maps (their weights when no probability is given) overflow");
  // A NUL byte ended the number early ("0.5\09" was read as 0.5).
  EXPECT_EQ(errorOf(std::string("map 0.5") + '\0' + "9 0 0 0.5 0 0\n"),
            "t.ifs:1:8: a NUL byte (0x00): not a text file");
  // Probabilities that do not sum to 1 are normalised, with a warning.
  const Ifs ifs = parseIfs("map 0.5 0 0 0.5 0 0 1\nmap 0.5 0 0 0.5 1 0 3\n", "t.ifs");
  EXPECT_DOUBLE_EQ(ifs.maps[0].p, 0.25);
  ASSERT_EQ(ifs.warnings.size(), 1u);
  // Omitted probabilities: proportional to |det| (the maple leaf).
  const Ifs maple = loadIfs(grammar("maple"));
  double sum = 0;
  for (const AffineMap& m : maple.maps) sum += m.p;
  EXPECT_NEAR(sum, 1.0, 1e-12);
}

TEST(Ifs, SingularMapsAndDivergence) {
  // A zero-determinant map (the fern's stem) is fine; an expanding one is refused.
  const Ifs stem = parseIfs("map 0 0 0 0 0 0 0.5\nmap 0.5 0 0 0.5 1 1 0.5\n", "t.ifs");
  ChaosOptions o;
  o.points = 10000;
  o.width = o.height = 16;
  EXPECT_NO_THROW(chaosGame(stem, o));
  const Ifs wild = parseIfs("map 3 0 0 3 1 1\n", "t.ifs");
  EXPECT_THROW(chaosGame(wild, o), Error);
  EXPECT_NO_THROW(iterateSeedSet(stem, 5));
}

// Issue 14: the first half's density against all points' is distributed
// like the image's error. For near-multinomial cell counts with masses p_i,
// var(all_i − A_i) = var((B_i − A_i)/2) = p_i/n, so
// E L1 ≈ √(2/π)·Σ_i √p_i / √n: it falls as 1/√n (4× over 16× the points),
// and its size follows from the cell masses (read off the large run).
TEST(Ifs, DensityConvergenceFallsAsOneOverRootN) {
  const Ifs s = loadIfs(grammar("sierpinski"));
  ChaosOptions o;
  o.width = o.height = 64;
  o.points = 100000;
  const Density a = chaosGame(s, o);
  o.points = 1600000;
  const Density b = chaosGame(s, o);
  EXPECT_EQ(a.convergence.allPoints, a.plotted);
  EXPECT_NEAR(double(a.convergence.halfPoints), a.plotted / 2.0, 0.001 * double(a.plotted));
  const double ratio = a.convergence.l1 / b.convergence.l1;
  EXPECT_GT(ratio, 2.0) << a.convergence.l1 << " " << b.convergence.l1;
  EXPECT_LT(ratio, 8.0) << a.convergence.l1 << " " << b.convergence.l1;
  // Cell masses from the tone-mapped density: count = expm1(d·log1p(max)).
  std::vector<double> mass;
  double total = 0;
  for (std::int64_t i = 0; i < b.density.size(); ++i) {
    mass.push_back(std::expm1(double(b.density.data()[i]) * std::log1p(double(b.maxCount))));
    total += mass.back();
  }
  double rootSum = 0;
  for (double m : mass) rootSum += std::sqrt(m / total);
  const double predicted = std::sqrt(2 / M_PI) * rootSum / std::sqrt(double(a.plotted));
  EXPECT_GT(a.convergence.l1, predicted / 2) << predicted;
  EXPECT_LT(a.convergence.l1, predicted * 2) << predicted;
  EXPECT_GT(a.convergence.rms, 0.0);
}

}  // namespace
}  // namespace proc::fractal
