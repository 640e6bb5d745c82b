#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <glm/geometric.hpp>

#include "../test_util.hpp"
#include "proc/core/error.hpp"
#include "proc/core/memory.hpp"
#include "proc/core/rng.hpp"
#include "proc/lsystem/derivation.hpp"
#include "proc/lsystem/plant.hpp"
#include "proc/lsystem/turtle.hpp"

namespace proc::lsystem {
namespace {

constexpr double kPi = 3.141592653589793;

using test::draw;
using test::drawText;
using test::grammarPath;

// A second, independent 2D turtle: heading as an angle in degrees from +Y,
// counter-clockwise; F and f step by 1 (the planar grammars have no
// parameters). Returns the end point and (xmin, ymin, xmax, ymax).
struct Planar {
  dvec2 end;
  double box[4];
};
Planar planarTurtle(const Grammar& g, const ModuleString& s) {
  double angle = 0;
  dvec2 p(0), lo(0), hi(0);
  std::vector<std::pair<dvec2, double>> stack;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::string& name = g.name(s.symbol(i));
    if (name == "F" || name == "f") {
      const double a = angle * kPi / 180;
      p += dvec2(-std::sin(a), std::cos(a));
      lo = glm::min(lo, p), hi = glm::max(hi, p);
    } else if (name == "+") {
      angle += g.angle;
    } else if (name == "-") {
      angle -= g.angle;
    } else if (name == "|") {
      angle += 180;
    } else if (name == "[") {
      stack.emplace_back(p, angle);
    } else if (name == "]") {
      p = stack.back().first, angle = stack.back().second;
      stack.pop_back();
    }
  }
  return {p, {lo.x, lo.y, hi.x, hi.y}};
}

std::vector<double> numbersIn(const std::string& cell) {
  std::vector<double> out;
  std::string s;
  for (std::size_t i = 0; i < cell.size(); ++i) {
    // The table writes minus as U+2212.
    if (cell.compare(i, 3, "\xE2\x88\x92") == 0) {
      s += '-';
      i += 2;
    } else {
      s += std::isdigit(static_cast<unsigned char>(cell[i])) || cell[i] == '.' || cell[i] == '-' ? cell[i]
                                                                                                 : ' ';
    }
  }
  std::istringstream in(s);
  for (double v; in >> v;) out.push_back(v);
  return out;
}

// The end points and bounding boxes of tests/data/lsystem-counts.md: to 1e-9
// where the table is exact (integers), to its rounding (5e-4) otherwise; and
// to 1e-9 against the independent planar turtle above.
TEST(Turtle, EndPointsAndBoxesMatchTheReferenceTable) {
  int rows = 0;
  for (const test::CountsRow& row : test::lsystemCountsTable()) {
    const std::vector<std::string>& cells = row.cells;
    const std::string& figure = row.figure;
    if (cells[7].find('(') == std::string::npos) continue;  // no end point in this row
    const std::vector<double> end = numbersIn(cells[7]), box = numbersIn(cells[8]);
    ASSERT_EQ(end.size(), 2u) << figure;
    ASSERT_EQ(box.size(), 4u) << figure;
    const Grammar g = loadGrammar(grammarPath(row.grammar));
    const Derivation d = derive(g);
    const ModuleString drawn = interpret(g, d.string, g.seed, nullptr, 2000000000);
    const TurtleResult t = interpretTurtle(g, drawn, TurtleSettings::from(g));
    auto tolerance = [](double ref) { return ref == std::round(ref) ? 1e-9 : 5e-4 + 1e-9; };
    EXPECT_NEAR(t.final.position.x, end[0], tolerance(end[0])) << figure;
    EXPECT_NEAR(t.final.position.y, end[1], tolerance(end[1])) << figure;
    EXPECT_EQ(t.final.position.z, 0.0) << figure;
    const double got[4] = {t.boundsMin.x, t.boundsMin.y, t.boundsMax.x, t.boundsMax.y};
    const Planar second = planarTurtle(g, drawn);
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(got[k], box[k], tolerance(box[k])) << figure << " box " << k;
      EXPECT_NEAR(got[k], second.box[k], 1e-9) << figure << " box " << k;
    }
    EXPECT_NEAR(t.final.position.x, second.end.x, 1e-9) << figure;
    EXPECT_NEAR(t.final.position.y, second.end.y, 1e-9) << figure;
    ++rows;
  }
  EXPECT_EQ(rows, 10);
}

