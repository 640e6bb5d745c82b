// The lighting equation against OpenGL's fixed-function model (ambient,
// diffuse, Phong and Blinn highlights, attenuation, spot cone), shadow rays
// and their geometry, area lights' umbra and penumbra, the terminator fix,
// and self-shadowing far from the origin and at grazing light.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "fixtures.hpp"
#include "proc/core/grid.hpp"
#include "proc/io/image.hpp"
#include "proc/mesh/tri_mesh.hpp"
#include "proc/render/renderer.hpp"

namespace proc::render {
namespace {

using test::expectFinite;
using test::flat;
using test::kPi;
using test::ortho;
using test::orthoCamera;
using test::pixel;
using test::quad;
using test::settings;
using test::uvSphere;
using test::viewPlane;

// --- The lighting equation --------------------------------------------------

class SphereLighting : public ::testing::TestWithParam<Highlight> {};

TEST_P(SphereLighting, OrthographicSphereMatchesTheEquationPerPixelInLinearExr) {
  const Highlight highlight = GetParam();
  Material m;
  m.ambient = vec3(0.3f, 0.2f, 0.1f);
  m.diffuse = vec3(0.5f, 0.6f, 0.7f);
  m.specular = vec3(0.4f);
  m.shininess = 20;
  Scene scene;
  scene.addSpheres({glm::dvec4(0, 0, 0, 1)}, dmat4(1.0), m);
  scene.commit();
  Light sun;
  const dvec3 l = glm::normalize(dvec3(1, 1, 1));
  sun.direction = -l;
  sun.ambient = vec3(0.2f);
  sun.diffuse = vec3(1.0f);
  sun.specular = vec3(1.0f);
  Settings st = settings(121, 121);
  st.highlight = highlight;
  const double height = 2.2;
  const Frame f = scene.render(orthoCamera({0, 0, 1}, height), {sun}, st);

  // Through the file format the user gets: linear float EXR.
  const std::string path = (std::filesystem::temp_directory_path() / "proc_sphere_lighting.exr").string();
  io::Image img;
  img.width = f.width, img.height = f.height, img.channels = 3;
  img.pixels = f.color;
  io::writeImage(path, img, io::PixelType::kFloat);
  const io::Image back = io::readImage(path);
  std::filesystem::remove(path);
  ASSERT_EQ(back.pixels.size(), f.color.size());

  int compared = 0, worse = 0;
  double worst = 0;
  for (int j = 0; j < f.height; ++j)
    for (int i = 0; i < f.width; ++i) {
      const dvec2 p = viewPlane(i, j, f.width, f.height, height);
      const double rr = p.x * p.x + p.y * p.y;
      if (rr > 1.0) continue;
      const dvec3 n(p.x, p.y, std::sqrt(1.0 - rr));
      if (n.z < 0.1) continue;  // silhouette pixels: the normal is ill-conditioned
      const dvec3 v(0, 0, 1);
      const double ndl = glm::dot(n, l);
      double spec = 0;
      if (ndl > 0) {
        const double s = highlight == Highlight::kPhong ? glm::dot(2.0 * ndl * n - l, v)
                                                        : glm::dot(n, glm::normalize(l + v));
        spec = std::pow(std::max(s, 0.0), 20.0);
      }
      for (int c = 0; c < 3; ++c) {
        const double expected = m.ambient[c] * 0.2 + m.diffuse[c] * std::max(ndl, 0.0) + m.specular[c] * spec;
        const double got =
            back.pixels[3 * (std::size_t(j) * std::size_t(f.width) + std::size_t(i)) + std::size_t(c)];
        worst = std::max(worst, std::abs(got - expected));
        if (std::abs(got - expected) > 1.0 / 255.0) ++worse;
      }
      ++compared;
    }
  EXPECT_GT(compared, 8000);
  EXPECT_EQ(worse, 0) << "worst difference " << worst;
}

INSTANTIATE_TEST_SUITE_P(Highlights, SphereLighting, ::testing::Values(Highlight::kPhong, Highlight::kBlinn));

TEST(Render, PointLightFollowsTheAttenuationLawOverAPlane) {
  Scene scene;
  Material m;
  m.ambient = vec3(0.0f);
  m.diffuse = vec3(1.0f);
  scene.addMesh(quad(10), dmat4(1.0), {m});
  scene.commit();
  Light p;
  p.type = LightType::kPoint;
  p.position = dvec3(0, 2, 0);
  p.constant = 1, p.linear = 0.5, p.quadratic = 0.25;
  const Frame f = scene.render(orthoCamera({0, 1, 0}, 16, {0, 0, -1}), {p}, settings(64, 64));
  double worst = 0;
  for (int j = 0; j < 64; ++j)
    for (int i = 0; i < 64; ++i) {
      const dvec2 q = viewPlane(i, j, 64, 64, 16);
      const dvec3 x(q.x, 0, -q.y);
      const double d = glm::length(p.position - x);
      const double expected = (2.0 / d) / (1 + 0.5 * d + 0.25 * d * d);
      worst = std::max(worst, std::abs(double(pixel(f, i, j).x) - expected) / expected);
    }
  EXPECT_LT(worst, 1e-4);
}

TEST(Render, SpotCutoffAndExponent) {
  Scene scene;
  Material m;
  m.ambient = vec3(1.0f);
  m.diffuse = vec3(1.0f);
  scene.addMesh(quad(10), dmat4(1.0), {m});
  scene.commit();
  Light spot;
  spot.type = LightType::kSpot;
  spot.position = dvec3(0, 2, 0);
  spot.direction = dvec3(0, -1, 0);
  spot.cutoff = 30;
  spot.exponent = 8;
  spot.ambient = vec3(0.1f);
  const Frame f = scene.render(orthoCamera({0, 1, 0}, 8, {0, 0, -1}), {spot}, settings(80, 80));
  int inside = 0, outside = 0;
  double worst = 0;
  for (int j = 0; j < 80; ++j)
    for (int i = 0; i < 80; ++i) {
      const dvec2 q = viewPlane(i, j, 80, 80, 8);
      const dvec3 x(q.x, 0, -q.y);
      const double d = glm::length(spot.position - x);
      const double cosAngle = 2.0 / d;  // between the spot axis and the direction to x
      const double angle = std::acos(cosAngle) * 180 / kPi;
      if (std::abs(angle - 30) < 1.0) continue;  // the cone's edge crosses these pixels
      // OpenGL: spot factor (−l·s)^e inside the cone, 0 outside (ambient too);
      // then ambient + diffuse · (n·l) with n·l = cos as well.
      const double expected = angle < 30 ? std::pow(cosAngle, 8) * (0.1 + cosAngle) : 0.0;
      (angle < 30 ? inside : outside)++;
      worst = std::max(worst, std::abs(double(pixel(f, i, j).x) - expected));
    }
  EXPECT_GT(inside, 300);
  EXPECT_GT(outside, 500);
  EXPECT_LT(worst, 1e-5);
}

TEST(Render, ShadowOfASphereFallsWhereGeometryPutsIt) {
  Scene scene;
  Material m;
  m.ambient = vec3(1.0f);
  m.diffuse = vec3(1.0f);
  scene.addMesh(quad(20), dmat4(1.0), {m});
  const dvec3 c(0, 3, 0);
  scene.addSpheres({glm::dvec4(c, 1.0)}, dmat4(1.0), m);
  scene.commit();
  Light sun;
  const dvec3 l = glm::normalize(dvec3(-1, 1, 0));  // towards the light, 45° up
  sun.direction = -l;
  sun.ambient = vec3(0.25f);
  Settings st = settings(240, 120);
  const double height = 6;
  const Frame f = scene.render(orthoCamera({0, 1, 0}, height, {0, 0, -1}, {1.5, 0, 0}), {sun}, st);
  const double lit = 0.25 + std::sqrt(0.5), dark = 0.25;
  int shadowed = 0, mismatches = 0;
  for (int j = 0; j < st.height; ++j)
    for (int i = 0; i < st.width; ++i) {
      const dvec2 q = viewPlane(i, j, st.width, st.height, height);
      const dvec3 x(1.5 + q.x, 0, -q.y);
      if (glm::length(dvec2(x.x, x.z)) < 1.05) continue;  // the sphere itself, seen from above
      // Distance from the sphere centre to the ray x + t·l.
      const dvec3 cx = c - x;
      const double t = glm::dot(cx, l);
      const double dist = glm::length(cx - t * l);
      if (std::abs(dist - 1.0) < 0.04) continue;  // pixels the shadow edge crosses
      const bool inShadow = dist < 1.0 && t > 0;
      const double expected = inShadow ? dark : lit;
      shadowed += inShadow;
      if (std::abs(double(pixel(f, i, j).x) - expected) > 1e-4) ++mismatches;
    }
  EXPECT_GT(shadowed, 1000);
  EXPECT_EQ(mismatches, 0);
}

// The same scene scaled by 1e-6, 1e-3, 1, 1e3 and 1e6 (geometry, camera and
// all): the shadow mask is the analytic one at every scale. With a fixed
// offset near the origin (1/65536 world units) the 1e-6 scene had no shadow
// at all (215 shadowed pixels → 0) and shadows moved from 1e-4 on.
class ScaledShadow : public ::testing::TestWithParam<double> {};

TEST_P(ScaledShadow, ShadowMaskIsTheAnalyticOneAtEveryScale) {
  const double k = GetParam();
  Scene scene;
  Material m;
  m.ambient = vec3(1.0f);
  m.diffuse = vec3(1.0f);
  scene.addMesh(quad(20 * k), dmat4(1.0), {m});
  const dvec3 c = k * dvec3(0, 3, 0);
  scene.addSpheres({glm::dvec4(c, k)}, dmat4(1.0), m);
  scene.commit();
  Light sun;
  const dvec3 l = glm::normalize(dvec3(-1, 1, 0));
  sun.direction = -l;
  sun.ambient = vec3(0.25f);
  Settings st = settings(120, 60);
  const double height = 6 * k;
  const Frame f =
      scene.render(orthoCamera({0, 1, 0}, height, {0, 0, -1}, k * dvec3(1.5, 0, 0), 10 * k), {sun}, st);
  const double lit = 0.25 + std::sqrt(0.5), dark = 0.25;
  int shadowed = 0, mismatches = 0;
  for (int j = 0; j < st.height; ++j)
    for (int i = 0; i < st.width; ++i) {
      const dvec2 q = viewPlane(i, j, st.width, st.height, 6.0);  // in units of k
      const dvec3 x(1.5 + q.x, 0, -q.y);
      if (glm::length(dvec2(x.x, x.z)) < 1.05) continue;
      const dvec3 cx = dvec3(0, 3, 0) - x;
      const double t = glm::dot(cx, l);
      const double dist = glm::length(cx - t * l);
      if (std::abs(dist - 1.0) < 0.06) continue;
      const bool inShadow = dist < 1.0 && t > 0;
      shadowed += inShadow;
      if (std::abs(double(pixel(f, i, j).x) - (inShadow ? dark : lit)) > 1e-4) ++mismatches;
    }
  EXPECT_GT(shadowed, 200);
  EXPECT_EQ(mismatches, 0) << "scale " << k;
}

INSTANTIATE_TEST_SUITE_P(Scales, ScaledShadow, ::testing::Values(1e-6, 1e-4, 1e-3, 1.0, 1e3, 1e6));

TEST(Render, NoShadowRaysForLightsThatCastNone) {
  Scene scene;
  scene.addMesh(quad(4), dmat4(1.0));
  scene.commit();
  Light a = defaultSun(), b = defaultSun();
  b.shadows = false;
  Stats with, without;
  scene.render(orthoCamera({0, 1, 0.2}, 6), {a, b}, settings(32, 32), &with);
  scene.render(orthoCamera({0, 1, 0.2}, 6), {b, b}, settings(32, 32), &without);
  EXPECT_EQ(with.count("rays.shadow"), 32 * 32);  // one light casts: one ray per lit pixel
  EXPECT_EQ(without.count("rays.shadow"), 0);
}

TEST(Render, ShininessZeroAndTenThousandStayFinite) {
  for (float shininess : {0.0f, 10000.0f}) {
    Material m;
    m.specular = vec3(1.0f);
    m.shininess = shininess;
    Scene scene;
    scene.addSpheres({glm::dvec4(0, 0, 0, 1)}, dmat4(1.0), m);
    scene.commit();
    Stats stats;
    for (Highlight h : {Highlight::kPhong, Highlight::kBlinn}) {
      Settings st = settings(48, 48);
      st.highlight = h;
      const Frame f = scene.render(orthoCamera({0, 0, 1}, 2.2), {defaultSun()}, st, &stats);
      expectFinite(f);
      EXPECT_EQ(stats.count("nan_samples"), 0);
    }
  }
}

// --- Self-shadowing ---------------------------------------------------------

// Pixels darker with shadows than without: a lit convex or flat surface
// casts no shadow on itself, so every such pixel is a self-shadowing error.
std::int64_t selfShadowed(Scene& scene, const Camera& cam, const Light& light, int size = 96) {
  Settings st = settings(size, size);
  st.globalAmbient = vec3(0.1f);
  const Frame with = scene.render(cam, {light}, st);
  st.shadows = false;
  const Frame without = scene.render(cam, {light}, st);
  expectFinite(with);
  std::int64_t n = 0;
  for (std::size_t i = 0; i < with.color.size(); ++i) n += with.color[i] < without.color[i] - 1e-6f;
  return n;
}

struct Extent {
  double size;
  double offset;
};

class NoSelfShadow : public ::testing::TestWithParam<Extent> {};

TEST_P(NoSelfShadow, LitPlaneAsMeshAndGridAtGrazingLight) {
  const auto [size, offset] = GetParam();
  const dvec3 o(offset, 0, offset);
  for (double elevation : {45.0, 0.5}) {
    const double e = elevation * kPi / 180;
    Light sun;
    sun.direction = -dvec3(std::cos(e) * 0.6, std::sin(e), std::cos(e) * 0.8);
    {
      Scene scene;
      scene.addMesh(quad(size / 2, o), dmat4(1.0));
      scene.commit();
      Camera cam;
      cam.position = o + dvec3(0.3, 0.6, 0.9) * size;
      cam.lookAt = o;
      EXPECT_EQ(selfShadowed(scene, cam, sun), 0)
          << "mesh, size " << size << ", offset " << offset << ", elevation " << elevation;
    }
    {
      Grid<float> g(65, 65, 0.0f, size / 64);
      g.setOrigin({offset - size / 2, offset - size / 2});
      Scene scene;
      scene.addHeightfield(std::move(g), 1.0, dmat4(1.0), Material{});
      scene.commit();
      Camera cam;
      cam.position = o + dvec3(0.3, 0.6, 0.9) * size;
      cam.lookAt = o;
      EXPECT_EQ(selfShadowed(scene, cam, sun), 0)
          << "grid, size " << size << ", offset " << offset << ", elevation " << elevation;
    }
  }
}

TEST_P(NoSelfShadow, ConvexParaboloidAsMeshAndGrid) {
  const auto [size, offset] = GetParam();
  // y = −(x² + z²)/size: a cap, convex, slope up to 1 at the rim.
  const int n = 49;
  Grid<float> g(n, n, size / (n - 1));
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double px = (x - (n - 1) / 2.0) * size / (n - 1), pz = (y - (n - 1) / 2.0) * size / (n - 1);
      g(x, y) = float(-(px * px + pz * pz) / size);
    }
  g.setOrigin({offset - size / 2, offset - size / 2});
  const dvec3 o(offset, 0, offset);
  Light sun;
  sun.direction = -glm::normalize(dvec3(0.5, 0.6, 0.2));
  Camera cam;
  cam.position = o + dvec3(0.2, 0.9, 0.6) * size;
  cam.lookAt = o + dvec3(0, -size / 8, 0);
  {
    Scene scene;
    scene.addHeightfield(g, 1.0, dmat4(1.0), Material{});
    scene.commit();
    EXPECT_EQ(selfShadowed(scene, cam, sun, 128), 0) << "grid, size " << size << ", offset " << offset;
  }
  {
    // The same surface as a mesh with smooth (analytic) normals: the shadow
    // terminator case.
    mesh::TriMesh m;
    m.origin = dvec3(offset - size / 2, 0, offset - size / 2);
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const double lx = x * size / (n - 1), lz = y * size / (n - 1);
        const double px = lx - size / 2, pz = lz - size / 2;
        m.positions.push_back(vec3(float(lx), g(x, y), float(lz)));
        m.normals.push_back(vec3(glm::normalize(dvec3(2 * px / size, 1, 2 * pz / size))));
      }
    for (int y = 0; y + 1 < n; ++y)
      for (int x = 0; x + 1 < n; ++x) {
        const std::uint32_t a = std::uint32_t(y * n + x), b = a + 1, c = a + std::uint32_t(n), d = c + 1;
        m.indices.insert(m.indices.end(), {a, c, b, b, c, d});
      }
    Scene scene;
    scene.addMesh(std::move(m), dmat4(1.0));
    scene.commit();
    EXPECT_EQ(selfShadowed(scene, cam, sun, 128), 0) << "mesh, size " << size << ", offset " << offset;
  }
}

