// The scene's geometry as it is added and committed: degenerate triangles
// and bad normals, round curves, objects far apart in their own frames.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "fixtures.hpp"
#include "proc/core/error.hpp"
#include "proc/core/progress.hpp"
#include "proc/mesh/curve_set.hpp"
#include "proc/mesh/tri_mesh.hpp"
#include "proc/render/renderer.hpp"

namespace proc::render {
namespace {

using test::expectFinite;
using test::flat;
using test::orthoCamera;
using test::pixel;
using test::quad;
using test::settings;
using test::uvSphere;
using test::viewPlane;

TEST(Render, DegenerateTrianglesAndBadNormalsGiveNoNaN) {
  mesh::TriMesh m = uvSphere(12, 8, 1.0);
  const std::uint32_t v0 = 0, mid = std::uint32_t(m.positions.size() / 2);
  // Zero-area triangles: a repeated vertex and three collinear points.
  m.positions.push_back(vec3(0.0f, 0.0f, 1.2f));
  m.positions.push_back(vec3(0.1f, 0.0f, 1.2f));
  m.positions.push_back(vec3(0.2f, 0.0f, 1.2f));
  for (int i = 0; i < 3; ++i) m.normals.push_back(vec3(0, 0, 1));
  const std::uint32_t n0 = std::uint32_t(m.positions.size() - 3);
  m.indices.insert(m.indices.end(), {n0, n0, n0 + 1, n0, n0 + 1, n0 + 2});
  // NaN and zero normals on some sphere vertices.
  int bad = 0;
  for (std::size_t i = 5; i < m.normals.size() - 3; i += 7, ++bad)
    m.normals[i] = (bad % 2) ? vec3(0.0f) : vec3(std::nanf(""), 0.0f, 0.0f);
  (void)v0, (void)mid;
  for (Shading mode : {Shading::kFlat, Shading::kGouraud, Shading::kPhong}) {
    Scene scene;
    Material mat;
    mat.shading = mode;
    mat.specular = vec3(0.5f);
    mat.shininess = 30;
    scene.addMesh(m, dmat4(1.0), {mat});
    Stats stats;
    scene.commit(BuildQuality::kMedium, &stats);
    EXPECT_EQ(stats.count("invalid_normals"), bad);
    Settings st = settings(80, 80);
    st.spp = 4;
    const Frame f = scene.render(orthoCamera({0.2, 0.3, 1}, 2.6), {defaultSun()}, st, &stats);
    expectFinite(f);
    EXPECT_EQ(stats.count("nan_samples"), 0);
  }
}

// The BVH build reports its progress (Embree's monitor) as one "bvh"
// stage: fractions in [0, 1], never decreasing, and the stage finished.
TEST(Render, BvhBuildReportsProgress) {
  struct Recorder : ProgressSink {
    std::vector<double> fractions;
    int finished = 0;
    std::mutex mutex;
    void update(std::string_view stage, double f) override {
      std::lock_guard lock(mutex);
      EXPECT_EQ(stage, "bvh");
      fractions.push_back(f);
    }
    void finish(std::string_view stage) override {
      EXPECT_EQ(stage, "bvh");
      ++finished;
    }
  } recorder;
  Scene scene;
  scene.addMesh(uvSphere(600, 400, 1.0), dmat4(1.0), {Material{}});
  scene.commit(BuildQuality::kHigh, nullptr, &recorder);
  ASSERT_FALSE(recorder.fractions.empty());
  for (std::size_t i = 0; i < recorder.fractions.size(); ++i) {
    EXPECT_GE(recorder.fractions[i], 0.0);
    EXPECT_LE(recorder.fractions[i], 1.0);
    if (i > 0) {
      EXPECT_GE(recorder.fractions[i], recorder.fractions[i - 1]);
    }
  }
  EXPECT_EQ(recorder.finished, 1);
}

TEST(Render, CurvesRenderAsRoundTubes) {
  mesh::CurveSet c;
  c.points = {{-1, 0, 0}, {1, 0, 0}};
  c.radii = {0.2f, 0.2f};
  c.segmentStart = {0};
  Scene scene;
  Material m;
  m.ambient = vec3(0.0f);
  m.diffuse = vec3(1.0f);
  scene.addCurves(c, dmat4(1.0), {m});
  scene.commit();
  Light sun;
  sun.direction = dvec3(0, 0, -1);
  const Frame f = scene.render(orthoCamera({0, 0, 1}, 1.0), {sun}, settings(64, 64));
  // Across the tube (pixel column 32): brightness = n·l = cos of the angle
  // from the tube's front, sqrt(1 − (y/r)²).
  double worst = 0;
  for (int j = 0; j < 64; ++j) {
    const double y = viewPlane(32, j, 64, 64, 1.0).y;
    if (std::abs(y) > 0.18) continue;
    const double expected = std::sqrt(1 - (y / 0.2) * (y / 0.2));
    worst = std::max(worst, std::abs(double(pixel(f, 32, j).x) - expected));
  }
  EXPECT_LT(worst, 2e-3);
}

// A 10-unit plane at the origin beside a sphere 1e8 away: each in its own
// frame, so the plane renders as it does alone (one frame for the whole
// scene, centred at 5e7 in float, made it vanish), and the far sphere, seen
// from nearby, is the disk its radius gives.
TEST(Render, TenUnitPlaneBesideASphereAt1e8) {
  Material white;
  white.ambient = vec3(1.0f);
  auto plane = [&](Scene& scene) { scene.addMesh(quad(5), dmat4(1.0), {white}); };
  Scene alone, both;
  plane(alone);
  plane(both);
  const dvec3 far(1e8, 0, 0);
  both.addSpheres({glm::dvec4(far, 1.0)}, dmat4(1.0), white);
  alone.commit();
  both.commit();
  EXPECT_EQ(alone.frameCount(), 1);
  EXPECT_EQ(both.frameCount(), 2);
  EXPECT_TRUE(both.warnings().empty());
  const Settings st = flat(64, 64);
  const Camera top = orthoCamera({0.3, 1, 0.2}, 14.0);
  const Frame a = alone.render(top, {}, st), b = both.render(top, {}, st);
  int covered = 0;
  for (std::size_t i = 0; i < a.color.size(); ++i) covered += a.color[i] > 0.5f;
  EXPECT_GT(covered, 64 * 64);  // the plane fills a good part of the view (3 channels)
  // Alone it is one frame traced in its own coordinates, beside the sphere an
  // instance placed relative to the camera: the same image but for float
  // rounding at the plane's edges (a vanished plane differs everywhere).
  int differ = 0;
  for (std::size_t i = 0; i < a.color.size(); ++i) differ += std::abs(a.color[i] - b.color[i]) > 1e-3f;
  EXPECT_LE(differ, 3 * 64) << "of " << covered << " covered channel values";

  // From 10 units away the far sphere (radius 1) covers a disk of radius 1 in
  // an orthographic view 4 units tall: pixels inside it by more than a pixel
  // are covered, outside it by more than a pixel are not.
  const Frame near = both.render(orthoCamera({0, 0, 1}, 4.0, {0, 1, 0}, far), {}, st);
  int wrong = 0, inside = 0;
  for (int j = 0; j < 64; ++j)
    for (int i = 0; i < 64; ++i) {
      const double r = glm::length(viewPlane(i, j, 64, 64, 4.0));
      if (std::abs(r - 1.0) < 4.0 / 64) continue;
      const bool hit = pixel(near, i, j).x > 0.5f;
      inside += r < 1.0;
      wrong += hit != (r < 1.0);
    }
  EXPECT_GT(inside, 500);
  EXPECT_EQ(wrong, 0);
}

// Objects past ±1e30 cannot be placed in float: refused, not lost.
TEST(Render, ObjectsPast1e30AreRefused) {
  Scene scene;
  EXPECT_THROW(scene.addSpheres({glm::dvec4(1e31, 0, 0, 1)}, dmat4(1.0), Material{}), Error);
}

// Past 1024 frames, objects share the frame that suits them best and the
// ones that lose precision are named in a warning.
TEST(Render, ScatteredTinyObjectsPastTheFrameLimitAreNamed) {
  Scene scene;
  for (int k = 0; k < 1100; ++k) {
    const int id = scene.addSpheres({glm::dvec4(1e5 * k, 0, 0, 1.0)}, dmat4(1.0), Material{});
    scene.setObjectName(id, "'s" + std::to_string(k) + "'");
  }
  scene.commit();
  EXPECT_EQ(scene.frameCount(), 1024);
  ASSERT_EQ(scene.warnings().size(), 1u);
  EXPECT_NE(scene.warnings()[0].find("76 object(s)"), std::string::npos) << scene.warnings()[0];
  EXPECT_NE(scene.warnings()[0].find("'s"), std::string::npos) << scene.warnings()[0];
}

}  // namespace
}  // namespace proc::render
