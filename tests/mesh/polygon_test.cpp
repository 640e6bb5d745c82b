#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "../test_util.hpp"
#include "proc/lsystem/plant.hpp"
#include "proc/mesh/polygon.hpp"

namespace proc::lsystem {
namespace {

// Moved from tests/lsystem/turtle_test.cpp (they use the turtle's leaves).
using test::draw;
using test::grammarPath;

double area(const std::vector<dvec3>& v, const std::vector<std::uint32_t>& tris) {
  double a = 0;
  for (std::size_t t = 0; t < tris.size(); t += 3)
    a += 0.5 * glm::length(glm::cross(v[tris[t + 1]] - v[tris[t]], v[tris[t + 2]] - v[tris[t]]));
  return a;
}

TEST(Polygons, EarClippingCoversTheShoelaceArea) {
  // An L shape (concave), tilted out of every coordinate plane.
  std::vector<dvec2> flat = {{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 3}, {0, 3}};
  const dvec3 e1 = glm::normalize(dvec3(1, 1, 0)),
              e2 = glm::normalize(dvec3(-1, 1, 1) - glm::dot(dvec3(-1, 1, 1), e1) * e1);
  std::vector<dvec3> v;
  for (const dvec2& p : flat) v.push_back(dvec3(5, -2, 7) + p.x * e1 + p.y * e2);
  const auto tris = triangulatePolygon(v);
  EXPECT_EQ(tris.size(), 3u * 4);
  EXPECT_NEAR(area(v, tris), 5.0, 1e-12);
  // Counter-clockwise about the polygon's own orientation (e1 × e2).
  for (std::size_t t = 0; t < tris.size(); t += 3)
    EXPECT_GT(
        glm::dot(glm::cross(v[tris[t + 1]] - v[tris[t]], v[tris[t + 2]] - v[tris[t]]), glm::cross(e1, e2)),
        0);
  // Collinear runs give no slivers; a collinear polygon gives nothing.
  const std::vector<dvec3> square = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}, {0, 1, 0}};
  const auto sq = triangulatePolygon(square);
  EXPECT_NEAR(area(square, sq), 4.0, 1e-12);
  for (std::size_t t = 0; t < sq.size(); t += 3) EXPECT_GT(area(square, {sq[t], sq[t + 1], sq[t + 2]}), 1e-9);
  EXPECT_TRUE(triangulatePolygon({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}}).empty());
  EXPECT_TRUE(triangulatePolygon({{0, 0, 0}, {1, 1, 1}}).empty());
}

TEST(Polygons, LeavesOfFigure125BecomeTriangles) {
  const Grammar g = loadGrammar(grammarPath("abop-1.25"));
  const TurtleResult t = draw(g, 4);
  ASSERT_GT(t.polygons.size(), 0u);
  const PlantMesh p = plantMesh(t, TurtleSettings::from(g), {});
  // Each leaf {-f+f+f-|-f+f+f} is a hexagon: 4 triangles.
  EXPECT_EQ(p.polygonTriangles, std::int64_t(4 * t.polygons.size()));
}

}  // namespace
}  // namespace proc::lsystem

namespace proc::mesh {
namespace {

constexpr double kPi = 3.141592653589793;

// ---- a second implementation of what the triangulation must satisfy --------

// Newell's normal (twice the vector area) of a closed polygon.
dvec3 newell(const std::vector<dvec3>& v) {
  dvec3 n(0);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const dvec3 a = v[i], b = v[(i + 1) % v.size()];
    n += dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
  }
  return n;
}

// Shoelace area of a planar outline.
double shoelace(const std::vector<dvec2>& p) {
  double a2 = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const dvec2 a = p[i], b = p[(i + 1) % p.size()];
    a2 += a.x * b.y - b.x * a.y;
  }
  return 0.5 * a2;
}

double cross2(dvec2 a, dvec2 b) { return a.x * b.y - a.y * b.x; }

// Even-odd point in polygon.
bool inside(const std::vector<dvec2>& poly, dvec2 q) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const dvec2 a = poly[i], b = poly[j];
    if ((a.y > q.y) != (b.y > q.y) && q.x < (b.x - a.x) * (q.y - a.y) / (b.y - a.y) + a.x) in = !in;
  }
  return in;
}

// Segments ab and cd cross at a point inside both (not at an end point).
bool properlyCross(dvec2 a, dvec2 b, dvec2 c, dvec2 d) {
  const double d1 = cross2(b - a, c - a), d2 = cross2(b - a, d - a), d3 = cross2(d - c, a - c),
               d4 = cross2(d - c, b - c);
  const double eps = 1e-12;
  return ((d1 > eps && d2 < -eps) || (d1 < -eps && d2 > eps)) &&
         ((d3 > eps && d4 < -eps) || (d3 < -eps && d4 > eps));
}

