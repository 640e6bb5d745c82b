// Escape-time fractals against published and analytic oracles.
#include <gtest/gtest.h>

#include <cmath>

#include "proc/core/error.hpp"
#include "proc/core/simd.hpp"
#include "proc/fractal/escape_time.hpp"

namespace proc::fractal {
namespace {

EscapeParams mandelbrot(int iterations, bool checks = true) {
  EscapeParams p;
  p.maxIterations = iterations;
  p.interiorChecks = checks;
  return p;
}

TEST(Escape, SlowEscapeNearTheParabolicPointTakesThePublishedCount) {
  // c = −0.75 + ε·i escapes after ≈ π/ε iterations (the "π in the
  // Mandelbrot set" counts, with bailout |z| > 2): exactly these in double.
  for (bool checks : {false, true}) {
    EXPECT_EQ(escapeCount({-0.75, 1e-5}, mandelbrot(1000000, checks)), 314160);
    EXPECT_EQ(escapeCount({-0.75, 1e-4}, mandelbrot(1000000, checks)), 31417);
  }
}

TEST(Escape, TheRealAxisInTheSetIsExactlyMinusTwoToAQuarter) {
  for (double x : {-2.0, -1.9, -1.5, -1.0, -0.75, -0.5, 0.0, 0.2, 0.25})
    EXPECT_EQ(escapeCount({x, 0}, mandelbrot(200000, false)), -1) << x;
  for (double x : {-2.0000001, 0.2501, 0.26, 0.3, -2.1})
    EXPECT_GT(escapeCount({x, 0}, mandelbrot(200000)), 0) << x;
}

TEST(Escape, JuliaSetsAreConnectedExactlyForParametersInTheSet) {
  // Fatou–Julia: J(c) is connected iff the critical orbit (from 0) is bounded.
  for (dvec2 c : {dvec2(0, 0), dvec2(-1, 0), dvec2(-2, 0), dvec2(0, 1)})
    EXPECT_EQ(escapeCount(c, mandelbrot(100000)), -1) << c.x << "," << c.y;
  for (dvec2 c : {dvec2(0.26, 0), dvec2(-2.0001, 0)}) EXPECT_GT(escapeCount(c, mandelbrot(100000)), 0);
  // The same through the Julia iteration started at the critical point.
  EscapeParams j = mandelbrot(100000);
  j.formula = Formula::kJulia;
  for (dvec2 c : {dvec2(0, 0), dvec2(-1, 0), dvec2(-2, 0), dvec2(0, 1)}) {
    j.julia = c;
    EXPECT_EQ(escapeCount({0, 0}, j), -1);
  }
  j.julia = {0.26, 0};
  EXPECT_GT(escapeCount({0, 0}, j), 0);
}

TEST(Escape, SimdAndScalarAgreeOnEveryPixel) {
  View v;
  v.cx = -0.6, v.cy = 0.1, v.radius = 1.3, v.width = 203, v.height = 101;  // not a multiple of any lane count
  for (Formula f : {Formula::kMandelbrot, Formula::kJulia}) {
    EscapeParams p = mandelbrot(700);
    p.formula = f;
    p.julia = {-0.8, 0.156};
    const EscapeImage a = renderEscape(v, p), b = renderEscapeScalar(v, p);
    for (std::int64_t k = 0; k < a.count.size(); ++k) {
      ASSERT_EQ(a.count.data()[k], b.count.data()[k]) << "pixel " << k;
      ASSERT_FLOAT_EQ(a.smooth.data()[k], b.smooth.data()[k]);
    }
  }
}

TEST(Escape, PixelCentresFollowTheDocumentedFormula) {
  View v;
  v.cx = -0.5, v.cy = 0.25, v.radius = 1.0, v.width = 7, v.height = 5;
  const EscapeParams p = mandelbrot(5000);
  const EscapeImage img = renderEscape(v, p);
  const double step = 2 * v.radius / double(v.height);
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 7; ++i) {
      const dvec2 c(v.cx + (i + 0.5 - 7 / 2.0) * step, v.cy + (5 / 2.0 - j - 0.5) * step);
      EXPECT_EQ(img.count(i, j), float(escapeCount(c, p)));
    }
}

TEST(Escape, InteriorChecksOnlySkipWorkNeverChangeCounts) {
  View v;
  v.width = 160, v.height = 90;
  const EscapeImage on = renderEscape(v, mandelbrot(2000)), off = renderEscape(v, mandelbrot(2000, false));
  EXPECT_EQ(std::vector<float>(on.count.data(), on.count.data() + on.count.size()),
            std::vector<float>(off.count.data(), off.count.data() + off.count.size()));
  EXPECT_GT(on.interiorByTest, 1000);
  EXPECT_LT(on.iterations, off.iterations / 3);
}

TEST(Escape, SolidGuessingReportsWhatItGuessed) {
  View v;
  v.width = 320, v.height = 180;
  EscapeParams p = mandelbrot(500);
  const EscapeImage exact = renderEscape(v, p);
  p.guess = true;
  const EscapeImage guessed = renderEscape(v, p);
  EXPECT_GT(guessed.guessed, 320 * 180 / 10);
  std::int64_t differ = 0;
  for (std::int64_t k = 0; k < exact.count.size(); ++k)
    differ += exact.count.data()[k] != guessed.count.data()[k];
  EXPECT_LT(differ, 320 * 180 / 100);
}

TEST(Escape, NewtonBasinsAndItsCriticalPoint) {
  EscapeParams p;
  p.formula = Formula::kNewton;
  p.maxIterations = 100;
  View v;
  v.cx = 0, v.cy = 0, v.radius = 1.5, v.width = 41, v.height = 41;  // pixel (20, 20) is exactly z = 0
  const EscapeImage img = renderEscape(v, p);
  ASSERT_EQ(img.roots.size(), 3u);
  for (const dvec2& r : img.roots) EXPECT_NEAR(std::hypot(r.x, r.y), 1.0, 1e-12);
  EXPECT_EQ(img.root(20, 20), 255);  // p'(0) = 0: not converged, no NaN
  EXPECT_EQ(img.count(20, 20), -1.0f);
  // A point near each root converges to it.
  int found[3] = {0, 0, 0};
  for (std::int64_t k = 0; k < img.root.size(); ++k)
    if (img.root.data()[k] < 3) ++found[img.root.data()[k]];
  for (int n : found) EXPECT_GT(n, 200);
  for (std::int64_t k = 0; k < img.count.size(); ++k) EXPECT_TRUE(std::isfinite(img.count.data()[k]));
}

TEST(Escape, AMillionIterationsAndPointsOnTheBoundary) {
  // Boundary points: the cusp 1/4, the tip −2, the Misiurewicz point i.
  for (dvec2 c : {dvec2(0.25, 0), dvec2(-2, 0), dvec2(0, 1)})
    EXPECT_EQ(escapeCount(c, mandelbrot(1000000, false)), -1);
  EXPECT_EQ(escapeCount({-0.1, 0.1}, mandelbrot(1000000, false)), -1);
}

TEST(Escape, ViewsDoubleCannotResolveAreRefused) {
  ViewText t{"-0.75", "0.1", "1e-8"};
  EXPECT_NO_THROW(parseView(t, 1920, 1080));
  t.radius = "1e-12";
  EXPECT_THROW(parseView(t, 1920, 1080), Error);
  t.radius = "1e-1000";
  try {
    parseView(t, 1920, 1080);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("a zoom of 1e1000"), std::string::npos) << e.what();
  }
  EXPECT_NEAR(decimalLog10("1e-1000"), -1000, 1e-12);
  EXPECT_NEAR(decimalLog10("0.00025e3"), std::log10(0.25), 1e-12);
  EXPECT_THROW(decimalLog10("1e"), Error);
  EXPECT_THROW(decimalLog10("abc"), Error);
  // Near 0, double resolves much finer spacings.
  ViewText z{"0", "0", "1e-200"};
  EXPECT_NO_THROW(parseView(z, 100, 100));
}

