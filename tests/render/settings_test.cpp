// validate() of settings, lights, materials and cameras.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "fixtures.hpp"
#include "proc/core/error.hpp"
#include "proc/render/renderer.hpp"

namespace proc::render {
namespace {

using test::orthoCamera;
using test::settings;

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

}  // namespace
}  // namespace proc::render
