// validate() of settings, lights, materials and cameras; the enum names;
// makeTransform against hand-worked points; frameBounds against the frustum
// it promises.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "fixtures.hpp"
#include "proc/core/error.hpp"
#include "proc/render/renderer.hpp"

namespace proc::render {
namespace {

using test::kPi;
using test::orthoCamera;
using test::settings;

dvec3 apply(const dmat4& m, const dvec3& p) { return dvec3(m * glm::dvec4(p, 1.0)); }

// Where the camera's pinhole projection puts p: (x, y) in units of the
// half-width and half-height of the frame (inside: both in −1 … 1), and the
// depth in front of the camera.
struct Projected {
  double x, y, depth;
};
Projected project(const Camera& c, double aspect, const dvec3& p) {
  const dvec3 w = glm::normalize(c.position - c.lookAt);  // towards the camera
  const dvec3 u = glm::normalize(glm::cross(c.up, w)), v = glm::cross(w, u);
  const dvec3 d = p - c.position;
  const double depth = -glm::dot(d, w), tanH = std::tan(c.fov * kPi / 360);
  return {glm::dot(d, u) / depth / (tanH * aspect), glm::dot(d, v) / depth / tanH, depth};
}

TEST(Render, BadSettingsAndLightsAreRefused) {
  Scene scene;
  scene.addSpheres({glm::dvec4(0, 0, 0, 1)}, dmat4(1.0), Material{});
  scene.commit();
  Settings st = settings(16, 16);
  st.spp = 3;
  EXPECT_THROW(scene.render(orthoCamera({0, 0, 1}, 2), {}, st), Error);
  st.spp = 1;
  Light l;
  l.type = LightType::kPoint;
  l.constant = l.linear = l.quadratic = 0;
  EXPECT_THROW(scene.render(orthoCamera({0, 0, 1}, 2), {l}, st), Error);
  Camera c;
  c.up = dvec3(0, 0, 1);  // parallel to the view direction
  EXPECT_THROW(scene.render(c, {}, st), Error);
  Scene bad;
  EXPECT_THROW(bad.addSpheres({glm::dvec4(0, 0, 0, 1)}, glm::scale(dmat4(1.0), dvec3(0.0)), Material{}),
               Error);
  Material m;
  m.shininess = 20000;
  EXPECT_THROW(bad.addSpheres({glm::dvec4(0, 0, 0, 1)}, dmat4(1.0), m), Error);
}

TEST(RayTrace, BadMaterialsAndAreaLightsAreRefused) {
  Scene scene;
  Material m;
  m.ior = 0.5f;
  EXPECT_THROW(scene.addSpheres({glm::dvec4(0, 0, 0, 1)}, dmat4(1.0), m), Error);
  m.ior = 11;
  EXPECT_THROW(scene.addSpheres({glm::dvec4(0, 0, 0, 1)}, dmat4(1.0), m), Error);
  Light l;
  l.type = LightType::kRect;
  l.edgeU = l.edgeV = dvec3(1, 0, 0);
  EXPECT_THROW(validate(l), Error);
  l.type = LightType::kSphere;
  l.samples = 10;
  EXPECT_THROW(validate(l), Error);
  Settings st;
  st.maxDepth = 65;
  EXPECT_THROW(validate(st), Error);
}

// --- makeTransform ------------------------------------------------------------

TEST(Settings, MakeTransformTranslatesRotatesAndScalesAsHandWorked) {
  const dvec3 x(1, 0, 0);
  auto expectAt = [](const dvec3& got, const dvec3& want) {
    EXPECT_NEAR(glm::length(got - want), 0, 1e-12) << got.x << " " << got.y << " " << got.z;
  };
  // Translation only.
  expectAt(apply(makeTransform({1, 2, 3}, dvec3(0), dvec3(1)), x), {2, 2, 3});
  // Right-handed rotations by 90°: X→Y about Z, Z→X about Y, Y→Z about X.
  expectAt(apply(makeTransform(dvec3(0), {0, 0, 90}, dvec3(1)), x), {0, 1, 0});
  expectAt(apply(makeTransform(dvec3(0), {0, 90, 0}, dvec3(1)), {0, 0, 1}), {1, 0, 0});
  expectAt(apply(makeTransform(dvec3(0), {90, 0, 0}, dvec3(1)), {0, 1, 0}), {0, 0, 1});
  // Per-axis scale.
  expectAt(apply(makeTransform(dvec3(0), dvec3(0), {2, 3, 4}), {1, 1, 1}), {2, 3, 4});
  // All three: scale first, then rotate, then translate:
  // (1,0,0) ×2 → (2,0,0), 90° about Z → (0,2,0), + (1,2,3) → (1,4,3).
  expectAt(apply(makeTransform({1, 2, 3}, {0, 0, 90}, dvec3(2)), x), {1, 4, 3});
  // Euler angles applied X first: +Y turns to +Z about X, then stays on Z
  // (Z first would have turned it to −X and X would have kept it there).
  expectAt(apply(makeTransform(dvec3(0), {90, 0, 90}, dvec3(1)), {0, 1, 0}), {0, 0, 1});
  // A rotation keeps lengths whatever the angles.
  const dmat4 r = makeTransform(dvec3(0), {17, -52, 133}, dvec3(1));
  EXPECT_NEAR(glm::length(apply(r, {0.3, -0.4, 1.2})), glm::length(dvec3(0.3, -0.4, 1.2)), 1e-12);
}

// --- frameBounds --------------------------------------------------------------

TEST(Settings, FrameBoundsFitsAllCornersAndLooksAtTheCentre) {
  for (double aspect : {1.5, 0.5}) {
    Bounds b;
    b.lo = {10, -2, 5};
    b.hi = {14, 3, 6};
    b.empty = false;
    const Camera c = frameBounds(b, aspect);
    EXPECT_NO_THROW(validate(c));
    EXPECT_FALSE(c.orthographic);
    EXPECT_EQ(c.fov, 35.0);
    // The centre is on the view axis.
    const dvec3 centre(12, 0.5, 5.5);
    const Projected pc = project(c, aspect, centre);
    EXPECT_NEAR(pc.x, 0, 1e-12);
    EXPECT_NEAR(pc.y, 0, 1e-12);
    EXPECT_GT(pc.depth, 0);
    // The three-quarter view: from 25° above the horizon, 35° from +Z towards +X.
    const dvec3 w = glm::normalize(c.position - centre);
    EXPECT_NEAR(std::asin(w.y) * 180 / kPi, 25, 1e-9);
    EXPECT_NEAR(std::atan2(w.x, w.z) * 180 / kPi, 35, 1e-9);
    // Every corner in front of the camera and inside the frame, and the
    // tightest one close to its edge (the distance has only a 5% margin).
    double widest = 0;
    for (int k = 0; k < 8; ++k) {
      const dvec3 p((k & 1) ? b.hi.x : b.lo.x, (k & 2) ? b.hi.y : b.lo.y, (k & 4) ? b.hi.z : b.lo.z);
      const Projected q = project(c, aspect, p);
      EXPECT_GT(q.depth, 0) << k;
      EXPECT_LE(std::abs(q.x), 1.0) << "corner " << k << ", aspect " << aspect;
      EXPECT_LE(std::abs(q.y), 1.0) << "corner " << k << ", aspect " << aspect;
      widest = std::max({widest, std::abs(q.x), std::abs(q.y)});
    }
    EXPECT_GT(widest, 0.85) << aspect;
  }
}

// --- validate ---------------------------------------------------------------

TEST(Settings, ValidateRefusesZeroLightDirectionNonSquareSppAndFov180) {
  Light sun;
  EXPECT_NO_THROW(validate(sun));
  sun.direction = dvec3(0);
  EXPECT_THROW(validate(sun), Error);
  Light spot;
  spot.type = LightType::kSpot;
  spot.direction = dvec3(0);
  EXPECT_THROW(validate(spot), Error);
  // A point light has no direction to check.
  Light point;
  point.type = LightType::kPoint;
  point.direction = dvec3(0);
  EXPECT_NO_THROW(validate(point));

  Settings st;
  for (int spp : {1, 4, 9, 16, 4096}) {
    st.spp = spp;
    EXPECT_NO_THROW(validate(st)) << spp;
  }
  for (int spp : {0, -4, 2, 3, 8, 4097, 5000}) {
    st.spp = spp;
    EXPECT_THROW(validate(st), Error) << spp;
  }
  st.spp = 3;
  try {
    validate(st);
    ADD_FAILURE() << "spp 3 accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("spp 3"), std::string::npos) << e.what();
  }

  Camera cam;
  EXPECT_NO_THROW(validate(cam));
  for (double fov : {180.0, 0.0, -10.0, 270.0}) {
    cam.fov = fov;
    EXPECT_THROW(validate(cam), Error) << fov;
  }
  cam.fov = 179.0;
  EXPECT_NO_THROW(validate(cam));
  // The field of view is a perspective setting: an orthographic camera ignores it.
  cam.fov = 180.0;
  cam.orthographic = true;
  EXPECT_NO_THROW(validate(cam));
}

TEST(Settings, EveryEnumNameParsesBackToItsValue) {
  for (Shading v : {Shading::kFlat, Shading::kGouraud, Shading::kPhong})
    EXPECT_EQ(parseShading(shadingName(v)), v);
  for (Highlight v : {Highlight::kPhong, Highlight::kBlinn}) EXPECT_EQ(parseHighlight(highlightName(v)), v);
  for (LightType v :
       {LightType::kDirectional, LightType::kPoint, LightType::kSpot, LightType::kSphere, LightType::kRect})
    EXPECT_EQ(parseLightType(lightTypeName(v)), v);
  for (Mapping v : {Mapping::kUv, Mapping::kPlanar, Mapping::kSpherical, Mapping::kCylindrical})
    EXPECT_EQ(parseMapping(mappingName(v)), v);
  for (BuildQuality v : {BuildQuality::kLow, BuildQuality::kMedium, BuildQuality::kHigh})
    EXPECT_EQ(parseBuildQuality(buildQualityName(v)), v);
  EXPECT_EQ(parseShading("smooth"), std::nullopt);
  EXPECT_EQ(parseLightType(""), std::nullopt);
}

}  // namespace
}  // namespace proc::render
