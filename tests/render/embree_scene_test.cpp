// The scene's geometry as it is added and committed: degenerate triangles
// and bad normals, round curves.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "fixtures.hpp"
#include "proc/mesh/curve_set.hpp"
#include "proc/mesh/tri_mesh.hpp"
#include "proc/render/renderer.hpp"

namespace proc::render {
namespace {

using test::expectFinite;
using test::orthoCamera;
using test::pixel;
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

}  // namespace
}  // namespace proc::render