TEST(Render, TerminatorFixRemovesSelfShadowOfACoarseSmoothSphere) {
  // A coarse sphere with smooth normals, lit from the side: near the
  // terminator the facets face away from the light while the interpolated
  // normals still face it, and plain offsets shadow those pixels.
  Scene scene;
  scene.addMesh(uvSphere(10, 7, 1.0), dmat4(1.0));
  scene.commit();
  Light sun;
  sun.direction = -glm::normalize(dvec3(1, 0.2, 0.1));
  const Camera cam = orthoCamera({0.1, 0.2, 1}, 2.4);
  auto count = [&](bool fix) {
    Settings st = settings(128, 128);
    st.globalAmbient = vec3(0.1f);
    st.terminatorFix = fix;
    const Frame with = scene.render(cam, {sun}, st);
    st.shadows = false;
    const Frame without = scene.render(cam, {sun}, st);
    std::int64_t n = 0;
    for (std::size_t i = 0; i < with.color.size(); i += 3) n += with.color[i] < without.color[i] - 1e-6f;
    return n;
  };
  const std::int64_t plain = count(false), fixed = count(true);
  EXPECT_GT(plain, 50) << "the artefact this fixes should be there without the fix";
  EXPECT_EQ(fixed, 0);
  std::printf("terminator: %lld self-shadowed pixels without the fix, %lld with\n", (long long)plain,
              (long long)fixed);
}

