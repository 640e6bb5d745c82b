// The surface at a hit: flat, Gouraud and Phong shading modes (and the
// forced override), ray-differential texture footprints, bump-mapped normals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <set>

#include <glm/geometric.hpp>

#include "fixtures.hpp"
#include "proc/mesh/tri_mesh.hpp"
#include "proc/render/renderer.hpp"
#include "proc/render/texture.hpp"

namespace proc::render {
namespace {

using test::expectFinite;
using test::flat;
using test::kPi;
using test::ortho;
using test::orthoCamera;
using test::quad;
using test::settings;
using test::uvSphere;

// A material whose colour is exactly its texture: ambient 1 under global
// ambient 1, no diffuse.
Material textured(std::shared_ptr<const Texture> t, Filter f = Filter::kTrilinear) {
  Material m;
  m.ambient = vec3(1.0f);
  m.diffuse = vec3(0.0f);
  m.texture = std::move(t);
  m.filter = f;
  return m;
}

// --- Shading modes ----------------------------------------------------------

TEST(Render, GouraudMissesAHighlightInsideATriangleThatPhongShows) {
  const mesh::TriMesh sphere = uvSphere(8, 6, 1.0);
  // Aim light and camera at the centroid of a triangle of the middle band.
  const std::uint32_t* t = &sphere.indices[3 * 20];
  const dvec3 centroid =
      glm::normalize(dvec3(sphere.positions[t[0]] + sphere.positions[t[1]] + sphere.positions[t[2]]));
  Material m;
  m.ambient = vec3(0.0f);
  m.diffuse = vec3(0.2f);
  m.specular = vec3(1.0f);
  m.shininess = 60;
  Light sun;
  sun.direction = -centroid;
  std::map<Shading, Frame> frames;
  for (Shading mode : {Shading::kFlat, Shading::kGouraud, Shading::kPhong}) {
    Scene scene;
    Material mm = m;
    mm.shading = mode;
    scene.addMesh(sphere, dmat4(1.0), {mm});
    scene.commit();
    frames[mode] = scene.render(orthoCamera(centroid, 2.4), {sun}, settings(96, 96));
    expectFinite(frames[mode]);
  }
  auto peak = [](const Frame& f) {
    float best = 0;
    for (std::size_t i = 0; i < f.color.size(); i += 3) best = std::max(best, f.color[i]);
    return best;
  };
  auto distinct = [](const Frame& f) {
    std::set<long> values;
    for (std::size_t i = 0; i < f.color.size(); i += 3) values.insert(std::lround(f.color[i] * 1e5));
    return values.size();
  };
  // Phong shading finds the highlight (n = h at the centroid direction):
  // diffuse 0.2 + specular ≈ 1. Gouraud only sees the vertices, where
  // cos^60 of their angle to the centroid is small.
  EXPECT_GT(peak(frames[Shading::kPhong]), 1.1f);
  EXPECT_LT(peak(frames[Shading::kGouraud]), peak(frames[Shading::kPhong]) - 0.4f);
  // Flat: one colour per triangle (40 triangles + background).
  EXPECT_LE(distinct(frames[Shading::kFlat]), sphere.triangleCount() + 1);
  EXPECT_GT(distinct(frames[Shading::kPhong]), 10 * (sphere.triangleCount() + 1));
}

TEST(Render, ForcedShadingOverridesTheMaterial) {
  const mesh::TriMesh sphere = uvSphere(8, 6, 1.0);
  Material m;
  m.shading = Shading::kPhong;
  Scene scene;
  scene.addMesh(sphere, dmat4(1.0), {m});
  scene.commit();
  Settings st = settings(64, 64);
  st.shading = Shading::kFlat;
  st.forceShading = true;
  const Frame flat = scene.render(orthoCamera({0.3, 0.4, 1}, 2.4), {defaultSun()}, st);
  std::set<long> values;
  for (std::size_t i = 0; i < flat.color.size(); i += 3) values.insert(std::lround(flat.color[i] * 1e5));
  EXPECT_LE(values.size(), sphere.triangleCount() + 1);
}

// --- Textures (ray differentials; the texture filters are in texture_test) --

// A texture that shows the mip level a trilinear lookup would use.
class LodProbe : public Texture {
 public:
  vec3 eval(const TexCoord& t, Filter) const override {
    return vec3(ImageTexture::lodOf(t.dx, t.dy, 1024, 1024));
  }
};

TEST(Texture, MipLevelOnARecedingPlaneRisesWithDistanceAsTheFootprintPredicts) {
  Scene scene;
  Material m = textured(std::make_shared<LodProbe>());
  m.mapping = Mapping::kPlanar;  // u = x, v = −z: 1024 texels per world unit
  scene.addMesh(quad(1000), dmat4(1.0), {m});
  scene.commit();
  Camera cam;
  cam.position = {0, 1, 0};
  cam.lookAt = {0, 1 - std::tan(10 * kPi / 180), -1};  // 10° down
  cam.fov = 40;
  const int W = 64, H = 64;
  const Frame f = scene.render(cam, {}, flat(W, H));
  const double halfH = std::tan(20 * kPi / 180), pixel = 2 * halfH / H;
  double previous = -1e9;
  int checked = 0;
  for (int j = H - 1; j >= 0; --j) {
    // The ray through the centre column of row j, its depression angle and
    // the footprint of one pixel on the ground, along and across the view.
    const double y = (1 - 2 * (j + 0.5) / H) * halfH;
    const double phi = 10 * kPi / 180 - std::atan(y);
    if (phi < 2 * kPi / 180) continue;  // near the horizon the differentials are far from linear
    const double dist = 1 / std::sin(phi);
    // A step of one pixel on the image plane turns the ray by pixel/(1 + y²)
    // vertically and pixel/√(1 + y²) sideways (centre column).
    const double along = dist * pixel / ((1 + y * y) * std::sin(phi)),
                 across = dist * pixel / std::sqrt(1 + y * y);
    const double predicted = std::log2(std::max(along, across) * 1024);
    const double got = pixel == 0 ? 0 : double(f.color[3 * (std::size_t(j) * W + W / 2)]);
    EXPECT_NEAR(got, predicted, 0.03) << "row " << j;
    EXPECT_GT(got, previous);
    previous = got;
    ++checked;
  }
  EXPECT_GT(checked, 30);
}

// --- Bump maps --------------------------------------------------------------

TEST(RayTrace, BumpMappedPlaneHasTheAnalyticGradientsNormal) {
  const double A = 0.05, L = 0.7;
  auto h = [=](double u, double v) { return A * std::sin(2 * kPi * u / L) * std::cos(2 * kPi * v / L); };
  Material m;
  m.bump =
      std::make_shared<ProceduralTexture>([=](const TexCoord& t) { return vec3(float(h(t.uv.x, t.uv.y))); });
  m.mapping = Mapping::kPlanar;  // u = x, v = −z
  Scene scene;
  scene.addMesh(quad(5), dmat4(1.0), {m});
  scene.commit();
  Settings st = flat(48, 48);
  st.aovNormal = true;
  const double height = 3;
  const Frame f = scene.render(ortho({0, 1, 0}, height, {0, 0, -1}), {}, st);
  double worst = 0;
  for (int j = 0; j < 48; ++j)
    for (int i = 0; i < 48; ++i) {
      const double x = (2 * (i + 0.5) / 48 - 1) * height / 2, z = -(1 - 2 * (j + 0.5) / 48) * height / 2;
      const double u = x, v = -z, e = 1e-6;
      const double hx = (h(u + e, v) - h(u - e, v)) / (2 * e), hz = -(h(u, v + e) - h(u, v - e)) / (2 * e);
      const dvec3 expected = glm::normalize(dvec3(-hx, 1, -hz));
      const std::size_t k = 3 * (std::size_t(j) * 48 + std::size_t(i));
      worst = std::max(worst, glm::length(dvec3(f.normal[k], f.normal[k + 1], f.normal[k + 2]) - expected));
    }
  EXPECT_LT(worst, 1e-3);
}

}  // namespace
}  // namespace proc::render
