#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "proc/core/grid_derivatives.hpp"

namespace proc {
namespace {

double length(const UnitVector& v) { return std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z); }

// Ordinary vectors: exactly the plain formula v / |v|.
TEST(GridDerivatives, UnitVectorIsThePlainFormulaInRange) {
  const double x = 0.3, y = -1.7, z = 2.9;
  const double inv = 1.0 / std::sqrt(x * x + y * y + z * z);
  const UnitVector n = unitVector(x, y, z);
  EXPECT_EQ(n.x, x * inv);
  EXPECT_EQ(n.y, y * inv);
  EXPECT_EQ(n.z, z * inv);
}

// Gradients whose squares overflow (|g| = 1e200), or are infinite, still
// give the unit normal they mean: nearly horizontal, never NaN.
TEST(GridDerivatives, UnitVectorSurvivesHugeAndInfiniteComponents) {
  const UnitVector steep = unitVector(-1e200, 1.0, 0.0);
  EXPECT_NEAR(length(steep), 1.0, 1e-15);
  EXPECT_EQ(steep.x, -1.0);
  EXPECT_NEAR(steep.y, 1e-200, 1e-214);  // 1/|g|, analytically
  const double inf = std::numeric_limits<double>::infinity();
  const UnitVector wall = unitVector(inf, 1.0, -inf);
  EXPECT_NEAR(wall.x, std::sqrt(0.5), 1e-15);
  EXPECT_EQ(wall.y, 0.0);
  EXPECT_NEAR(wall.z, -std::sqrt(0.5), 1e-15);
  const UnitVector tiny = unitVector(3e-300, 4e-300, 0.0);  // squares underflow to 0
  EXPECT_NEAR(tiny.x, 0.6, 1e-15);
  EXPECT_NEAR(tiny.y, 0.8, 1e-15);
  const UnitVector none = unitVector(0.0, 0.0, 0.0);
  EXPECT_EQ(none.z, 1.0);
  const UnitVector nan = unitVector(std::nan(""), 0.0, 0.0);
  EXPECT_EQ(nan.z, 1.0);
}

// A plane h = a·x + b·y has the exact gradient (a, b) in world units,
// one-sided at the clamped border.
TEST(GridDerivatives, CentralGradientIsExactForPlanes) {
  Grid<float> h(5, 4, 0.5);
  for (std::int64_t y = 0; y < 4; ++y)
    for (std::int64_t x = 0; x < 5; ++x) h(x, y) = float(0.25 * double(x) - 0.75 * double(y));
  for (std::int64_t y = 0; y < 4; ++y)
    for (std::int64_t x = 0; x < 5; ++x) {
      const HeightGradient g = centralGradient(h, x, y, 2.0, false);
      EXPECT_DOUBLE_EQ(g.dx, 0.25 * 2.0 / 0.5);
      EXPECT_DOUBLE_EQ(g.dy, -0.75 * 2.0 / 0.5);
    }
}

}  // namespace
}  // namespace proc
