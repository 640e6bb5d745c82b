#include "proc/noise/perlin.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "proc/core/rng.hpp"

namespace proc::noise {
namespace {

const Permutation& ref() { return Permutation::reference(); }

struct Reference {
  double x, y, z, value;
};

// The table of tests/data/perlin2002.md (an independent port of Perlin's
// reference implementation), parsed from the file itself.
std::vector<Reference> referenceTable() {
  std::ifstream in(std::string(PROC_TEST_DATA) + "/perlin2002.md");
  std::vector<Reference> rows;
  std::string line;
  auto num = [](const std::string& s) {  // the table writes U+2212 for minus
    std::string ascii;
    for (std::size_t k = 0; k < s.size(); ++k) {
      if (s.compare(k, 3, "\xE2\x88\x92") == 0) {
        ascii += '-';
        k += 2;
      } else {
        ascii += s[k];
      }
    }
    return std::stod(ascii);
  };
  while (std::getline(in, line)) {
    if (line.rfind("| ", 0) != 0 || line.find("---") != std::string::npos || line.find("| x ") == 0) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line.substr(1));
    std::string cell;
    while (std::getline(ss, cell, '|')) cells.push_back(cell);
    if (cells.size() < 4) continue;
    std::string v = cells[3];
    v = v.substr(0, v.find('('));
    rows.push_back({num(cells[0]), num(cells[1]), num(cells[2]), num(v)});
  }
  return rows;
}

TEST(Perlin, ReproducesPerlinsReferenceImplementation) {
  const auto rows = referenceTable();
  ASSERT_GE(rows.size(), 10u);
  for (const auto& r : rows)
    EXPECT_NEAR(perlin3(ref(), r.x, r.y, r.z), r.value, 1e-12) << r.x << " " << r.y << " " << r.z;
}

TEST(Perlin, ZeroOnTheLattice) {
  for (int i = -20; i < 20; ++i)
    for (int j = -3; j < 4; ++j) {
      EXPECT_EQ(perlin2(ref(), i, j * 7), 0.0);
      EXPECT_EQ(perlin3(ref(), i, j, i * j), 0.0);
      EXPECT_EQ(perlin4(ref(), i, j, 3, i - j), 0.0);
    }
}

TEST(Perlin, Period256WithTheReferencePermutation) {
  for (int k = 0; k < 200; ++k) {
    const double x = rng::uniform(1, k, 0, 0) * 50, y = rng::uniform(1, k, 1, 0) * 50,
                 z = rng::uniform(1, k, 2, 0) * 50;
    const double v = perlin3(ref(), x, y, z);
    EXPECT_NEAR(perlin3(ref(), x + 256, y, z), v, 1e-12);
    EXPECT_NEAR(perlin3(ref(), x, y - 256, z), v, 1e-12);
    EXPECT_NEAR(perlin3(ref(), x, y, z + 512), v, 1e-12);
  }
}

// Consistent slices: 2D is the z = 0 slice of 3D; 4D at integer w = n is 3D
// with the x lattice shifted by p[n] − p[0].
TEST(Perlin, SlicesAreConsistent) {
  const Permutation seeded(99);
  for (const Permutation* p : {&ref(), &seeded})
    for (int k = 0; k < 300; ++k) {
      const double x = (rng::uniform(2, k, 0, 0) - 0.5) * 600, y = (rng::uniform(2, k, 1, 0) - 0.5) * 600,
                   z = (rng::uniform(2, k, 2, 0) - 0.5) * 600;
      EXPECT_EQ(perlin2(*p, x, y), perlin3(*p, x, y, 0.0));
      EXPECT_EQ(perlin4(*p, x, y, z, 0.0), perlin3(*p, x, y, z));
      // x on a 2^-10 grid, so that x + shift is exact in double.
      const double xd = std::round(x * 1024) / 1024;
      const int n = k % 256;
      EXPECT_EQ(perlin4(*p, xd, y, z, double(n) + 256.0), perlin3(*p, xd + ((*p)[n] - (*p)[0]), y, z));
    }
}

// Gradients against central differences (h = 1e-6) in 2D, 3D and 4D.
TEST(Perlin, GradientsMatchCentralDifferences) {
  const double h = 1e-6;
  for (int k = 0; k < 500; ++k) {
    const double x = (rng::uniform(3, k, 0, 0) - 0.5) * 40, y = (rng::uniform(3, k, 1, 0) - 0.5) * 40,
                 z = (rng::uniform(3, k, 2, 0) - 0.5) * 40, w = (rng::uniform(3, k, 3, 0) - 0.5) * 40;
    const Noise3 g3 = perlin3Grad(ref(), x, y, z);
    EXPECT_DOUBLE_EQ(g3.value, perlin3(ref(), x, y, z));
    EXPECT_NEAR(g3.dx, (perlin3(ref(), x + h, y, z) - perlin3(ref(), x - h, y, z)) / (2 * h), 1e-7);
    EXPECT_NEAR(g3.dy, (perlin3(ref(), x, y + h, z) - perlin3(ref(), x, y - h, z)) / (2 * h), 1e-7);
    EXPECT_NEAR(g3.dz, (perlin3(ref(), x, y, z + h) - perlin3(ref(), x, y, z - h)) / (2 * h), 1e-7);
    const Noise2 g2 = perlin2Grad(ref(), x, y);
    EXPECT_NEAR(g2.dx, (perlin2(ref(), x + h, y) - perlin2(ref(), x - h, y)) / (2 * h), 1e-7);
    EXPECT_NEAR(g2.dy, (perlin2(ref(), x, y + h) - perlin2(ref(), x, y - h)) / (2 * h), 1e-7);
    const Noise4 g4 = perlin4Grad(ref(), x, y, z, w);
    EXPECT_NEAR(g4.value, perlin4(ref(), x, y, z, w), 1e-14);
    EXPECT_NEAR(g4.dx, (perlin4(ref(), x + h, y, z, w) - perlin4(ref(), x - h, y, z, w)) / (2 * h), 1e-7);
    EXPECT_NEAR(g4.dw, (perlin4(ref(), x, y, z, w + h) - perlin4(ref(), x, y, z, w - h)) / (2 * h), 1e-7);
  }
}

// C² continuity: the second derivative across a cell face agrees from both sides.
TEST(Perlin, SecondDerivativeIsContinuousAcrossCellFaces) {
  for (int k = 0; k < 50; ++k) {
    const double y = rng::uniform(4, k, 0, 0) * 10, z = rng::uniform(4, k, 1, 0) * 10, x = double(k % 17);
    const double h = 1e-4;
    auto d2 = [&](double at, double side) {  // one-sided second difference
      const double a = perlin3(ref(), at, y, z), b = perlin3(ref(), at + side * h, y, z),
                   c = perlin3(ref(), at + 2 * side * h, y, z);
      return (a - 2 * b + c) / (h * h);
    };
    EXPECT_NEAR(d2(x, +1), d2(x, -1), 0.02);
  }
}

TEST(Perlin, PeriodicVariantTilesValuesAndGradients) {
  const Period period{5, 3, 7, 2};
  for (int k = 0; k < 200; ++k) {
    const double x = rng::uniform(5, k, 0, 0) * 5, y = rng::uniform(5, k, 1, 0) * 3,
                 z = rng::uniform(5, k, 2, 0) * 7;
    const Noise3 a = perlin3Grad(ref(), x, y, z, period),
                 b = perlin3Grad(ref(), x + 5, y - 3, z + 14, period);
    EXPECT_NEAR(a.value, b.value, 1e-12);
    EXPECT_NEAR(a.dx, b.dx, 1e-9);
    EXPECT_NEAR(a.dy, b.dy, 1e-9);
    EXPECT_NEAR(a.dz, b.dz, 1e-9);
    const Noise4 c = perlin4Grad(ref(), x, y, z, 0.3, period),
                 d = perlin4Grad(ref(), x - 10, y, z, 2.3, period);
    EXPECT_NEAR(c.value, d.value, 1e-12);
    EXPECT_NEAR(c.dw, d.dw, 1e-9);
  }
}

// Huge coordinates: finite, and continuous — samples 1e-3 apart differ by < 0.01.
TEST(PerlinExtremes, HugeCoordinatesAreFiniteAndContinuous) {
  for (double base : {1e6, 1e9, 1e12, -1e12, 3e15, 1e300, -1e308}) {
    double prev = perlin3(ref(), base, 0.37, 0.61);
    for (int i = 1; i <= 100; ++i) {
      const double v = perlin3(ref(), base + i * 1e-3, 0.37, 0.61);
      ASSERT_TRUE(std::isfinite(v)) << base;
      ASSERT_LT(std::fabs(v - prev), 0.01) << base << " step " << i;
      prev = v;
    }
    EXPECT_TRUE(std::isfinite(perlin4(ref(), base, -base, base, 0.5)));
  }
  EXPECT_EQ(perlin3(ref(), std::nan(""), 0, 0), 0.0);
  EXPECT_EQ(perlin2(ref(), INFINITY, 0), 0.0);
}

// A measured bound: the largest |noise| over 2·10^6 random points stays below
// the documented constants (a dense search gives ≈1.036 for 3D).
TEST(Perlin, ValuesStayWithinTheDocumentedBounds) {
  double m2 = 0, m3 = 0, m4 = 0;
  for (int k = 0; k < 2000000; ++k) {
    const double x = rng::uniform(6, k, 0, 0) * 256, y = rng::uniform(6, k, 1, 0) * 256,
                 z = rng::uniform(6, k, 2, 0) * 256, w = rng::uniform(6, k, 3, 0) * 256;
    m2 = std::max(m2, std::fabs(perlin2(ref(), x, y)));
    m3 = std::max(m3, std::fabs(perlin3(ref(), x, y, z)));
    if (k % 4 == 0) m4 = std::max(m4, std::fabs(perlin4(ref(), x, y, z, w)));
  }
  EXPECT_LE(m2, kBound2);
  EXPECT_LE(m3, kBound3);
  EXPECT_LE(m4, kBound4);
  EXPECT_GT(m3, 0.95);  // and the bound is not absurdly loose
}

}  // namespace
}  // namespace proc::noise
