#include <gtest/gtest.h>

#include <cmath>

#include <glm/geometric.hpp>

#include "../test_util.hpp"
#include "proc/core/error.hpp"
#include "proc/core/memory.hpp"
#include "proc/io/mesh_io.hpp"
#include "proc/lsystem/plant.hpp"
#include "proc/mesh/branch_mesh.hpp"

namespace proc::lsystem {
namespace {

// Moved from tests/lsystem/turtle_test.cpp (skeletons drawn by the turtle).
using test::draw;
using test::drawText;
using test::EdgeCounts;
using test::edgesOf;
using test::grammarPath;

constexpr double kPi = 3.141592653589793;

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

}  // namespace
}  // namespace proc::lsystem

namespace proc::mesh {
namespace {

constexpr double kPi = 3.141592653589793;

// Appends segment a → b (its own two points) to a skeleton.
void addSegment(CurveSet& c, vec3 a, vec3 b, float ra, float rb, std::uint32_t material = 0) {
  c.segmentStart.push_back(std::uint32_t(c.points.size()));
  c.points.push_back(a);
  c.points.push_back(b);
  c.radii.push_back(ra);
  c.radii.push_back(rb);
  c.materialIds.push_back(material);
}

// Distance of p from the infinite line through a and b.
double toLine(dvec3 p, dvec3 a, dvec3 b) {
  const dvec3 u = glm::normalize(b - a);
  const dvec3 d = p - a;
  return glm::length(d - glm::dot(d, u) * u);
}

TEST(BranchMesh, StraightTubeIsTheInscribedPrismOfItsCylinder) {
  CurveSet c;
  const float r = 0.5f, length = 3.0f;
  addSegment(c, {0, 0, 0}, {0, length, 0}, r, r);
  for (const int n : {3, 5, 8, 32}) {
    Stats stats;
    std::vector<std::uint32_t> segmentOf;
    const TriMesh m = branchMesh(c, {n}, &stats, &segmentOf);
    EXPECT_EQ(stats.count("tubes"), 1);
    EXPECT_EQ(m.triangleCount(), std::size_t(2 * n));
    EXPECT_EQ(m.vertexCount(), std::size_t(2 * (n + 1)));  // the seam duplicated
    // Every vertex on the cylinder.
    for (const vec3& p : m.positions) EXPECT_NEAR(toLine(p, {0, 0, 0}, {0, 1, 0}), r, 1e-6);
    // The surface comes closest to the axis at the middle of a ring edge: the
    // chord of a regular n-gon, r·cos(π/n). Sample every triangle finely.
    double closest = 1e9, farthest = 0;
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
      const dvec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]],
                  cc = m.positions[m.indices[3 * t + 2]];
      for (int i = 0; i <= 20; ++i)
        for (int j = 0; i + j <= 20; ++j) {
          const dvec3 p = a + (b - a) * (i / 20.0) + (cc - a) * (j / 20.0);
          const double d = toLine(p, {0, 0, 0}, {0, 1, 0});
          closest = std::min(closest, d), farthest = std::max(farthest, d);
        }
      // Outward: the face normal points away from the axis.
      const dvec3 centre = (a + b + cc) / 3.0;
      EXPECT_GT(glm::dot(glm::cross(b - a, cc - a), dvec3(centre.x, 0, centre.z)), 0.0) << t;
    }
    EXPECT_NEAR(1 - closest / r, 1 - std::cos(kPi / n), 1e-6) << n;
    EXPECT_NEAR(farthest, r, 1e-6) << n;
    EXPECT_NEAR(cylinderError(c, m, segmentOf), 1 - std::cos(kPi / n), 1e-5) << n;
    // An open cylinder: its two end rings are the only boundary.
    const test::EdgeCounts e = test::edgesOf(m);
    EXPECT_EQ(e.boundary, std::size_t(2 * n));
    EXPECT_EQ(e.overShared, 0u);
  }
}

TEST(BranchMesh, UvsRunAroundAndAlongInCircumferences) {
  CurveSet c;
  const float r = 0.25f;
  addSegment(c, {1, 2, 3}, {1, 2, 5}, r, r);  // length 2 along +Z
  const int n = 6;
  const TriMesh m = branchMesh(c, {n});
  ASSERT_EQ(m.uvs.size(), m.vertexCount());
  for (std::size_t k = 0; k < 2; ++k)
    for (int j = 0; j <= n; ++j) {
      const std::size_t i = k * std::size_t(n + 1) + std::size_t(j);
      EXPECT_NEAR(m.uvs[i].x, double(j) / n, 1e-6);
      // v in units of the first circumference 2πr.
      EXPECT_NEAR(m.uvs[i].y, k == 0 ? 0.0 : 2.0 / (2 * kPi * r), 1e-5);
    }
  // u = 0 and u = 1 are the same point (the seam).
  for (std::size_t k = 0; k < 2; ++k)
    EXPECT_LT(glm::length(m.positions[k * (n + 1)] - m.positions[k * (n + 1) + n]), 1e-6f);
}