TEST(Turtle, QuadraticKochIslandClosesOnItself) {
  const TurtleResult t = draw(loadGrammar(grammarPath("abop-1.6")));
  EXPECT_EQ(t.segments, 2048);
  // Back at the start, exactly (90° turns are exact), heading −X: the axiom
  // F-F-F-F makes three of the square's four right turns.
  EXPECT_EQ(t.final.position, dvec3(0.0));
  EXPECT_EQ(t.final.heading, dvec3(-1.0, 0.0, 0.0));
  // One closed strand: the last segment ends where the first starts.
  const mesh::CurveSet& c = t.skeleton;
  EXPECT_EQ(c.points[c.segmentStart.back() + 1], c.points[c.segmentStart.front()]);
}

TEST(Turtle, HilbertCurveVisitsEveryLatticePointOnce) {
  const TurtleResult t = draw(loadGrammar(grammarPath("hilbert3d")));
  ASSERT_EQ(t.segments, 63);
  std::set<std::array<long, 3>> visited;
  const mesh::CurveSet& c = t.skeleton;
  auto add = [&](const vec3& p) {
    const std::array<long, 3> q = {std::lround(p.x), std::lround(p.y), std::lround(p.z)};
    for (int k = 0; k < 3; ++k) EXPECT_EQ(double(p[k]), double(q[std::size_t(k)]));  // on the lattice
    return visited.insert(q).second;
  };
  EXPECT_TRUE(add(c.points[c.segmentStart[0]]));
  for (std::size_t s = 0; s < c.segmentCount(); ++s) {
    if (s > 0) {
      EXPECT_EQ(c.points[c.segmentStart[s]], c.points[c.segmentStart[s - 1] + 1]);  // one path
    }
    EXPECT_TRUE(add(c.points[c.segmentStart[s] + 1])) << "point visited twice at segment " << s;
  }
  EXPECT_EQ(visited.size(), 64u);
  // A 4 × 4 × 4 cube.
  EXPECT_EQ(t.boundsMax - t.boundsMin, dvec3(3.0));
}

TEST(Turtle, FrameStaysOrthonormalAfterTenMillionRandomTurns) {
  TurtleState t;
  std::uint64_t state = 12345;
  const char axes[3] = {'U', 'L', 'H'};
  for (int i = 0; i < 10000000; ++i) {
    state = rng::mix64(state + 0x9E3779B97F4A7C15ull);
    const double degrees = double(state >> 11) * 0x1.0p-53 * 720.0 - 360.0;
    rotateFrame(t, axes[state & 3 ? (state & 3) - 1 : 0], degrees);
  }
  EXPECT_LT(orthonormalityError(t), 1e-9);
  EXPECT_GT(orthonormalityError(TurtleState{.heading = {0.0, 1.0, 1e-6}}), 1e-7);  // the measure can fail
}

TEST(Turtle, RotationsFollowTheAbopConventions) {
  TurtleState t;
  rotateFrame(t, 'U', 90);  // '+' turns left (counter-clockwise seen from +Z): +Y → −X
  EXPECT_NEAR(glm::length(t.heading - dvec3(-1, 0, 0)), 0, 1e-15);
  t = {};
  rotateFrame(t, 'L', 90);  // '&' pitches down, towards −U
  EXPECT_NEAR(glm::length(t.heading - dvec3(0, 0, -1)), 0, 1e-15);
  t = {};
  rotateFrame(t, 'H', 90);  // '\' rolls left: L towards U
  EXPECT_NEAR(glm::length(t.left - dvec3(0, 0, 1)), 0, 1e-15);
  EXPECT_EQ(t.heading, dvec3(0, 1, 0));
}

