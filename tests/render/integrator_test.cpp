// The render loop: packets, threads and determinism, AOVs, the standard
// error of antialiasing, Whitted reflection and refraction (Snell, total
// internal reflection, the depth limit, over), the environment for misses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "fixtures.hpp"
#include "proc/core/parallel.hpp"
#include "proc/core/rng.hpp"
#include "proc/render/renderer.hpp"
#include "proc/render/texture.hpp"

namespace proc::render {
namespace {

using test::flat;
using test::kPi;
using test::ortho;
using test::orthoCamera;
using test::pixel;
using test::quad;
using test::settings;
using test::uvSphere;
using test::viewPlane;

// A glass slab between y = 0 and y = 1: two large faces with outward normals.
void addSlab(Scene& scene, float ior) {
  Material glass;
  glass.transmissive = vec3(1.0f);
  glass.ior = ior;
  scene.addMesh(quad(100), glm::translate(dmat4(1.0), dvec3(0, 1, 0)), {glass});
  scene.addMesh(quad(100), makeTransform(dvec3(0), dvec3(180, 0, 0), dvec3(1)), {glass});
}

// --- Pipeline properties ----------------------------------------------------

TEST(Render, PacketsAndSingleRaysAndThreadCountsGiveTheSameImage) {
  Scene scene;
  scene.addMesh(uvSphere(16, 12, 1.0), dmat4(1.0));
  scene.addMesh(quad(4, {0, -1, 0}), dmat4(1.0));
  scene.commit();
  Camera cam;
  cam.position = {2, 2, 4};
  Settings st = settings(70, 50);  // not a multiple of the 16-pixel tiles or 4×4 packets
  st.spp = 4;
  const Frame a = scene.render(cam, {defaultSun()}, st);
  st.packets = false;
  const Frame b = scene.render(cam, {defaultSun()}, st);
  EXPECT_EQ(a.color, b.color);
}

TEST(Render, OneAndTwoThreadsGiveTheSameImage) {
  Scene scene;
  scene.addMesh(uvSphere(16, 12, 1.0), dmat4(1.0));
  scene.addMesh(quad(4, {0, -1, 0}), dmat4(1.0));
  scene.commit();
  Camera cam;
  cam.position = {2, 2, 4};
  Settings st = settings(70, 50);
  st.spp = 4;
  Frame one, two;
  withThreads(1, [&] { one = scene.render(cam, {defaultSun()}, st); });
  withThreads(2, [&] { two = scene.render(cam, {defaultSun()}, st); });
  EXPECT_EQ(one.color, two.color);
}

TEST(Render, AovsOnlyWhenAskedAndConsistent) {
  Scene scene;
  scene.addSpheres({glm::dvec4(0, 0, 0, 1)}, dmat4(1.0), Material{});
  scene.commit();
  Settings st = settings(32, 32);
  const Frame plain = scene.render(orthoCamera({0, 0, 1}, 2.2), {defaultSun()}, st);
  EXPECT_TRUE(plain.depth.empty() && plain.normal.empty() && plain.id.empty());
  st.aovDepth = st.aovNormal = st.aovId = true;
  const Frame f = scene.render(orthoCamera({0, 0, 1}, 2.2), {defaultSun()}, st);
  ASSERT_EQ(f.depth.size(), 32u * 32u);
  // Centre pixel: the camera plane is 10 from the origin, the sphere's front at z = 1.
  const std::size_t c = 16 * 32 + 16;
  const dvec2 q = viewPlane(16, 16, 32, 32, 2.2);
  const double z = std::sqrt(1 - q.x * q.x - q.y * q.y);
  EXPECT_NEAR(f.depth[c], 10.0 - z, 1e-5);
  EXPECT_NEAR(f.normal[3 * c + 2], z, 1e-5);
  EXPECT_EQ(f.id[c], 0.0f);
  EXPECT_EQ(f.id[0], -1.0f);
  EXPECT_TRUE(std::isinf(f.depth[0]));
}

TEST(Render, StandardErrorFallsWithSamples) {
  Scene scene;
  scene.addSpheres({glm::dvec4(0, 0, 0, 1)}, dmat4(1.0), Material{});
  scene.commit();
  double previous = 1e9;
  for (int spp : {4, 16, 64}) {
    Stats stats;
    Settings st = settings(48, 48);
    st.spp = spp;
    scene.render(orthoCamera({0, 0, 1}, 2.2), {defaultSun()}, st, &stats);
    const double e = stats.metric("aa_standard_error");
    EXPECT_GT(e, 0);
    EXPECT_LT(e, previous);
    previous = e;
  }
}

// The reported standard error is calibrated: within ±30% of the luminance
// RMSE the render actually has against a 256-spp render (independent
// samples: each spp has its own strata; the reference's own error, small,
// taken out in quadrature). The scene has what anti-aliasing
// and sampling meet in practice: silhouettes, a shadow edge, a soft shadow
// from an area light, highlights.
TEST(Render, StandardErrorIsWithin30PercentOfTheMeasuredError) {
  Scene scene;
  Material shiny;
  shiny.specular = vec3(0.6f);
  shiny.shininess = 40;
  scene.addMesh(uvSphere(24, 16, 1.0), dmat4(1.0), {shiny});
  scene.addSpheres({glm::dvec4(1.6, -0.4, 0.8, 0.5)}, dmat4(1.0), Material{});
  scene.addMesh(quad(6, {0, -1, 0}), dmat4(1.0));
  scene.commit();
  Camera cam;
  cam.position = {2.5, 2, 5};
  cam.lookAt = {0, -0.3, 0};
  Light area;
  area.type = LightType::kSphere;
  area.position = {-3, 5, 3};
  area.radius = 0.8;
  area.samples = 4;
  Settings st = settings(96, 64);
  st.globalAmbient = vec3(0.1f);
  auto lum = [](const Frame& f, std::size_t i) {
    return 0.2126 * f.color[3 * i] + 0.7152 * f.color[3 * i + 1] + 0.0722 * f.color[3 * i + 2];
  };
  st.spp = 256;
  Stats refStats;
  const Frame ref = scene.render(cam, {area, defaultSun()}, st, &refStats);
  // The reference's own error adds in quadrature (independent samples).
  const double refError = refStats.metric("aa_standard_error");
  for (int spp : {4, 16, 64}) {
    st.spp = spp;
    Stats stats;
    const Frame f = scene.render(cam, {area, defaultSun()}, st, &stats);
    double acc = 0;
    const std::size_t n = f.color.size() / 3;
    for (std::size_t i = 0; i < n; ++i) acc += (lum(f, i) - lum(ref, i)) * (lum(f, i) - lum(ref, i));
    const double measured = std::sqrt(std::max(acc / double(n) - refError * refError, 0.0));
    const double reported = stats.metric("aa_standard_error");
    EXPECT_GT(measured, 0) << spp;
    EXPECT_NEAR(reported / measured, 1.0, 0.3)
        << spp << " spp: reported " << reported << ", measured " << measured;
  }
}

// --- Whitted ----------------------------------------------------------------

TEST(RayTrace, GlassSlabDisplacesTheRayAsSnellsLawPredicts) {
  for (double theta : {10.0, 40.0, 70.0}) {
    Scene scene;
    addSlab(scene, 1.5f);
    scene.commit();
    const double ti = theta * kPi / 180, tt = std::asin(std::sin(ti) / 1.5);
    const dvec3 d(std::sin(ti), -std::cos(ti), 0);
    const auto path = scene.followPath({0, 2, 0}, d, 4);
    ASSERT_GE(path.size(), 2u);
    const dvec3 entry(std::tan(ti), 1, 0), exit(std::tan(ti) + std::tan(tt), 0, 0);
    // Points to 1e-4: each new ray starts 256 ulps off the surface (Wächter–Binder).
    EXPECT_NEAR(glm::length(path[0].point - entry), 0, 1e-4) << theta;
    EXPECT_NEAR(glm::length(path[1].point - exit), 0, 1e-4) << theta;
    // Inside: Snell's angle; outside again: parallel to the incoming ray,
    // displaced sideways by t·sin(θi − θt)/cos θt.
    EXPECT_NEAR(std::asin(std::abs(path[0].direction.x)), tt, 1e-5);
    EXPECT_NEAR(glm::length(path[1].direction - d), 0, 1e-5);
    const dvec3 along = exit - dvec3(0, 2, 0);
    const double offset = glm::length(along - glm::dot(along, d) * d);
    EXPECT_NEAR(offset, std::sin(ti - tt) / std::cos(tt), 1e-4) << theta;
  }
}

TEST(RayTrace, TotalInternalReflectionPastTheCriticalAngle) {
  Scene scene;
  addSlab(scene, 1.5f);
  scene.commit();
  const double critical = std::asin(1 / 1.5) * 180 / kPi;  // 41.81°
  for (double theta : {critical - 1, critical + 1, 60.0}) {
    const double t = theta * kPi / 180;
    const auto path = scene.followPath({0, 0.5, 0}, {std::sin(t), -std::cos(t), 0}, 3);
    ASSERT_GE(path.size(), 1u);
    EXPECT_EQ(path[0].totalInternalReflection, theta > critical) << theta;
    if (theta > critical) {
      // Reflected: same angle, going up; then the top face reflects it too.
      EXPECT_NEAR(path[0].direction.y, std::cos(t), 1e-6);
      ASSERT_GE(path.size(), 2u);
      EXPECT_TRUE(path[1].totalInternalReflection);
      EXPECT_NEAR(path[1].point.x, 1.5 * std::tan(t), 1e-4);
    }
  }
}

TEST(RayTrace, OverIsAssociativeInPremultipliedForm) {
  for (int i = 0; i < 1000; ++i) {
    auto random = [&](int k) {
      const float a = float(rng::uniform(9, i, k, 0));
      return Rgba{a * vec3(float(rng::uniform(9, i, k, 1)), float(rng::uniform(9, i, k, 2)),
                           float(rng::uniform(9, i, k, 3))),
                  a};
    };
    const Rgba a = random(0), b = random(1), c = random(2);
    const Rgba l = over(over(a, b), c), r = over(a, over(b, c));
    EXPECT_NEAR(glm::length(l.c - r.c), 0, 1e-6);
    EXPECT_NEAR(l.a, r.a, 1e-6);
  }
}

TEST(RayTrace, TransparentSurfaceIsOverWhatIsBehind) {
  Scene scene;
  Material veil;
  veil.ambient = vec3(1, 0, 0);
  veil.diffuse = vec3(0.0f);
  veil.transmissive = vec3(0.25f);
  veil.ior = 1.0f;
  scene.addMesh(quad(10), dmat4(1.0), {veil});
  scene.commit();
  Settings st = flat(8, 8);
  st.background = vec3(0, 0, 1);
  const Frame f = scene.render(ortho({0, 1, 0}, 4, {0, 0, -1}), {}, st);
  // 0.75 of the surface's red over 0.25 of the blue behind it.
  const vec3 c = pixel(f, 4, 4);
  EXPECT_NEAR(c.x, 0.75, 1e-6);
  EXPECT_NEAR(c.z, 0.25, 1e-6);
}

TEST(RayTrace, RayTrappedBetweenTwoMirrorsStopsAtTheDepthLimit) {
  Scene scene;
  Material mirror;
  mirror.reflective = vec3(1.0f);
  mirror.ambient = vec3(0.01f);
  mirror.diffuse = vec3(0.0f);
  mirror.twoSided = true;
  scene.addMesh(quad(10), glm::translate(dmat4(1.0), dvec3(0, 0, 0)), {mirror});
  scene.addMesh(quad(10), makeTransform(dvec3(0, 1, 0), dvec3(180, 0, 0), dvec3(1)), {mirror});
  scene.commit();
  for (int depth : {0, 8, 64}) {
    Settings st = flat(4, 4);
    st.maxDepth = depth;
    st.minWeight = 0;
    Stats stats;
    // A camera between the mirrors looking straight at the lower one.
    Camera cam = ortho({0, 1, 0}, 1, {0, 0, -1}, {0, 0.5, 0});
    cam.position = dvec3(0, 0.5, 0);
    cam.lookAt = dvec3(0, 0, 0);
    const Frame f = scene.render(cam, {}, st, &stats);
    EXPECT_EQ(stats.count("rays.reflection"), 16 * depth);
    EXPECT_EQ(stats.count("depth_limited"), 16);
    for (float v : f.color) EXPECT_TRUE(std::isfinite(v));
    // Each bounce adds the mirror's own ambient 0.01: depth + 1 surfaces.
    EXPECT_NEAR(pixel(f, 1, 1).x, 0.01 * (depth + 1), 1e-4);
  }
}

TEST(RayTrace, IndexOfRefractionOneDoesNotBendAndTenStaysFinite) {
  {
    Scene scene;
    addSlab(scene, 1.0f);
    scene.commit();
    const dvec3 d = glm::normalize(dvec3(1, -1, 0.3));
    const auto path = scene.followPath({0, 2, 0}, d, 4);
    ASSERT_EQ(path.size(), 2u);
    EXPECT_NEAR(glm::length(path[1].direction - d), 0, 1e-6);
    EXPECT_NEAR(glm::length(path[1].point - (dvec3(0, 2, 0) + 2.0 / -d.y * d)), 0, 1e-4);
  }
  Scene scene;
  addSlab(scene, 10.0f);
  scene.commit();
  const dvec3 d = glm::normalize(dvec3(1, -0.2, 0));
  const auto path = scene.followPath({0, 2, 0}, d, 16);
  ASSERT_EQ(path.size(), 2u);
  for (const auto& v : path) EXPECT_TRUE(std::isfinite(v.point.x) && std::isfinite(v.direction.x));
  // Nearly along the normal inside (sin θt = sin θi / 10), parallel again outside.
  EXPECT_NEAR(std::abs(path[0].direction.x), std::abs(d.x) / 10, 1e-6);
  EXPECT_FALSE(path[1].totalInternalReflection);
  EXPECT_NEAR(glm::length(path[1].direction - d), 0, 1e-4);  // leaving multiplies float error by 10
}

// --- Environment ------------------------------------------------------------

TEST(RayTrace, MirrorSphereReflectsTheEnvironmentMapsKnownDirection) {
  // 64×32 equirectangular map: red within 20° of +X, blue elsewhere.
  std::vector<float> px(64 * 32 * 3);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) {
      const double u = (x + 0.5) / 64, v = 1 - (y + 0.5) / 32;
      const double phi = (u - 0.5) * 2 * kPi, theta = (1 - v) * kPi;  // inverse of the mapping
      const dvec3 d(std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi));
      const bool red = glm::dot(d, dvec3(1, 0, 0)) > std::cos(20 * kPi / 180);
      px[std::size_t((y * 64 + x) * 3)] = red ? 1.0f : 0.0f;
      px[std::size_t((y * 64 + x) * 3 + 2)] = red ? 0.0f : 1.0f;
    }
  Settings st = flat(101, 101);
  st.environment.type = Environment::Type::kImage;
  st.environment.image = std::make_shared<ImageTexture>(64, 32, 3, px);
  st.globalAmbient = vec3(0.0f);
  Material mirror;
  mirror.reflective = vec3(1.0f);
  mirror.diffuse = vec3(0.0f);
  Scene scene;
  scene.addSpheres({glm::dvec4(0, 0, 0, 1)}, dmat4(1.0), mirror);
  scene.commit();
  const Frame f = scene.render(ortho({0, 0, 1}, 2.02), {}, st);
  auto at = [&](double x, double y) {
    const int i = int((x / 1.01 + 1) / 2 * 101), j = int((1 - y / 1.01) / 2 * 101);
    return pixel(f, i, j);
  };
  // n = (v + d)/|v + d| with v = +Z reflects the view into d.
  const double s = std::sqrt(0.5);
  EXPECT_GT(at(s, 0).x, 0.99f);  // reflects +X: red
  EXPECT_LT(at(s, 0).z, 0.01f);
  EXPECT_GT(at(0, s).z, 0.99f);   // reflects +Y: blue
  EXPECT_GT(at(-s, 0).z, 0.99f);  // reflects −X: blue
}

}  // namespace
}  // namespace proc::render
