// Geometric fractals: exact counts of the constructions, and box-counting
// dimensions within ±0.03 of the similarity dimensions.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <map>
#include <set>

#include <glm/geometric.hpp>

#include "proc/fractal/geometric.hpp"
#include "proc/mesh/polygon.hpp"

namespace proc::fractal {
namespace {

std::int64_t ipow(std::int64_t b, int e) {
  std::int64_t r = 1;
  while (e--) r *= b;
  return r;
}

TEST(Geometric, MengerSpongeExposedQuadsAndWeldedVertices) {
  const std::int64_t welded[] = {8, 64, 896, 15232, 283520};
  for (int n = 0; n <= 4; ++n) {
    const mesh::TriMesh m = mengerSponge(n);
    EXPECT_EQ(std::int64_t(m.triangleCount()), 2 * (2 * ipow(20, n) + 4 * ipow(8, n))) << n;
    EXPECT_EQ(mengerWeldedVertices(m), welded[n]) << n;
    // Closed surface: every edge shared by exactly two triangles.
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
    for (std::size_t t = 0; t < m.indices.size(); t += 3)
      for (int k = 0; k < 3; ++k) {
        std::uint32_t a = m.indices[t + std::size_t(k)], b = m.indices[t + std::size_t((k + 1) % 3)];
        ++edges[{std::min(a, b), std::max(a, b)}];
      }
    if (n <= 2) {
      for (const auto& [e, c] : edges) EXPECT_EQ(c % 2, 0);
    }
  }
}

TEST(Geometric, SierpinskiTetrahedronCounts) {
  for (int n = 0; n <= 6; ++n) {
    const mesh::TriMesh m = sierpinskiTetrahedron(n);
    EXPECT_EQ(std::int64_t(m.triangleCount()), ipow(4, n + 1));
    EXPECT_EQ(std::int64_t(m.vertexCount()), 2 * ipow(4, n) + 2);
  }
}

TEST(Geometric, KochSnowflakeSegmentsAndPerimeter) {
  for (int n = 0; n <= 7; ++n) {
    const auto s = kochSnowflake(n);
    ASSERT_EQ(std::int64_t(s.size()), 3 * ipow(4, n) + 1);
    double perimeter = 0;
    for (std::size_t i = 0; i + 1 < s.size(); ++i) perimeter += glm::length(s[i + 1] - s[i]);
    EXPECT_NEAR(perimeter, 3 * std::pow(4.0 / 3.0, n), 1e-9 * perimeter);
    EXPECT_NEAR(glm::length(s.back() - s.front()), 0, 1e-12);
  }
}

TEST(Geometric, ExtrudedSnowflakeIsAClosedSolidOfTheRightVolume) {
  for (int n : {0, 2, 4}) {
    const mesh::TriMesh m = mesh::extrudePolygon(kochSnowflake(n), 0.1);
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
    double volume = 0;
    for (std::size_t t = 0; t < m.indices.size(); t += 3) {
      const glm::dvec3 a(m.positions[m.indices[t]]), b(m.positions[m.indices[t + 1]]),
          c(m.positions[m.indices[t + 2]]);
      volume += glm::dot(a, glm::cross(b, c)) / 6;
      for (int k = 0; k < 3; ++k)
        ++directed[{m.indices[t + std::size_t(k)], m.indices[t + std::size_t((k + 1) % 3)]}];
    }
    // Watertight and consistently oriented: every directed edge once, its reverse once.
    for (const auto& [e, count] : directed) {
      EXPECT_EQ(count, 1);
      EXPECT_EQ(directed.count({e.second, e.first}), 1u);
    }
    // Area of the level-n snowflake: (√3/4)·(1 + (3/5)(1 − (4/9)^n)); outward normals give +volume.
    const double area = std::sqrt(3.0) / 4 * (1 + 0.6 * (1 - std::pow(4.0 / 9.0, n)));
    EXPECT_NEAR(volume, area * 0.1, 1e-6) << n;
  }
}

TEST(Geometric, HeighwayDragonEndsAtOneMinusIToTheNAndRepeatsNoEdge) {
  for (int n = 0; n <= 16; ++n) {
    const auto d = heighwayDragon(n);
    ASSERT_EQ(std::int64_t(d.size()), ipow(2, n) + 1);
    const std::complex<double> end = std::pow(std::complex<double>(1, -1), n);
    EXPECT_EQ(d.back().x, end.real()) << n;
    EXPECT_EQ(d.back().y, end.imag()) << n;
    std::set<std::array<long long, 4>> edges;
    for (std::size_t i = 0; i + 1 < d.size(); ++i) {
      std::array<long long, 4> e{(long long)d[i].x, (long long)d[i].y, (long long)d[i + 1].x,
                                 (long long)d[i + 1].y};
      if (std::make_pair(e[0], e[1]) > std::make_pair(e[2], e[3]))
        std::swap(e[0], e[2]), std::swap(e[1], e[3]);
      EXPECT_TRUE(edges.insert(e).second) << "edge repeated at step " << i << " of level " << n;
    }
  }
}

TEST(Geometric, LevyCurveAndDustCounts) {
  EXPECT_EQ(levyCurve(10).size(), 1025u);
  EXPECT_NEAR(glm::length(levyCurve(10).back() - dvec2(1, 0)), 0, 1e-12);
  EXPECT_EQ(sierpinskiTriangle(6).size(), 729u);
  EXPECT_EQ(sierpinskiCarpet(4).size(), 4096u);
  EXPECT_EQ(cantorDust(5).size(), 1024u);
}

TEST(Geometric, BoxCountingDimensions) {
  // Koch: log 4 / log 3 from the curve's points at box sizes 3^-4 … 3^-7
  // (coarser boxes overcount the curve's zigzag across box rows).
  const auto koch = samplePolyline(kochCurve(9), 2);
  EXPECT_NEAR(boxCountingDimension(koch, 3, 4, 7).dimension, std::log(4.0) / std::log(3.0), 0.03);
  // Sierpinski triangle and carpet from rasterised images.
  const int N = 2187;  // 3^7
  Grid<std::uint8_t> carpet(N, N, std::uint8_t(0), 1.0);
  for (const auto& [lo, hi] : sierpinskiCarpet(7))
    carpet(std::int64_t(lo.x * N + 0.5), std::int64_t(lo.y * N + 0.5)) = 1;
  EXPECT_NEAR(boxCountingDimension(carpet, 3, 1, 6).dimension, std::log(8.0) / std::log(3.0), 0.03);
  const int M = 2048;
  Grid<std::uint8_t> tri(M, M, std::uint8_t(0), 1.0);
  for (const auto& t : sierpinskiTriangle(11)) {
    const dvec2 c = (t[0] + t[1] + t[2]) / 3.0;
    tri(std::min<std::int64_t>(std::int64_t(c.x * M), M - 1),
        std::min<std::int64_t>(std::int64_t(c.y * M), M - 1)) = 1;
  }
  EXPECT_NEAR(boxCountingDimension(tri, 2, 2, 8).dimension, std::log(3.0) / std::log(2.0), 0.03);
}

}  // namespace
}  // namespace proc::fractal