TEST(Turtle, DegenerateFramesStayFinite) {
  // '$' with H ∥ up (the start: H = +Y) leaves the frame as it is.
  TurtleResult t = drawText("axiom: $F$F\n");
  EXPECT_EQ(t.final.heading, dvec3(0, 1, 0));
  EXPECT_EQ(t.final.left, dvec3(-1, 0, 0));
  // H ∥ T and H antiparallel to T: nothing to bend.
  for (const char* tropism : {"0 1 0", "0 -1 0", "0 1e-300 0"}) {
    t = drawText(std::string("axiom: FFFF\ntropism: ") + tropism + "\nelasticity: 0.5\n");
    EXPECT_EQ(t.final.heading, dvec3(0, 1, 0)) << tropism;
    EXPECT_EQ(t.final.position, dvec3(0, 4, 0)) << tropism;
  }
  // '$' rolls L back to horizontal after a roll and a pitch.
  t = drawText("axiom: /(30)&(20)$F\n");
  EXPECT_NEAR(t.final.left.y, 0.0, 1e-15);
  EXPECT_LT(orthonormalityError(t.final), 1e-12);
}

TEST(Turtle, TropismBendsByElasticityTimesSine) {
  // Heading +X (after '-'), T = −Y: α = e·|H × T| = e.
  const TurtleResult t = drawText("axiom: -F\nangle: 90\ntropism: 0 -1 0\nelasticity: 0.2\n");
  EXPECT_NEAR(std::acos(glm::dot(t.final.heading, dvec3(1, 0, 0))), 0.2, 1e-12);
  EXPECT_LT(t.final.heading.y, 0.0);  // towards T
  EXPECT_LT(orthonormalityError(t.final), 1e-12);
}

TEST(Turtle, AnglesZeroAndThreeSixtyAreExact) {
  const TurtleResult zero = drawText("axiom: F+F-F&F^F\\F/F|F\nangle: 0\n");
  const TurtleResult full = drawText("axiom: F+F-F&F^F\\F/F|F\nangle: 360\n");
  // No turn at all; '|' still turns around: 7 steps up, the 8th back down.
  EXPECT_EQ(zero.final.position, dvec3(0, 6, 0));
  EXPECT_EQ(full.final.position, dvec3(0, 6, 0));
  EXPECT_EQ(full.final.heading, zero.final.heading);
  EXPECT_EQ(full.segments, 8);
}

TEST(Turtle, ZeroLengthAndZeroWidthSegmentsAreSkippedAndCounted) {
  const TurtleResult t = drawText("axiom: F(0)F(1)!(0)F(1)!(0.2)F(0)F(2)[!(0)F]F(1e-30)\n");
  EXPECT_EQ(t.skippedZeroLength, 3);  // F(0) twice and F(1e-30) (zero in float)
  EXPECT_EQ(t.skippedZeroWidth, 2);
  EXPECT_EQ(t.segments, 2);
  const PlantMesh p = plantMesh(t, TurtleSettings{}, {});
  const mesh::TriMesh& m = p.mesh;
  ASSERT_GT(m.triangleCount(), 0u);
  for (std::size_t i = 0; i < m.triangleCount(); ++i) {
    const vec3 a = m.positions[m.indices[3 * i]], b = m.positions[m.indices[3 * i + 1]],
               c = m.positions[m.indices[3 * i + 2]];
    EXPECT_GT(glm::length(glm::cross(b - a, c - a)), 0.0f) << "degenerate triangle " << i;
  }
}

TEST(Turtle, HugeStepsFailClearly) {
  try {
    drawText("axiom: F(1e308)F(1e308)\n");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    EXPECT_NE(e.message().find("range of double"), std::string::npos) << e.message();
  }
}

// Strings built directly (grammars cannot unbalance brackets).
ModuleString stringOf(const Grammar& g, const std::string& symbols) {
  ModuleString s;
  for (char c : symbols) s.words.push_back(ModuleString::word(*g.find(std::string(1, c)), 0));
  return s;
}

