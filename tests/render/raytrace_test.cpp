// Whitted ray tracing, textures and their filtering, bump and environment
// maps, soft shadows: each against geometry or an analytic value.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "fixtures.hpp"
#include "proc/core/error.hpp"
#include "proc/core/rng.hpp"
#include "proc/render/renderer.hpp"
#include "proc/render/texture.hpp"

namespace proc::render {
namespace {

using test::quad;

constexpr double kPi = 3.14159265358979323846;

Camera ortho(dvec3 dir, double height, dvec3 up = dvec3(0, 1, 0), dvec3 at = dvec3(0)) {
  return test::orthoCamera(dir, height, up, at, 20.0);
}

Settings flat(int w, int h) {
  Settings s;
  s.width = w, s.height = h;
  s.globalAmbient = vec3(1.0f);
  s.background = vec3(0.0f);
  return s;
}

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

vec3 pixel(const Frame& f, int i, int j) {
  const std::size_t k = 3 * (std::size_t(j) * std::size_t(f.width) + std::size_t(i));
  return {f.color[k], f.color[k + 1], f.color[k + 2]};
}

// A glass slab between y = 0 and y = 1: two large faces with outward normals.
void addSlab(Scene& scene, float ior) {
  Material glass;
  glass.transmissive = vec3(1.0f);
  glass.ior = ior;
  scene.addMesh(quad(100), glm::translate(dmat4(1.0), dvec3(0, 1, 0)), {glass});
  scene.addMesh(quad(100), makeTransform(dvec3(0), dvec3(180, 0, 0), dvec3(1)), {glass});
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

// --- Bump and environment maps ----------------------------------------------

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