TEST(BranchMesh, TaperedTubeFollowsItsRadii) {
  CurveSet c;
  addSegment(c, {0, 0, 0}, {2, 0, 0}, 0.4f, 0.1f);
  const int n = 10;
  const TriMesh m = branchMesh(c, {n});
  ASSERT_EQ(m.vertexCount(), std::size_t(2 * (n + 1)));
  for (std::size_t i = 0; i < m.vertexCount(); ++i) {
    const vec3 p = m.positions[i];
    EXPECT_NEAR(toLine(p, {0, 0, 0}, {1, 0, 0}), i <= std::size_t(n) ? 0.4 : 0.1, 1e-6) << i;
    EXPECT_NEAR(p.x, i <= std::size_t(n) ? 0.0 : 2.0, 1e-6) << i;  // rings perpendicular to the axis
  }
}

TEST(BranchMesh, PlanarCurveDoesNotTwistAndMitresLieOnBothCylinders) {
  // A quarter circle in the XY plane, 24 segments, constant radius.
  CurveSet c;
  const int segments = 24, n = 12;
  const float r = 0.05f;
  std::vector<vec3> pts;
  for (int k = 0; k <= segments; ++k) {
    const double a = 0.5 * kPi * k / segments;
    pts.push_back(vec3(float(std::cos(a)), float(std::sin(a)), 0.0f));
  }
  for (int k = 0; k < segments; ++k) addSegment(c, pts[std::size_t(k)], pts[std::size_t(k + 1)], r, r);
  Stats stats;
  const TriMesh m = branchMesh(c, {n}, &stats);
  ASSERT_EQ(stats.count("tubes"), 1);
  ASSERT_EQ(m.vertexCount(), std::size_t((segments + 1) * (n + 1)));
  // The curve's binormal is +Z everywhere, so a rotation-minimising frame
  // keeps each ring vertex at the same height above the plane; a mitre
  // stretches only within the plane.
  for (int k = 1; k <= segments; ++k)
    for (int j = 0; j <= n; ++j)
      EXPECT_NEAR(m.positions[std::size_t(k * (n + 1) + j)].z, m.positions[std::size_t(j)].z, 1e-5)
          << k << " " << j;
  // The ring at an inner joint lies on the cylinders of both segments.
  for (int k = 1; k < segments; ++k)
    for (int j = 0; j < n; ++j) {
      const dvec3 p = m.positions[std::size_t(k * (n + 1) + j)];
      EXPECT_NEAR(toLine(p, pts[std::size_t(k - 1)], pts[std::size_t(k)]), r, 1e-5) << k << " " << j;
      EXPECT_NEAR(toLine(p, pts[std::size_t(k)], pts[std::size_t(k + 1)]), r, 1e-5) << k << " " << j;
    }
  EXPECT_EQ(test::edgesOf(m).boundary, std::size_t(2 * n));
}

TEST(BranchMesh, StraightContinuationsShareATubeAndBranchesStartTheirOwn) {
  const int n = 8;
  CurveSet c;
  addSegment(c, {0, 0, 0}, {0, 1, 0}, 0.1f, 0.1f);
  addSegment(c, {0, 1, 0}, {0, 2, 0}, 0.1f, 0.1f);              // straight on: the same tube
  addSegment(c, {0, 1, 0}, {0.7071f, 1.7071f, 0}, 0.1f, 0.1f);  // 45°: a branch
  Stats stats;
  const TriMesh m = branchMesh(c, {n}, &stats);
  EXPECT_EQ(stats.count("tubes"), 2);
  EXPECT_EQ(m.triangleCount(), std::size_t(3 * 2 * n));
  EXPECT_EQ(m.vertexCount(), std::size_t((3 + 2) * (n + 1)));  // rings: 3 on the trunk, 2 on the branch
  EXPECT_EQ(test::edgesOf(m).boundary, std::size_t(2 * 2 * n));
  // A turn of more than 100° never continues a tube.
  CurveSet u;
  addSegment(u, {0, 0, 0}, {0, 1, 0}, 0.1f, 0.1f);
  addSegment(u, {0, 1, 0}, {0.8660254f, 0.5f, 0}, 0.1f, 0.1f);  // turns by 120°
  Stats again;
  branchMesh(u, {n}, &again);
  EXPECT_EQ(again.count("tubes"), 2);
}

TEST(BranchMesh, DegenerateSegmentsAreSkippedAndMaterialsFollowSegments) {
  CurveSet c;
  addSegment(c, {0, 0, 0}, {0, 1, 0}, 0.1f, 0.1f, 2);
  addSegment(c, {5, 0, 0}, {5, 0, 0}, 0.1f, 0.1f, 1);  // zero length
  addSegment(c, {9, 0, 0}, {9, 1, 0}, 0.0f, 0.0f, 1);  // zero radius
  addSegment(c, {3, 0, 0}, {3, 0, 1}, 0.2f, 0.2f, 0);
  Stats stats;
  std::vector<std::uint32_t> segmentOf;
  const int n = 5;
  const TriMesh m = branchMesh(c, {n}, &stats, &segmentOf);
  EXPECT_EQ(stats.count("skipped_degenerate"), 2);
  EXPECT_EQ(m.triangleCount(), std::size_t(2 * 2 * n));
  ASSERT_EQ(segmentOf.size(), m.triangleCount());
  ASSERT_EQ(m.materialIds.size(), m.triangleCount());
  EXPECT_EQ(m.materials.size(), 3u);  // max id + 1
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    EXPECT_TRUE(segmentOf[t] == 0 || segmentOf[t] == 3) << t;
    EXPECT_EQ(m.materialIds[t], c.materialIds[segmentOf[t]]) << t;
  }
  EXPECT_NO_THROW(validateMesh(m));
}

}  // namespace
}  // namespace proc::mesh
