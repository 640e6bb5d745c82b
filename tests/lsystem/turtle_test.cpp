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
#include "proc/io/mesh_io.hpp"
#include "proc/io/svg.hpp"
#include "proc/lsystem/derivation.hpp"
#include "proc/lsystem/plant.hpp"
#include "proc/lsystem/turtle.hpp"
#include "proc/mesh/branch_mesh.hpp"

namespace proc::lsystem {
namespace {

constexpr double kPi = 3.141592653589793;

std::string grammarPath(const std::string& name) { return std::string(PROC_GRAMMARS) + "/" + name + ".lsys"; }

// Derives, applies the interpretation rules and runs the turtle.
TurtleResult draw(const Grammar& g, std::optional<int> n = std::nullopt) {
  DeriveOptions o;
  o.iterations = n;
  const Derivation d = derive(g, o);
  const ModuleString drawn = interpret(g, d.string, g.seed, nullptr, 2000000000);
  return interpretTurtle(g, drawn, TurtleSettings::from(g));
}

TurtleResult drawText(const std::string& text, std::optional<int> n = std::nullopt) {
  return draw(parseGrammar(text, "test.lsys"), n);
}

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
      s += std::isdigit(static_cast<unsigned char>(cell[i])) || cell[i] == '.' || cell[i] == '-' ? cell[i] : ' ';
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
  const TurtleResult deep =
      interpretTurtle(g, stringOf(g, std::string(depth, '[') + "+F" + std::string(depth, ']') + "F"), TurtleSettings{});
  EXPECT_EQ(deep.maxDepth, std::int64_t(depth));
  EXPECT_EQ(deep.segments, 2);
  EXPECT_EQ(deep.final.position, dvec3(0, 1, 0));
  EXPECT_TRUE(deep.warnings.empty());
}

TEST(Turtle, SurfacesAndColours) {
  const Grammar g = parseGrammar("module: leaf flower petal\naxiom: F'(1)~(2)leaf'(4)~flower~petal\n", "t.lsys");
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
      const vec3 n = s->normals[s->indices[3 * i]] + s->normals[s->indices[3 * i + 1]] + s->normals[s->indices[3 * i + 2]];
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

// ---- polygons ----------------------------------------------------------------

double area(const std::vector<dvec3>& v, const std::vector<std::uint32_t>& tris) {
  double a = 0;
  for (std::size_t t = 0; t < tris.size(); t += 3)
    a += 0.5 * glm::length(glm::cross(v[tris[t + 1]] - v[tris[t]], v[tris[t + 2]] - v[tris[t]]));
  return a;
}

TEST(Polygons, EarClippingCoversTheShoelaceArea) {
  // An L shape (concave), tilted out of every coordinate plane.
  std::vector<dvec2> flat = {{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 3}, {0, 3}};
  const dvec3 e1 = glm::normalize(dvec3(1, 1, 0)), e2 = glm::normalize(dvec3(-1, 1, 1) - glm::dot(dvec3(-1, 1, 1), e1) * e1);
  std::vector<dvec3> v;
  for (const dvec2& p : flat) v.push_back(dvec3(5, -2, 7) + p.x * e1 + p.y * e2);
  const auto tris = triangulatePolygon(v);
  EXPECT_EQ(tris.size(), 3u * 4);
  EXPECT_NEAR(area(v, tris), 5.0, 1e-12);
  // Counter-clockwise about the polygon's own orientation (e1 × e2).
  for (std::size_t t = 0; t < tris.size(); t += 3)
    EXPECT_GT(glm::dot(glm::cross(v[tris[t + 1]] - v[tris[t]], v[tris[t + 2]] - v[tris[t]]), glm::cross(e1, e2)), 0);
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

// ---- branch meshes -------------------------------------------------------------

struct EdgeCounts {
  std::size_t boundary = 0, shared = 0, overShared = 0;
};

// Edges of a mesh after welding vertices at identical positions.
EdgeCounts edgesOf(const mesh::TriMesh& m) {
  std::map<std::array<float, 3>, std::uint32_t> weld;
  std::vector<std::uint32_t> id(m.vertexCount());
  for (std::size_t i = 0; i < m.vertexCount(); ++i)
    id[i] = weld.emplace(std::array<float, 3>{m.positions[i].x, m.positions[i].y, m.positions[i].z},
                         std::uint32_t(weld.size()))
                .first->second;
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (std::size_t t = 0; t < m.triangleCount(); ++t)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = id[m.indices[3 * t + std::size_t(k)]], b = id[m.indices[3 * t + std::size_t(k + 1) % 3]];
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  EdgeCounts c;
  for (const auto& [e, n] : edges) (n == 1 ? c.boundary : n == 2 ? c.shared : c.overShared) += 1;
  return c;
}

TEST(BranchMesh, Figure26TreeIsWatertightAtItsJoints) {
  const Grammar g = loadGrammar(grammarPath("abop-2.6a"));
  const TurtleResult t = draw(g);
  ASSERT_EQ(t.segments, 1023);
  for (const int sides : {3, 8, 17}) {
    Stats stats;
    std::vector<std::uint32_t> segmentOf;
    const mesh::TriMesh m = mesh::branchMesh(t.skeleton, {sides}, &stats, &segmentOf);
    const std::int64_t tubes = stats.count("tubes");
    // A binary tree: a tube per tip.
    EXPECT_EQ(tubes, 512);
    EXPECT_EQ(m.triangleCount(), std::size_t(2 * sides * 1023));
    const EdgeCounts e = edgesOf(m);
    EXPECT_EQ(e.overShared, 0u);
    // Open only at the two end rings of every tube.
    EXPECT_EQ(e.boundary, std::size_t(2 * sides * tubes)) << sides;
    for (std::size_t i = 0; i < m.triangleCount(); ++i) {
      const vec3 a = m.positions[m.indices[3 * i]], b = m.positions[m.indices[3 * i + 1]],
                 c = m.positions[m.indices[3 * i + 2]];
      ASSERT_GT(glm::length(glm::cross(b - a, c - a)), 0.0f) << "degenerate triangle " << i;
      // Outward: the face normal points away from its segment's axis.
      const std::uint32_t s = t.skeleton.segmentStart[segmentOf[i]];
      const vec3 p0 = t.skeleton.points[s], p1 = t.skeleton.points[s + 1];
      const vec3 centre = (a + b + c) / 3.0f, axis = glm::normalize(p1 - p0);
      const vec3 radial = centre - p0 - glm::dot(centre - p0, axis) * axis;
      ASSERT_GT(glm::dot(glm::cross(b - a, c - a), radial), 0.0f) << "inward triangle " << i;
    }
    // Without recorded parents the tubes are found by position: the same.
    mesh::CurveSet byPosition = t.skeleton;
    byPosition.parents.clear();
    Stats again;
    EXPECT_EQ(mesh::branchMesh(byPosition, {sides}, &again).triangleCount(), m.triangleCount());
    EXPECT_EQ(again.count("tubes"), 512);
    // Straight tubes: the chord error of a regular polygon, up to the float
    // rounding of vertex positions (~3 · 2^-24 against tip radii of 0.002).
    EXPECT_NEAR(mesh::cylinderError(t.skeleton, m, segmentOf), 1 - std::cos(kPi / sides), 3e-4) << sides;
  }
}

TEST(BranchMesh, BentTubesStayOnTheirCylindersAndDoNotTwist) {
  // A helix-like bent strand: yaw, pitch and roll at every joint.
  const TurtleResult t = drawText("axiom: !(0.2)A\nangle: 20\nA -> F+&/A\n", 60);
  ASSERT_EQ(t.segments, 60);
  std::vector<std::uint32_t> segmentOf;
  Stats stats;
  const mesh::TriMesh m = mesh::branchMesh(t.skeleton, {16}, &stats, &segmentOf);
  EXPECT_EQ(stats.count("tubes"), 1);
  EXPECT_EQ(edgesOf(m).boundary, 2u * 16);
  // Mitred rings lie on both cylinders: the error stays the chord error (plus
  // the little twist the rotation-minimising frame leaves).
  EXPECT_LT(mesh::cylinderError(t.skeleton, m, segmentOf), (1 - std::cos(kPi / 16)) * 1.2);
  // Along every segment the ring's vertex j connects to vertex j of the next
  // ring: a twist would tilt those edges away from the axis.
  double worst = 0;
  for (std::size_t k = 0; k + 1 < 61; ++k)
    for (int j = 0; j < 16; ++j) {
      const vec3 a = m.positions[k * 17 + std::size_t(j)], b = m.positions[(k + 1) * 17 + std::size_t(j)];
      const std::uint32_t s = t.skeleton.segmentStart[k];
      const vec3 axis = glm::normalize(t.skeleton.points[s + 1] - t.skeleton.points[s]);
      worst = std::max(worst, double(1 - glm::dot(glm::normalize(b - a), axis)));
    }
  EXPECT_LT(worst, 0.02);
}

TEST(BranchMesh, ReadBackThroughOpenMeshWithTheExpectedCounts) {
  const Grammar g = loadGrammar(grammarPath("abop-2.6a"));
  const PlantMesh p = plantMesh(draw(g), TurtleSettings::from(g), {6});
  test::TempDir dir;
  for (const char* ext : {".ply", ".obj", ".off", ".glb"}) {
    const std::string path = dir / (std::string("tree") + ext);
    io::writeMesh(path, p.mesh);
    const mesh::TriMesh back = io::readMesh(path);
    EXPECT_EQ(back.vertexCount(), p.mesh.vertexCount()) << ext;
    EXPECT_EQ(back.triangleCount(), p.mesh.triangleCount()) << ext;
    EXPECT_EQ(back.triangleCount(), std::size_t(2 * 6 * 1023)) << ext;
  }
}

TEST(BranchMesh, ClosedLoopsAreCutOpenNotDropped) {
  const TurtleResult t = draw(loadGrammar(grammarPath("abop-1.6")));
  Stats stats;
  const mesh::TriMesh m = mesh::branchMesh(t.skeleton, {4}, &stats);
  EXPECT_EQ(m.triangleCount(), std::size_t(2 * 4 * 2048));
  EXPECT_GE(stats.count("tubes"), 1);
}

TEST(BranchMesh, MemoryLimitIsCheckedBeforeAllocating) {
  const TurtleResult t = drawText("axiom: A\nA -> F[+A][-A]\n", 14);  // 2^14 − 1 segments
  const std::uint64_t saved = memoryLimit();
  setMemoryLimit(1 << 20);
  EXPECT_THROW(mesh::branchMesh(t.skeleton, {8}), Error);
  setMemoryLimit(saved);
  EXPECT_EQ(mesh::branchMesh(t.skeleton, {8}).triangleCount(), std::size_t(16 * 16383));
  EXPECT_THROW(mesh::branchMesh(t.skeleton, {2}), Error);
  EXPECT_THROW(mesh::branchMesh(t.skeleton, {257}), Error);
}

TEST(Plants, OurThreeGrammarsHaveWhatTheirHeadersPromise) {
  struct Expect {
    const char* name;
    bool leaves, polygons, flowers;
  };
  for (const Expect& e : {Expect{"tree", true, false, false}, Expect{"shrub", false, true, false},
                          Expect{"flower", true, false, true}}) {
    const Grammar g = loadGrammar(grammarPath(e.name));
    const TurtleResult t = draw(g);
    EXPECT_TRUE(t.warnings.empty()) << e.name;
    const PlantMesh p = plantMesh(t, TurtleSettings::from(g), {});
    EXPECT_EQ(p.unknownSurfaces, 0) << e.name;
    EXPECT_GT(p.tubeTriangles, 0) << e.name;
    EXPECT_EQ(p.surfaceTriangles > 0, e.leaves) << e.name;
    EXPECT_EQ(p.polygonTriangles > 0, e.polygons) << e.name;
    bool centre = false;
    for (const mesh::Material& m : p.mesh.materials) centre = centre || m.name == "flower-centre";
    EXPECT_EQ(centre, e.flowers) << e.name;
    // Upright: taller than wide, standing on the origin.
    EXPECT_NEAR(t.boundsMin.y, 0.0, 1e-9) << e.name;
    EXPECT_GT(t.boundsMax.y, 0.5 * (t.boundsMax.x - t.boundsMin.x)) << e.name;
    EXPECT_NO_THROW(mesh::validateMesh(p.mesh));
  }
}

// ---- SVG -----------------------------------------------------------------------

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
