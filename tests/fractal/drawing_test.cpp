// Drawn geometric fractals: paths, raster, dimension check.
#include "proc/fractal/drawing.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "proc/core/error.hpp"
#include "proc/fractal/geometric.hpp"

namespace proc::fractal {
namespace {

TEST(Drawing, PathsFollowTheConstructions) {
  const Drawing koch = *drawGeometric("koch", 3);
  ASSERT_EQ(koch.paths.size(), 1u);
  EXPECT_FALSE(koch.paths[0].filled);
  EXPECT_EQ(koch.paths[0].points.size(), kochCurve(3).size());
  const Drawing tri = *drawGeometric("sierpinski", 3);
  EXPECT_EQ(tri.paths.size(), 27u);  // 3^level triangles
  EXPECT_TRUE(tri.paths[0].filled);
  EXPECT_EQ(tri.points.size(), 27u * 3);
  const Drawing carpet = *drawGeometric("carpet", 2);
  EXPECT_EQ(carpet.paths.size(), 64u);  // 8^level squares
  EXPECT_EQ(carpet.paths[0].points.size(), 4u);
  EXPECT_FALSE(drawGeometric("menger", 2));
}

TEST(Drawing, RasterOfOneTriangleCoversItsInterior) {
  Drawing d;
  DrawnPath p;
  p.filled = true;
  p.points = {{0, 0}, {1, 0}, {0, 1}};  // counter-clockwise
  d.paths.push_back(p);
  d.points = p.points;
  const Grid<float> img = rasterise(d, 100, 100);
  // Scale 96 px per unit, centred: the triangle spans pixels 2 … 97.
  EXPECT_EQ(img(20, 80), 0.0f);  // near the right-angle corner (x small, y down)
  EXPECT_EQ(img(80, 20), 1.0f);  // beyond the hypotenuse
  EXPECT_EQ(img(0, 0), 1.0f);
  double ink = 0;
  for (std::int64_t i = 0; i < img.size(); ++i) ink += 1.0 - img.data()[i];
  EXPECT_NEAR(ink / (96.0 * 96.0 / 2), 1.0, 0.05);  // half the 96² square
}

TEST(Drawing, RasterOfALineIsConnected) {
  Drawing d;
  DrawnPath p;
  p.points = {{0, 0}, {1, 0.0}};
  d.paths.push_back(p);
  d.points = {{0, -0.5}, {1, 0.5}};
  const Grid<float> img = rasterise(d, 50, 50);
  int ink = 0;
  for (std::int64_t x = 0; x < 50; ++x) ink += img(x, 25) == 0.0f;
  EXPECT_EQ(ink, 49);  // x = floor(25 ± 24): pixels 1 … 49, no gaps
}

TEST(Drawing, DimensionCheckNamesTheSimilarityDimension) {
  const auto tri = checkDimension("sierpinski", 8, *drawGeometric("sierpinski", 8));
  ASSERT_TRUE(tri);
  EXPECT_DOUBLE_EQ(tri->similarity, std::log(3.0) / std::log(2.0));
  EXPECT_NEAR(tri->boxCounting, tri->similarity, 0.1);
  const auto koch = checkDimension("koch", 5, *drawGeometric("koch", 5));
  ASSERT_TRUE(koch);
  EXPECT_DOUBLE_EQ(koch->similarity, std::log(4.0) / std::log(3.0));
  EXPECT_FALSE(checkDimension("dragon", 3, *drawGeometric("dragon", 3)));  // no factor 2 fits
  EXPECT_FALSE(checkDimension("koch", 2, *drawGeometric("koch", 2)));
}

// The fit covers only the scales the level resolves: whole factors of the
// construction's ratio, the smallest box at least 3 segment lengths.
TEST(Drawing, DimensionFitRangeFollowsTheLevel) {
  for (int level = 4; level <= 7; ++level) {
    const auto c = checkDimension("koch", level, *drawGeometric("koch", level));
    ASSERT_TRUE(c) << level;
    EXPECT_NEAR(c->finestDetail, std::pow(3.0, -level), 1e-12);
    EXPECT_GE(c->boxMin, 3 * c->finestDetail * (1 - 1e-9));
    EXPECT_LT(c->boxMin, 9 * c->finestDetail);  // and no more than a factor 3 above that
    EXPECT_NEAR(c->boxMax, 0.25, 1e-12);        // a quarter of the unit extent
    EXPECT_NEAR(c->boxMax / c->boxMin, std::pow(3.0, c->periods), 1e-6 * c->boxMax / c->boxMin);
    EXPECT_EQ(c->scales, 8 * c->periods + 1);
    EXPECT_EQ(c->periods, level - 3);  // 3^periods ≤ 0.25 / (3 · 3^−level)
  }
}

// Issue 14: the estimate drifted with the level (Koch 1.266 at level 5, 1.196
// at 8; the carpet 1.835). Each level's estimate now lies within its own 95 %
// interval of the similarity dimension, and the interval is narrow.
TEST(Drawing, KochCurveConvergesToItsSimilarityDimensionAtEveryLevel) {
  const double exact = std::log(4.0) / std::log(3.0);
  for (int level = 5; level <= 8; ++level) {  // level 9: SlowFractal
    const auto c = checkDimension("koch", level, *drawGeometric("koch", level));
    ASSERT_TRUE(c) << level;
    EXPECT_LE(std::abs(c->boxCounting - exact), c->confidence) << "level " << level << ": " << c->boxCounting;
    EXPECT_LT(c->confidence, 0.05) << level;
    EXPECT_GT(c->confidence, 0.0) << level;
  }
}

TEST(Drawing, SnowflakeCarpetTriangleAndDustConvergeToTheirSimilarityDimensions) {
  struct Case {
    const char* kind;
    int level;
    double exact;
  };
  const double log2 = std::log(2.0), log3 = std::log(3.0);
  // (The carpet at level 4 spans one factor 3 only and reads 1.83 ± 0.03:
  // a fit over one period cannot tell a·s^−D from the s^−1 term.)
  for (const Case& k : {Case{"snowflake", 6, std::log(4.0) / log3}, Case{"carpet", 5, std::log(8.0) / log3},
                        Case{"sierpinski", 8, log3 / log2}, Case{"cantor", 6, std::log(4.0) / log3}}) {
    const auto c = checkDimension(k.kind, k.level, *drawGeometric(k.kind, k.level));
    ASSERT_TRUE(c) << k.kind << " " << k.level;
    EXPECT_DOUBLE_EQ(c->similarity, k.exact);
    EXPECT_LE(std::abs(c->boxCounting - k.exact), c->confidence)
        << k.kind << " " << k.level << ": " << c->boxCounting << " ± " << c->confidence;
    EXPECT_LT(c->confidence, 0.05) << k.kind << " " << k.level;
  }
}

}  // namespace
}  // namespace proc::fractal