// Places a 2D outline in a tilted plane through `at`.
std::vector<dvec3> tilted(const std::vector<dvec2>& flat, dvec3 at = dvec3(5, -2, 7)) {
  const dvec3 e1 = glm::normalize(dvec3(1, 2, -0.5));
  const dvec3 e2 = glm::normalize(glm::cross(dvec3(0.3, -1, 2), e1));
  std::vector<dvec3> v;
  for (const dvec2& p : flat) v.push_back(at + p.x * e1 + p.y * e2);
  return v;
}

double triangleArea(dvec3 a, dvec3 b, dvec3 c) { return 0.5 * glm::length(glm::cross(b - a, c - a)); }

// Checks the contract on a simple polygon given in 2D: triangles inside the
// polygon, counter-clockwise about the Newell normal, areas summing to the
// shoelace area, none degenerate. Returns the triangle count.
std::size_t checkTriangulation(const std::vector<dvec2>& flat) {
  const std::vector<dvec3> v = tilted(flat);
  const std::vector<std::uint32_t> tris = triangulatePolygon(v);
  EXPECT_EQ(tris.size() % 3, 0u);
  const dvec3 n = newell(v);
  double sum = 0;
  for (std::size_t t = 0; t + 2 < tris.size(); t += 3) {
    for (int k = 0; k < 3; ++k) EXPECT_LT(tris[t + std::size_t(k)], v.size());
    const dvec3 a = v[tris[t]], b = v[tris[t + 1]], c = v[tris[t + 2]];
    EXPECT_GT(glm::dot(glm::cross(b - a, c - a), n), 0.0) << "triangle " << t / 3 << " is clockwise";
    EXPECT_GT(triangleArea(a, b, c), 1e-9) << "sliver " << t / 3;
    sum += triangleArea(a, b, c);
    // Inside: the centroid is in the polygon and no edge crosses an outline edge.
    const dvec2 p = flat[tris[t]], q = flat[tris[t + 1]], r = flat[tris[t + 2]];
    EXPECT_TRUE(inside(flat, (p + q + r) / 3.0)) << "triangle " << t / 3 << " outside";
    for (std::size_t i = 0; i < flat.size(); ++i) {
      const dvec2 c0 = flat[i], c1 = flat[(i + 1) % flat.size()];
      for (auto [e0, e1] : {std::pair{p, q}, std::pair{q, r}, std::pair{r, p}})
        EXPECT_FALSE(properlyCross(e0, e1, c0, c1)) << "triangle " << t / 3 << " crosses outline edge " << i;
    }
  }
  EXPECT_NEAR(sum, std::fabs(shoelace(flat)), 1e-9 * std::max(1.0, std::fabs(shoelace(flat))));
  return tris.size() / 3;
}

TEST(Polygon, ConvexPolygonsGiveNMinusTwoTriangles) {
  for (int n = 3; n <= 40; ++n) {
    std::vector<dvec2> p;
    for (int i = 0; i < n; ++i)
      p.push_back(2.0 * dvec2(std::cos(2 * kPi * i / n), std::sin(2 * kPi * i / n)));
    EXPECT_EQ(checkTriangulation(p), std::size_t(n - 2)) << n;
    // The regular n-gon of circumradius R has area n R² sin(2π/n) / 2.
    EXPECT_NEAR(shoelace(p), n * 4.0 * std::sin(2 * kPi / n) / 2, 1e-12);
  }
}

TEST(Polygon, ConcavePolygonsGiveNMinusTwoTrianglesInside) {
  // A five-pointed star (10 vertices, 5 reflex).
  std::vector<dvec2> star;
  for (int i = 0; i < 10; ++i) {
    const double r = i % 2 ? 0.4 : 1.0, a = kPi / 2 + kPi * i / 5;
    star.push_back(r * dvec2(std::cos(a), std::sin(a)));
  }
  EXPECT_EQ(checkTriangulation(star), 8u);
  // A comb: teeth 1 wide, 3 tall, gaps 1 wide (many reflex vertices).
  std::vector<dvec2> comb = {{0, 0}, {9, 0}};
  for (int k = 4; k >= 0; --k) {
    const double x = 2.0 * k;
    comb.push_back({x + 1, 4});
    comb.push_back({x, 4});
    if (k > 0) comb.push_back({x, 1}), comb.push_back({x - 1, 1});
  }
  ASSERT_NEAR(shoelace(comb), 9 * 1 + 5 * 3, 1e-12);  // base strip + five teeth
  EXPECT_EQ(checkTriangulation(comb), comb.size() - 2);
  // A spiral-ish "C" with a narrow mouth.
  std::vector<dvec2> c = {{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 3}, {4, 3}, {4, 4}, {0, 4}};
  EXPECT_EQ(checkTriangulation(c), 6u);
}

