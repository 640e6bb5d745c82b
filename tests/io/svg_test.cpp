#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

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

// The points of the first points="…" after `from`, as (x, y) pairs.
std::vector<dvec2> pointsIn(const std::string& text, std::size_t from = 0) {
  const std::size_t at = text.find("points=\"", from) + 8;
  std::string pts = text.substr(at, text.find('"', at) - at);
  std::replace(pts.begin(), pts.end(), ',', ' ');
  std::istringstream in(pts);
  std::vector<dvec2> out;
  for (double x, y; in >> x >> y;) out.push_back({x, y});
  return out;
}

TEST(Svg, YIsFlippedAndDistancesKept) {
  test::TempDir dir;
  std::vector<io::SvgPath> paths(2);
  paths[0].points = {{0, 0}, {2, 0}, {2, 1}};
  paths[1].points = {{0, 0}, {1, 1}, {0, 1}};
  paths[1].filled = true;
  paths[1].color = vec3(1, 0, 0);
  io::SvgOptions o;
  o.margin = 0.1;
  io::writeSvg(dir / "a.svg", paths, o, {{"proc:seed", "7"}, {"note", "a \"quoted\" <value>"}});
  const std::string text = test::readText(dir / "a.svg");
  const std::vector<dvec2> p = pointsIn(text);
  ASSERT_EQ(p.size(), 3u);
  // Drawing units are kept; SVG's y grows downwards.
  EXPECT_NEAR(p[1].x - p[0].x, 2.0, 1e-6);
  EXPECT_NEAR(p[1].y - p[0].y, 0.0, 1e-6);
  EXPECT_NEAR(p[2].y - p[1].y, -1.0, 1e-6);
  // The filled path is a polygon with a fill and no stroke.
  const std::size_t poly = text.find("<polygon");
  ASSERT_NE(poly, std::string::npos);
  EXPECT_EQ(pointsIn(text, poly).size(), 3u);
  EXPECT_NE(text.find("fill=\"#ff0000\"", poly), std::string::npos);
  // Metadata as attributes, escaped.
  EXPECT_NE(text.find("proc_seed=\"7\""), std::string::npos);
  EXPECT_NE(text.find("a &quot;quoted&quot; &lt;value&gt;"), std::string::npos);
}

}  // namespace
}  // namespace proc::lsystem