// Issue 14: the rounding check. The full set at 320x240: the pixel spacing
// 2.5/240 is ~9e13 ulps of |centre| = 0.5 (ulp 2^-53), and a 4-ulp move of
// c crosses a count boundary only for pixels within ~1e-15 of one: a tiny
// fraction. A 64x64 view of height 1e-13 at the Misiurewicz point c = i:
// spacing 1e-13/64 over ulp(1) = 2^-52 is ~7 (below the CLI's warning at
// 16), and the 4-ulp move is ~0.4 pixel: a count changes where a band edge
// lies within the move, at first order (P_h + P_v)·u/s with P_h, P_v the
// fractions of pixels whose right / lower neighbour has another count.
TEST(Escape, RoundingUncertaintyIsSmallWhenShallowAndLargeAtTheLimit) {
  const EscapeParams p = mandelbrot(1000);
  const View shallow{-0.5, 0.0, 1.25, 320, 240};
  const RoundingUncertainty a = roundingUncertainty(shallow, p, 1, 4, 64);
  EXPECT_EQ(a.sampled, 320 * 240 / 64);
  EXPECT_NEAR(a.spacingOverUlp, (2.5 / 240) / 0x1p-53, 1e-9 * a.spacingOverUlp);
  EXPECT_LT(a.fraction, 0.01);
  EXPECT_LT(a.hi, 0.02);
  EXPECT_LE(a.lo, a.fraction);
  EXPECT_GE(a.hi, a.fraction);

  const View deep{0.0, 1.0, 0.5e-13, 64, 64};
  const RoundingUncertainty b = roundingUncertainty(deep, p, 1, 4, 1);
  EXPECT_EQ(b.sampled, 64 * 64);
  EXPECT_NEAR(b.spacingOverUlp, (1e-13 / 64) / 0x1p-52, 1e-9);
  EXPECT_LT(b.spacingOverUlp, 16.0);
  EXPECT_GT(b.lo, a.hi);  // larger, beyond both intervals
  const EscapeImage img = renderEscape(deep, p);
  double differH = 0, differV = 0;
  for (std::int64_t y = 0; y + 1 < 64; ++y)
    for (std::int64_t x = 0; x + 1 < 64; ++x) {
      differH += img.count(x, y) != img.count(x + 1, y);
      differV += img.count(x, y) != img.count(x, y + 1);
    }
  // Half the pixels have |c| < 1 (ulp 2^-53): the mean move is 3·2^-52.
  const double moveOverSpacing = 3 * 0x1p-52 / (1e-13 / 64);
  const double predicted = (differH + differV) / (63.0 * 63.0) * moveOverSpacing;
  RecordProperty("shallow_changed", std::to_string(a.changed) + " of " + std::to_string(a.sampled));
  RecordProperty("deep_fraction", std::to_string(b.fraction) + " predicted " + std::to_string(predicted));
  EXPECT_GT(b.fraction, predicted / 3) << predicted;
  EXPECT_LT(b.fraction, predicted * 3) << predicted;
}

}  // namespace
}  // namespace proc::fractal
