#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "proc/core/format.hpp"

namespace proc {
namespace {

TEST(Format, ShortestRoundTrips) {
  for (double v : {0.1, 1.0 / 3.0, 1e300, -2.5e-310, 123456789.125})
    EXPECT_EQ(std::strtod(shortest(v).c_str(), nullptr), v);
  EXPECT_EQ(shortest(0.1), "0.1");
  EXPECT_EQ(shortest(std::nan("")), "nan");
  EXPECT_EQ(formatBytes(3 << 20), "3.00 MiB");
}

}  // namespace
}  // namespace proc
