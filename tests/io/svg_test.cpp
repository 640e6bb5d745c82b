#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "../test_util.hpp"
#include "proc/core/error.hpp"
#include "proc/io/svg.hpp"

namespace proc::lsystem {
namespace {

TEST(Svg, WritesEveryPointAndNothingOnError) {
  test::TempDir dir;
  std::vector<io::SvgPath> paths(1);
  paths[0].points = {{0, 0}, {1, 0}, {1, 1}};
  io::writeSvg(dir / "a.svg", paths);
  const std::string text = test::readText(dir / "a.svg");
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_NE(text.find("points=\""), std::string::npos);
  // Three points, y flipped: (0,0) is at the bottom.
  const std::size_t at = text.find("points=\"") + 8;
  const std::string pts = text.substr(at, text.find('"', at) - at);
  EXPECT_EQ(std::count(pts.begin(), pts.end(), ','), 3);
  paths[0].points.push_back({std::nan(""), 0});
  EXPECT_THROW(io::writeSvg(dir / "b.svg", paths), Error);
  EXPECT_EQ(dir.listing(), "a.svg ");
}

}  // namespace
}  // namespace proc::lsystem