INSTANTIATE_TEST_SUITE_P(Extents, NoSelfShadow,
                         ::testing::Values(Extent{1, 0}, Extent{1e4, 0}, Extent{1e6, 0}, Extent{1, 1e6},
                                           Extent{1e4, 1e6}),
                         [](const auto& p) {
                           return "size" + std::to_string(int(std::log10(p.param.size))) + "_offset" +
                                  std::to_string(int(p.param.offset > 0 ? std::log10(p.param.offset) : 0));
                         });

// --- Soft shadows -----------------------------------------------------------

TEST(RayTrace, SphereLightGivesUmbraAndPenumbraWhereGeometryPutsThem) {
  Scene scene;
  Material ground;
  ground.ambient = vec3(0.0f);
  ground.diffuse = vec3(1.0f);
  scene.addMesh(quad(50), dmat4(1.0), {ground});
  Material blocker;
  blocker.diffuse = vec3(0.0f);
  scene.addMesh(quad(2), glm::translate(dmat4(1.0), dvec3(0, 5, 0)), {blocker});
  scene.commit();
  Light l;
  l.type = LightType::kSphere;
  l.position = {0, 10, 0};
  l.radius = 1;
  l.samples = 64;
  Settings st = flat(161, 1);
  st.globalAmbient = vec3(0.0f);
  // One row along +X from below the centre: umbra to |x| < 3, penumbra to 5.
  Camera cam = ortho({0, 1, 0}, 1, {0, 0, -1}, {8, 0, 0});
  cam.height = 16.0 / 161;
  const double width = 16;
  const Frame f = scene.render(cam, {l}, st);
  Settings lit = st;
  lit.shadows = false;
  const Frame g = scene.render(cam, {l}, lit);
  int umbra = 0, penumbra = 0, full = 0;
  for (int i = 0; i < 161; ++i) {
    const double x = 8 + (2 * (i + 0.5) / 161 - 1) * width / 2;
    const float v = pixel(f, i, 0).x, unshadowed = pixel(g, i, 0).x;
    if (x < 2.7) {
      EXPECT_EQ(v, 0.0f) << x;
      ++umbra;
    } else if (x > 3.3 && x < 4.7) {
      EXPECT_GT(v, 0.0f) << x;
      EXPECT_LT(v, unshadowed) << x;
      ++penumbra;
    } else if (x > 5.3) {
      EXPECT_EQ(v, unshadowed) << x;
      ++full;
    }
  }
  EXPECT_GT(umbra, 10);
  EXPECT_GT(penumbra, 10);
  EXPECT_GT(full, 10);
}

}  // namespace
}  // namespace proc::render
