// Slow cases (ctest label "slow", outside CI): box-counting dimensions at the
// levels that take seconds (issue 14), against the similarity dimensions.
#include <gtest/gtest.h>

#include <cmath>

#include "proc/fractal/drawing.hpp"

namespace proc::fractal {
namespace {

TEST(SlowFractal, KochLevelNineAndCarpetLevelSixConvergeWithinTheirIntervals) {
  struct Case {
    const char* kind;
    int level;
    double exact;
  };
  const double log3 = std::log(3.0);
  for (const Case& k :
       {Case{"koch", 9, std::log(4.0) / log3}, Case{"carpet", 6, std::log(8.0) / log3},
        Case{"sierpinski", 10, log3 / std::log(2.0)}, Case{"snowflake", 7, std::log(4.0) / log3}}) {
    const auto c = checkDimension(k.kind, k.level, *drawGeometric(k.kind, k.level));
    ASSERT_TRUE(c) << k.kind;
    EXPECT_LE(std::abs(c->boxCounting - k.exact), c->confidence)
        << k.kind << " " << k.level << ": " << c->boxCounting << " ± " << c->confidence;
    EXPECT_LT(c->confidence, 0.02) << k.kind;
  }
}

}  // namespace
}  // namespace proc::fractal
