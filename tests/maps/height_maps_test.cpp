#include "proc/maps/height_maps.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace proc::maps {
namespace {

// h = a·x + b·y in world units (x along columns, y along rows). The exact
// normal is normalize(−a, ±b, 1): OpenGL's tangent y points up the image
// (−row), so n_y = +b there and −b for DirectX.
TEST(NormalMap, PlaneIsExactEverywhereIncludingBorders) {
  const double s = 0.5, a = 0.3, b = -1.7;
  Grid<float> h(33, 17, s);
  for (std::int64_t y = 0; y < h.height(); ++y)
    for (std::int64_t x = 0; x < h.width(); ++x) h(x, y) = float(a * x * s + b * y * s);
  for (auto convention : {NormalConvention::kOpenGL, NormalConvention::kDirectX}) {
    NormalMapOptions o;
    o.convention = convention;
    const Grid<vec3> n = normalMap(h, o);
    const double sign = convention == NormalConvention::kOpenGL ? 1 : -1;
    const double len = std::sqrt(a * a + b * b + 1);
    for (std::int64_t y = 0; y < h.height(); ++y)
      for (std::int64_t x = 0; x < h.width(); ++x) {
        ASSERT_NEAR(n(x, y).x, -a / len, 2e-6);
        ASSERT_NEAR(n(x, y).y, sign * b / len, 2e-6);
        ASSERT_NEAR(n(x, y).z, 1 / len, 2e-6);
      }
  }
}

// h = c·(x² + y²): central differences are exact for quadratics, so interior
// normals equal the analytic normalize(−2cx, 2cy, 1) (OpenGL).
TEST(NormalMap, ParaboloidInteriorMatchesAnalyticNormals) {
  const double s = 2.0, c = 0.01, k = 3.0;  // heightScale k
  Grid<float> h(41, 41, s);
  for (std::int64_t y = 0; y < 41; ++y)
    for (std::int64_t x = 0; x < 41; ++x) {
      const double wx = (x - 20) * s, wy = (y - 20) * s;
      h(x, y) = float(c * (wx * wx + wy * wy));
    }
  NormalMapOptions o;
  o.heightScale = k;
  const Grid<vec3> n = normalMap(h, o);
  for (std::int64_t y = 1; y < 40; ++y)
    for (std::int64_t x = 1; x < 40; ++x) {
      const double hx = 2 * k * c * (x - 20) * s, hy = 2 * k * c * (y - 20) * s;
      const double len = std::sqrt(hx * hx + hy * hy + 1);
      ASSERT_NEAR(n(x, y).x, -hx / len, 1e-5);
      ASSERT_NEAR(n(x, y).y, hy / len, 1e-5);
      ASSERT_NEAR(n(x, y).z, 1 / len, 1e-5);
    }
}

TEST(NormalMap, FlatGivesExactlyUp) {
  const Grid<float> h(16, 16, 7.0f, 1.0);
  const Grid<vec3> n = normalMap(h);
  for (std::int64_t i = 0; i < n.size(); ++i) ASSERT_EQ(n.data()[i], vec3(0, 0, 1));
  const auto rgb = encodeNormals(n);
  EXPECT_EQ(rgb[0], 0.5f);
  EXPECT_EQ(rgb[1], 0.5f);
  EXPECT_EQ(rgb[2], 1.0f);
}

TEST(NormalMap, WrapBorderUsesTheOppositeEdge) {
  // A periodic function: with wrap the border derivative is the central
  // difference across the seam, (h(1) − h(n−1)) / 2.
  const std::int64_t n = 64;
  Grid<float> h(n, 4, 1.0);
  for (std::int64_t y = 0; y < 4; ++y)
    for (std::int64_t x = 0; x < n; ++x) h(x, y) = float(std::sin(2 * M_PI * x / n + 0.7));
  NormalMapOptions o;
  o.border = Border::kWrap;
  const Grid<vec3> wrapped = normalMap(h, o);
  const Grid<vec3> clamped = normalMap(h);
  const double seam = (double(h(1, 1)) - double(h(n - 1, 1))) / 2;
  EXPECT_NEAR(wrapped(0, 1).x, -seam / std::sqrt(seam * seam + 1), 1e-6);
  const double oneSided = double(h(1, 1)) - double(h(0, 1));
  EXPECT_NEAR(clamped(0, 1).x, -oneSided / std::sqrt(oneSided * oneSided + 1), 1e-6);
  EXPECT_EQ(wrapped(5, 1).x, clamped(5, 1).x);  // interior: identical
}

TEST(Maps, SlopeOfA45DegreePlane) {
  Grid<float> h(8, 8, 1.0);
  for (std::int64_t y = 0; y < 8; ++y)
    for (std::int64_t x = 0; x < 8; ++x) h(x, y) = float(x);
  const Grid<float> slope = slopeMap(h);
  for (std::int64_t i = 0; i < slope.size(); ++i) ASSERT_NEAR(slope.data()[i], 45.0f, 1e-4);
}

// Mean curvature of the sphere cap z = sqrt(R² − r²) is −1/R (convex, concave
// down) in the convention H = div(∇h / sqrt(1 + |∇h|²)) / 2.
TEST(Maps, CurvatureOfASphereCap) {
  const double radius = 100.0, s = 0.5;
  Grid<float> h(41, 41, s);
  for (std::int64_t y = 0; y < 41; ++y)
    for (std::int64_t x = 0; x < 41; ++x) {
      const double wx = (x - 20) * s, wy = (y - 20) * s;
      h(x, y) = float(std::sqrt(radius * radius - wx * wx - wy * wy) - 90.0);
    }
  const Grid<float> k = curvatureMap(h);
  EXPECT_NEAR(k(20, 20), -1.0 / radius, 2e-4);
  EXPECT_NEAR(k(30, 12), -1.0 / radius, 2e-4);
  const Grid<float> flat = curvatureMap(Grid<float>(9, 9, 1.0f, 1.0));
  for (std::int64_t i = 0; i < flat.size(); ++i) ASSERT_EQ(flat.data()[i], 0.0f);
}

TEST(Maps, NormalizeHeight) {
  Grid<float> h(3, 1, 1.0);
  h(0, 0) = -1, h(1, 0) = 1, h(2, 0) = 5;
  const auto [lo, hi] = heightRange(h);
  EXPECT_EQ(lo, -1.0f);
  EXPECT_EQ(hi, 5.0f);
  const Grid<float> n = normalizeHeight(h, -1, 3);
  EXPECT_EQ(n(0, 0), 0.0f);
  EXPECT_EQ(n(1, 0), 0.5f);
  EXPECT_EQ(n(2, 0), 1.0f);  // clamped
  EXPECT_EQ(normalizeHeight(h, 2, 2)(0, 0), 0.5f);
}

}  // namespace
}  // namespace proc::maps

namespace proc::maps {
namespace {

TEST(HeightRange, RangeAndSamplesOutsideIt) {
  Grid<float> g(300, 301, 1.0);  // more than one parallel chunk
  std::int64_t outside = 0;
  for (std::int64_t i = 0; i < g.size(); ++i) {
    g.data()[i] = float(i % 97) - 40.0f;  // −40 … 56
    outside += g.data()[i] < -10.0f || g.data()[i] > 20.0f;
  }
  EXPECT_EQ(heightRange(g), (std::pair<float, float>(-40.0f, 56.0f)));
  EXPECT_EQ(countOutside(g, -10.0f, 20.0f), outside);
  EXPECT_EQ(countOutside(g, -40.0f, 56.0f), 0);  // the range itself clips nothing
  EXPECT_EQ(countOutside(g, 100.0f, 200.0f), g.size());
}

}  // namespace
}  // namespace proc::maps