TEST(Turtle, UnbalancedBracketsWarnAndDepthIsUnbounded) {
  const Grammar g = parseGrammar("axiom: F[+]\n", "t.lsys");
  const TurtleResult t = interpretTurtle(g, stringOf(g, "F]]F[[F"), TurtleSettings{});
  EXPECT_EQ(t.segments, 3);
  EXPECT_EQ(t.warnings.size(), 2u);  // the stray ']' (once) and the unclosed '['
  // 10^6 nested branches: an explicit stack, no recursion.
  const std::size_t depth = 1000000;
  const TurtleResult deep = interpretTurtle(
      g, stringOf(g, std::string(depth, '[') + "+F" + std::string(depth, ']') + "F"), TurtleSettings{});
  EXPECT_EQ(deep.maxDepth, std::int64_t(depth));
  EXPECT_EQ(deep.segments, 2);
  EXPECT_EQ(deep.final.position, dvec3(0, 1, 0));
  EXPECT_TRUE(deep.warnings.empty());
}

TEST(Turtle, SurfacesAndColours) {
  const Grammar g =
      parseGrammar("module: leaf flower petal\naxiom: F'(1)~(2)leaf'(4)~flower~petal\n", "t.lsys");
  const TurtleResult t = interpretTurtle(g, derive(g).string, TurtleSettings::from(g));
  ASSERT_EQ(t.instances.size(), 3u);
  EXPECT_EQ(t.instances[0].surface, "leaf");
  EXPECT_EQ(t.instances[0].scale, 2.0);
  EXPECT_EQ(t.instances[0].frame.color, 1);
  const PlantMesh p = plantMesh(t, TurtleSettings::from(g), {});
  EXPECT_EQ(p.unknownSurfaces, 1);
  const mesh::TriMesh* leaf = builtinSurface("leaf");
  const mesh::TriMesh* flower = builtinSurface("flower");
  ASSERT_TRUE(leaf && flower);
  EXPECT_EQ(p.surfaceTriangles, std::int64_t(leaf->triangleCount() + flower->triangleCount()));
  // The leaf's tip (local (0, 1, −droop)) lands at position + 2·(H − 0.12·U): H = +Y, U = +Z.
  const vec3 tip = leaf->positions[leaf->vertexCount() - 1];
  EXPECT_FLOAT_EQ(tip.y, 1.0f);
  bool found = false;
  for (const vec3& v : p.mesh.positions) found = found || glm::length(v - vec3(0, 1, 0) - 2.0f * tip) < 1e-6f;
  EXPECT_TRUE(found);
  // Materials: bark (tube), colour 1 (leaf), colour 4 (petals), the flower centre.
  std::set<std::string> names;
  for (const mesh::Material& m : p.mesh.materials) names.insert(m.name);
  EXPECT_EQ(names, (std::set<std::string>{"color0", "color1", "color4", "flower-centre"}));
  EXPECT_NO_THROW(mesh::validateMesh(p.mesh));
  // Built-in surfaces face their normals (counter-clockwise about them).
  for (const mesh::TriMesh* s : {leaf, flower})
    for (std::size_t i = 0; i < s->triangleCount(); ++i) {
      const vec3 a = s->positions[s->indices[3 * i]], b = s->positions[s->indices[3 * i + 1]],
                 c = s->positions[s->indices[3 * i + 2]];
      const vec3 n = s->normals[s->indices[3 * i]] + s->normals[s->indices[3 * i + 1]] +
                     s->normals[s->indices[3 * i + 2]];
      EXPECT_GT(glm::dot(glm::cross(b - a, c - a), n), 0.0f) << i;
    }
}

TEST(Turtle, ColorSettingsOverrideThePalette) {
  EXPECT_THROW(parseGrammar("axiom: F\ncolor: 300 0 0 0\n", "t.lsys"), Error);
  EXPECT_THROW(TurtleSettings::from(parseGrammar("axiom: F\ncolor: 3 0 1.5 0\n", "t.lsys")), Error);
  const Grammar h = parseGrammar("axiom: F\ncolor: 3 0.1 0.2 0.3\n", "t.lsys");
  EXPECT_EQ(paletteColor(TurtleSettings::from(h), 3), vec3(0.1f, 0.2f, 0.3f));
  EXPECT_NE(paletteColor(TurtleSettings::from(h), 2), vec3(0.1f, 0.2f, 0.3f));
}

}  // namespace
}  // namespace proc::lsystem
