#include <gtest/gtest.h>

#include "proc/core/error.hpp"
#include "proc/core/grid.hpp"

namespace proc {
namespace {

TEST(Grid, RowMajorLayoutAndWindows) {
  Grid<int> g(4, 3, 0, 2.5);
  for (std::int64_t y = 0; y < 3; ++y)
    for (std::int64_t x = 0; x < 4; ++x) g(x, y) = int(10 * y + x);
  EXPECT_EQ(g.data()[2 * 4 + 1], 21);
  EXPECT_EQ(g.cellSpacing(), 2.5);
  auto w = g.window(1, 1, 2, 2);
  EXPECT_EQ(w(0, 0), 11);
  EXPECT_EQ(w(1, 1), 22);
  EXPECT_EQ(w.stride(), 4);
  const Grid<int> c = crop(g, 1, 1, 3, 2);
  EXPECT_EQ(c.width(), 3);
  EXPECT_EQ(c(2, 1), 23);
  EXPECT_EQ(c.origin(), dvec2(2.5, 2.5));
  EXPECT_EQ(g.clamped(-5, 99), 20);
  EXPECT_THROW(Grid<int>(-1, 3), Error);
}

TEST(Grid, CopyIsDeep) {
  Grid<float> a(2, 2, 1.0f, 1.0);
  Grid<float> b = a;
  b(0, 0) = 5.0f;
  EXPECT_EQ(a(0, 0), 1.0f);
}

}  // namespace
}  // namespace proc