// Box counting on exact geometry: sets whose dimension is known exactly.
namespace proc::fractal {
namespace {

TEST(ExactBoxCounting, ASegmentIsOneAndASquareIsTwo) {
  mesh::Path2D line;
  line.points = {{0, 0}, {1, 0.37}};
  const BoxCount l = boxCountingDimension({line}, 1e-4, 1e-1, 13, 4);
  EXPECT_NEAR(l.dimension, 1.0, 0.01);
  EXPECT_LE(std::abs(l.dimension - 1.0), l.confidence + 1e-3);
  mesh::Path2D square;
  square.filled = true;
  square.points = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const BoxCount q = boxCountingDimension({square}, 1e-3, 1e-1, 9, 4);
  EXPECT_NEAR(q.dimension, 2.0, 0.01);
  // A box counts when the closed set meets it: a unit square in boxes of 1/4
  // shifted off the grid meets 5 × 5 of them, never fewer.
  const BoxCount exact = boxCountingDimension({square}, 0.125, 0.25, 3, 8);
  EXPECT_EQ(exact.counts.front().first, 0.25);
  EXPECT_EQ(exact.counts.front().second, 25);
  EXPECT_EQ(exact.counts.back().second, 81);  // 1/8: 9 × 9
}

TEST(ExactBoxCounting, ATiltedTriangleMeetsOnlyTheBoxesItCrosses) {
  // A thin triangle along the diagonal: its boxes are those of the diagonal
  // band, about 2–3 per column, far fewer than its bounding box's.
  mesh::Path2D t;
  t.filled = true;
  t.points = {{0, 0}, {1, 0.999}, {0.999, 1}};
  const BoxCount b = boxCountingDimension({t}, 0.01, 0.02, 3, 1);
  EXPECT_GE(b.counts.back().second, 100);
  EXPECT_LE(b.counts.back().second, 300);
}

TEST(ExactBoxCounting, BadArgumentsAreErrors) {
  mesh::Path2D line;
  line.points = {{0, 0}, {1, 0}};
  EXPECT_THROW(boxCountingDimension({line}, 0.1, 0.01, 5, 4), Error);
  EXPECT_THROW(boxCountingDimension({line}, 0.01, 0.1, 2, 4), Error);
  EXPECT_THROW(boxCountingDimension({line}, 1e-12, 0.1, 5, 4), Error);  // 10^12 boxes across
  EXPECT_THROW(boxCountingDimension(std::vector<mesh::Path2D>{}, 0.01, 0.1, 5, 4), Error);
  EXPECT_NEAR(studentT975(1), 12.706, 1e-3);
  EXPECT_NEAR(studentT975(10), 2.228, 1e-3);
  EXPECT_NEAR(studentT975(40), 2.021, 1e-3);
  EXPECT_NEAR(studentT975(1000), 1.962, 1e-3);
}

}  // namespace
}  // namespace proc::fractal
