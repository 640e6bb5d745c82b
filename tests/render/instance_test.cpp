// Instances: a prototype placed by transforms renders as the same object
// copied to those places (meshes, spheres, curves; rotations, non-uniform
// scales, tints, textures by projection), shares one BVH, and keeps its
// precision far from the origin.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "fixtures.hpp"
#include "proc/core/error.hpp"
#include "proc/mesh/curve_set.hpp"
#include "proc/render/renderer.hpp"
#include "proc/render/texture.hpp"

namespace proc::render {
namespace {

using test::pixel;
using test::uvSphere;

// The fraction of pixels whose colours differ by more than `tol` in a channel.
double differing(const Frame& a, const Frame& b, float tol) {
  EXPECT_EQ(a.color.size(), b.color.size());
  std::size_t bad = 0;
  for (std::size_t i = 0; i < a.color.size(); i += 3)
    for (int c = 0; c < 3; ++c)
      if (std::abs(a.color[i + std::size_t(c)] - b.color[i + std::size_t(c)]) > tol) {
        ++bad;
        break;
      }
  return double(bad) / double(a.color.size() / 3);
}

Camera view(dvec3 at, double distance) {
  Camera c;
  c.position = at + distance * glm::normalize(dvec3(0.6, 0.5, 1.0));
  c.lookAt = at;
  c.fov = 40;
  return c;
}

// Five placements; non-uniform scales unless `uniform` (a copied sphere or
// curve keeps a round section, an instanced one is scaled as a whole).
std::vector<dmat4> placements(dvec3 base, bool uniform) {
  std::vector<dmat4> out;
  for (int i = 0; i < 5; ++i)
    out.push_back(makeTransform(
        base + dvec3(2.5 * (i - 2), 0.3 * i, -1.5 * (i % 2)), dvec3(10.0 * i, 37.0 * i, -5.0 * i),
        uniform ? dvec3(0.6 + 0.2 * i) : dvec3(0.6 + 0.2 * i, 1.0 + 0.15 * (i % 3), 0.8 + 0.1 * i)));
  return out;
}

Material shiny() {
  Material m;
  m.diffuse = vec3(0.7f, 0.5f, 0.3f);
  m.specular = vec3(0.6f);
  m.shininess = 40;
  return m;
}

// One scene with `count` copies of an object, one with the object as a
// prototype and `count` instances; rendered from the same camera.
template <class Add>
void expectSameAsCopies(Add add, dvec3 base, double distance, float tol, double maxDiffering,
                        bool uniform = false) {
  const std::vector<dmat4> where = placements(base, uniform);
  const std::vector<vec3> tints = {vec3(1.0f), vec3(0.5f, 1.0f, 1.0f), vec3(1.0f, 0.3f, 0.8f), vec3(0.9f),
                                   vec3(0.2f, 0.9f, 0.4f)};
  Scene copies, instanced;
  for (std::size_t i = 0; i < where.size(); ++i) add(copies, where[i], tints[i], false);
  const int proto = add(instanced, dmat4(1.0), vec3(1.0f), true);
  instanced.setPrototype(proto);
  for (std::size_t i = 0; i < where.size(); ++i) instanced.addInstance(proto, where[i], tints[i]);
  Stats sc, si;
  copies.commit(BuildQuality::kMedium, &sc);
  instanced.commit(BuildQuality::kMedium, &si);
  EXPECT_EQ(si.count("instances"), 5);
  EXPECT_EQ(si.count("instanced_primitives") * 1,
            sc.count("triangles") + sc.count("spheres") + sc.count("curve_segments"));
  // The bounds agree (the instances' are boxes around moved boxes: no smaller).
  const Bounds bc = copies.bounds(), bi = instanced.bounds();
  for (int k = 0; k < 3; ++k) {
    EXPECT_LE(bi.lo[k], bc.lo[k] + 1e-9);
    EXPECT_GE(bi.hi[k], bc.hi[k] - 1e-9);
  }
  Settings st = test::settings(160, 120);
  st.globalAmbient = vec3(0.2f);
  st.spp = 4;
  const Camera cam = view(base, distance);
  const Frame fc = copies.render(cam, {defaultSun()}, st), fi = instanced.render(cam, {defaultSun()}, st);
  EXPECT_LE(differing(fc, fi, tol), maxDiffering);
  // Something was drawn, in more than one colour (the tints).
  int lit = 0;
  for (std::size_t i = 0; i < fi.color.size(); i += 3) lit += fi.color[i] + fi.color[i + 1] > 0.05f;
  EXPECT_GT(lit, 500);
}

TEST(Instance, MeshesRenderAsCopies) {
  const mesh::TriMesh sphere = uvSphere(24, 16, 0.8);
  expectSameAsCopies(
      [&](Scene& s, const dmat4& T, vec3 tint, bool) {
        Material m = shiny();
        m.diffuse *= tint, m.ambient *= tint;
        return s.addMesh(sphere, T, {m});
      },
      dvec3(0.0), 12.0, 2e-3f, 0.01);
}

TEST(Instance, SpheresAndCurvesRenderAsCopies) {
  expectSameAsCopies(
      [&](Scene& s, const dmat4& T, vec3 tint, bool) {
        Material m = shiny();
        m.diffuse *= tint, m.ambient *= tint;
        return s.addSpheres({glm::dvec4(0.0, 0.0, 0.0, 0.7)}, T, m);
      },
      dvec3(0.0), 12.0, 2e-3f, 0.01, true);
  mesh::CurveSet c;
  for (int i = 0; i <= 8; ++i) {
    c.points.push_back(vec3(0.3f * std::sin(float(i)), 0.25f * float(i), 0.3f * std::cos(float(i))));
    c.radii.push_back(0.12f);
  }
  for (std::uint32_t i = 0; i < 8; ++i) c.segmentStart.push_back(i);
  expectSameAsCopies(
      [&](Scene& s, const dmat4& T, vec3 tint, bool) {
        Material m = shiny();
        m.diffuse *= tint, m.ambient *= tint;
        return s.addCurves(c, T, {m});
      },
      dvec3(0.0), 12.0, 2e-3f, 0.01, true);
}

TEST(Instance, ProjectedTexturesFollowTheInstance) {
  // A planar projection in the object's own space moves with the instance.
  const std::shared_ptr<const Texture> checker = checkerTexture(64, 8, 0.1f, 1.0f);
  const mesh::TriMesh sphere = uvSphere(24, 16, 0.8);
  expectSameAsCopies(
      [&](Scene& s, const dmat4& T, vec3 tint, bool) {
        Material m = shiny();
        m.diffuse *= tint, m.ambient *= tint;
        m.texture = checker;
        m.mapping = Mapping::kPlanar;
        m.uvScale = vec2(2.0f);
        return s.addMesh(sphere, T, {m});
      },
      dvec3(0.0), 12.0, 2e-3f, 0.02);
}

TEST(Instance, FarFromTheOriginKeepsPrecision) {
  const mesh::TriMesh sphere = uvSphere(24, 16, 0.8);
  expectSameAsCopies(
      [&](Scene& s, const dmat4& T, vec3 tint, bool) {
        Material m = shiny();
        m.diffuse *= tint, m.ambient *= tint;
        return s.addMesh(sphere, T, {m});
      },
      dvec3(3e7, -2e6, 5e7), 12.0, 2e-3f, 0.01);
}

TEST(Instance, PrototypeAloneIsNotRendered) {
  Scene s;
  const int p = s.addMesh(uvSphere(12, 8, 1.0), dmat4(1.0), {shiny()});
  s.setPrototype(p);
  s.commit();
  EXPECT_TRUE(s.bounds().empty);
  const Frame f = s.render(view(dvec3(0.0), 6.0), {defaultSun()}, test::settings(40, 30));
  for (float v : f.color) EXPECT_EQ(v, 0.0f);
}

TEST(Instance, IdsNumberTheInstancesAfterTheObjects) {
  Scene s;
  s.addMesh(test::quad(50.0), makeTransform(dvec3(0, 0, -5), dvec3(90, 0, 0), dvec3(1)), {shiny()});
  const int p = s.addSpheres({glm::dvec4(0, 0, 0, 1)}, dmat4(1.0), shiny());
  s.setPrototype(p);
  s.addInstance(p, makeTransform(dvec3(-1.5, 0, 0), dvec3(0), dvec3(1)));
  s.addInstance(p, makeTransform(dvec3(1.5, 0, 0), dvec3(0), dvec3(1)));
  s.commit();
  Settings st = test::flat(60, 30);
  st.aovId = true;
  const Frame f = s.render(test::orthoCamera({0, 0, 1}, 3.0), {}, st);
  EXPECT_EQ(f.id[15 * 60 + 15], 2.0f);  // objectCount() + 0
  EXPECT_EQ(f.id[15 * 60 + 45], 3.0f);
  EXPECT_EQ(f.id[0], 0.0f);  // the floor, behind
}

TEST(Instance, BadPlacementsAreRefused) {
  Scene s;
  const int p = s.addMesh(uvSphere(8, 6, 1.0), dmat4(1.0));
  EXPECT_THROW(s.addInstance(p, dmat4(1.0)), Error);  // not a prototype
  s.setPrototype(p);
  EXPECT_THROW(s.addInstance(p, makeTransform(dvec3(0), dvec3(0), dvec3(1, 0, 1))), Error);
  EXPECT_THROW(s.addInstance(p, makeTransform(dvec3(2e30, 0, 0), dvec3(0), dvec3(1))), Error);
  EXPECT_THROW(s.addInstance(p, dmat4(1.0), vec3(-1.0f)), Error);
  EXPECT_THROW(s.addInstance(p, dmat4(1.0), vec3(std::nanf(""))), Error);
}

}  // namespace
}  // namespace proc::render
