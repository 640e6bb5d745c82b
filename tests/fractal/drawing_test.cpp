// Drawn geometric fractals: paths, raster, dimension check.
#include "proc/fractal/drawing.hpp"

#include <gtest/gtest.h>

#include <cmath>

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
  EXPECT_FALSE(checkDimension("dragon", 3, *drawGeometric("dragon", 3)));  // kMax = 1
}

}  // namespace
}  // namespace proc::fractal