TEST(Polygon, ClockwiseInputIsCounterClockwiseAboutItsOwnNormal) {
  std::vector<dvec2> l = {{0, 0}, {0, 3}, {1, 3}, {1, 1}, {3, 1}, {3, 0}};  // the L, clockwise
  ASSERT_LT(shoelace(l), 0);
  EXPECT_EQ(checkTriangulation(l), 4u);
}

TEST(Polygon, CollinearAndRepeatedVerticesAddNoTriangles) {
  // A square with a collinear vertex in the middle of every side and one
  // vertex repeated: same area, no slivers, fewer than n − 2 triangles.
  const std::vector<dvec2> p = {{0, 0}, {1, 0}, {2, 0}, {2, 1}, {2, 2}, {2, 2}, {1, 2}, {0, 2}, {0, 1}};
  const std::size_t t = checkTriangulation(p);
  EXPECT_GE(t, 2u);
  EXPECT_LT(t, p.size() - 2);
  // Degenerate outlines give nothing.
  EXPECT_TRUE(triangulatePolygon({}).empty());
  EXPECT_TRUE(triangulatePolygon({{1, 2, 3}, {1, 2, 3}, {1, 2, 3}, {1, 2, 3}}).empty());
  EXPECT_TRUE(triangulatePolygon({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 0, 0}}).empty());
}

// ---- extrusion ----------------------------------------------------------------

// Signed volume by the divergence theorem: positive when faces point out.
double signedVolume(const TriMesh& m) {
  double v = 0;
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    const dvec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]],
                c = m.positions[m.indices[3 * t + 2]];
    v += glm::dot(a, glm::cross(b, c)) / 6;
  }
  return v;
}

void checkPrism(const std::vector<dvec2>& outline, double height) {
  const TriMesh m = extrudePolygon(outline, height);
  EXPECT_NO_THROW(validateMesh(m));
  const test::EdgeCounts e = test::edgesOf(m);
  EXPECT_EQ(e.boundary, 0u) << "not watertight";
  EXPECT_EQ(e.overShared, 0u);
  EXPECT_NEAR(signedVolume(m), std::fabs(shoelace(outline)) * height,
              1e-5 * std::fabs(shoelace(outline)) * height);
  // Caps at Y = 0 and Y = height; the outline in XZ with z = −y.
  for (const vec3& p : m.positions) {
    EXPECT_TRUE(p.y == 0.0f || p.y == float(height)) << p.y;
    bool onOutline = false;
    for (const dvec2& q : outline) onOutline = onOutline || (p.x == float(q.x) && p.z == float(-q.y));
    EXPECT_TRUE(onOutline) << p.x << " " << p.z;
  }
}

TEST(Polygon, ExtrusionIsAWatertightPrismOfAreaTimesHeight) {
  std::vector<dvec2> hexagon;
  for (int i = 0; i < 6; ++i) hexagon.push_back({std::cos(kPi * i / 3), std::sin(kPi * i / 3)});
  checkPrism(hexagon, 2.5);
  // 6-gon: 2 caps of 4 triangles, 6 walls of 2.
  EXPECT_EQ(extrudePolygon(hexagon, 2.5).triangleCount(), 2u * 4 + 2u * 6);
  const std::vector<dvec2> l = {{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 3}, {0, 3}};
  checkPrism(l, 0.5);
  checkPrism(std::vector<dvec2>(l.rbegin(), l.rend()), 0.5);  // clockwise: still outward
  std::vector<dvec2> star;
  for (int i = 0; i < 10; ++i) {
    const double r = i % 2 ? 0.4 : 1.0, a = kPi * i / 5;
    star.push_back(r * dvec2(std::cos(a), std::sin(a)));
  }
  checkPrism(star, 1.0);
}

TEST(Polygon, ExtrusionWithCollinearOutlinePointsIsWatertight) {
  // A square with a point in the middle of one side: the header promises a
  // watertight prism for any closed outline.
  checkPrism({{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}}, 1.0);
}

TEST(Polygon, ExtrusionOfTooFewPointsOrNoHeightIsEmpty) {
  const std::vector<dvec2> tri = {{0, 0}, {1, 0}, {0, 1}};
  EXPECT_EQ(extrudePolygon(tri, 0.0).triangleCount(), 0u);
  EXPECT_EQ(extrudePolygon(tri, -1.0).triangleCount(), 0u);
  EXPECT_EQ(extrudePolygon({{0, 0}, {1, 0}}, 1.0).triangleCount(), 0u);
  EXPECT_EQ(extrudePolygon(tri, 1.0).triangleCount(), 2u + 2u * 3);
}

}  // namespace
}  // namespace proc::mesh
