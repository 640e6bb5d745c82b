// Error against run time for the realism features, one run per row:
//   1. anti-aliasing: RMSE of 1, 4, 16, 64 spp against a 256-spp reference
//      (glass and mirror spheres over a checkerboard, a rect area light);
//   2. soft shadows: area-light samples 1 … 64 against 1024 samples;
//   3. texture filters on a receding checkerboard plane: RMSE against a
//      256-spp bilinear reference (the pixel's box filter of the texture),
//      for nearest, bilinear, trilinear and anisotropic at 1 spp.
//   4. bump mapping against true displacement of a tessellated surface: the
//      same height function as a bump map on one quad and as height fields
//      of 33² … 1025² samples; RMSE against the finest displacement.
//   build/release/bench/realism_study
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "proc/core/grid.hpp"
#include "proc/core/stats.hpp"
#include "proc/noise/texture.hpp"
#include "proc/render/renderer.hpp"
#include "proc/render/texture.hpp"

namespace {

using namespace proc;
using namespace proc::render;

mesh::TriMesh quad(double half) {
  mesh::TriMesh m;
  const float h = float(half);
  m.positions = {{-h, 0, -h}, {h, 0, -h}, {h, 0, h}, {-h, 0, h}};
  m.normals.assign(4, vec3(0, 1, 0));
  m.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  m.indices = {0, 2, 1, 0, 3, 2};
  return m;
}

double rmse(const Frame& a, const Frame& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.color.size(); ++i)
    s += double(a.color[i] - b.color[i]) * double(a.color[i] - b.color[i]);
  return std::sqrt(s / double(a.color.size()));
}

struct Result {
  Frame frame;
  double seconds;
};

Result run(const Scene& scene, const Camera& cam, const std::vector<Light>& lights, const Settings& st) {
  Stats stats;
  Result r{scene.render(cam, lights, st, &stats), 0};
  r.seconds = stats.time("render");
  return r;
}

}  // namespace

int main() {
  const auto checker = checkerTexture(1024, 16, 0.1f, 0.9f);
  Material floor;
  floor.texture = checker;
  floor.mapping = Mapping::kPlanar;
  floor.uvScale = vec2(0.25f);
  Material glass;
  glass.diffuse = glass.ambient = vec3(0.0f);
  glass.specular = vec3(1.0f);
  glass.shininess = 200;
  glass.transmissive = vec3(0.9f);
  Material mirror = glass;
  mirror.transmissive = vec3(0.0f);
  mirror.reflective = vec3(0.9f);
  Scene scene;
  scene.addMesh(quad(200), dmat4(1.0), {floor});
  scene.addSpheres({glm::dvec4(-1.1, 1, 0, 1)}, dmat4(1.0), glass);
  scene.addSpheres({glm::dvec4(1.1, 1, -0.5, 1)}, dmat4(1.0), mirror);
  scene.commit();
  Camera cam;
  cam.position = {0, 2.5, 7};
  cam.lookAt = {0, 0.8, 0};
  cam.fov = 40;
  Light area;
  area.type = LightType::kRect;
  area.position = {-2, 5, 2};
  area.edgeU = {2, 0, 0};
  area.edgeV = {0, 0, 2};
  Settings st;
  st.width = 320, st.height = 180;
  st.environment.type = Environment::Type::kSky;

  std::printf(
      "## Anti-aliasing (320x180, area light 16 samples)\n\n| spp | time (s) | RMSE vs 256 spp "
      "|\n|---:|---:|---:|\n");
  area.samples = 16;
  Settings ref = st;
  ref.spp = 256;
  const Result reference = run(scene, cam, {area}, ref);
  for (int spp : {1, 4, 16, 64}) {
    Settings s = st;
    s.spp = spp;
    const Result r = run(scene, cam, {area}, s);
    std::printf("| %d | %.3f | %.4f |\n", spp, r.seconds, rmse(r.frame, reference.frame));
  }
  std::printf("| 256 | %.3f | (reference) |\n", reference.seconds);

  std::printf(
      "\n## Soft shadows (320x180, 1 spp)\n\n| samples | time (s) | RMSE vs 1024 samples "
      "|\n|---:|---:|---:|\n");
  Light refLight = area;
  refLight.samples = 1024;
  const Result shadowRef = run(scene, cam, {refLight}, st);
  for (int n : {1, 4, 16, 64, 256}) {
    Light l = area;
    l.samples = n;
    const Result r = run(scene, cam, {l}, st);
    std::printf("| %d | %.3f | %.4f |\n", n, r.seconds, rmse(r.frame, shadowRef.frame));
  }
  std::printf("| 1024 | %.3f | (reference) |\n", shadowRef.seconds);

  std::printf(
      "\n## Texture filters (receding checkerboard, 320x180, 1 spp)\n\n"
      "| filter | time (s) | RMSE vs 256-spp bilinear |\n|---|---:|---:|\n");
  Scene plane;
  Material tex = floor;
  tex.ambient = vec3(1.0f);
  tex.diffuse = vec3(0.0f);
  Material m = tex;
  m.filter = Filter::kBilinear;
  plane.addMesh(quad(400), dmat4(1.0), {m});
  plane.commit();
  Camera low;
  low.position = {0, 1, 0};
  low.lookAt = {0, 0.8, -1};
  low.fov = 50;
  Settings flat;
  flat.width = 320, flat.height = 180;
  flat.globalAmbient = vec3(1.0f);
  Settings fref = flat;
  fref.spp = 256;
  const Result texRef = run(plane, low, {}, fref);
  for (Filter f :
       {Filter::kNearest, Filter::kBilinear, Filter::kBicubic, Filter::kTrilinear, Filter::kAnisotropic}) {
    Scene p2;
    Material mm = tex;
    mm.filter = f;
    p2.addMesh(quad(400), dmat4(1.0), {mm});
    p2.commit();
    run(p2, low, {}, flat);  // mip-maps are built on first use: time the second render
    const Result r = run(p2, low, {}, flat);
    std::printf("| %s | %.4f | %.4f |\n", std::string(filterName(f)).c_str(), r.seconds,
                rmse(r.frame, texRef.frame));
  }

  std::printf(
      "\n## Procedural textures (the same receding plane, 320x180, 1 spp)\n\n"
      "| texture | lookup | time (s) | RMSE vs 256 spp unfiltered |\n|---|---|---:|---:|\n");
  for (noise::Preset preset : {noise::Preset::kMarble, noise::Preset::kGranite}) {
    auto pattern = std::make_shared<noise::Texture>(preset, noise::presetFractal(preset, 1));
    const noise::Ramp ramp = noise::presetRamp(preset);
    auto procedural = [&](bool bandLimited) {
      return std::make_shared<ProceduralTexture>([pattern, ramp, bandLimited](const TexCoord& c) {
        const double footprint = bandLimited ? double(std::max(glm::length(c.dx), glm::length(c.dy))) : 0.0;
        return ramp.at(pattern->filteredPattern(c.uv.x, c.uv.y, 0.0, footprint));
      });
    };
    auto planeWith = [&](bool bandLimited, Scene& out) {
      Material mm = tex;
      mm.texture = procedural(bandLimited);
      mm.uvScale = vec2(40.0f);
      out.addMesh(quad(400), dmat4(1.0), {mm});
      out.commit();
    };
    Scene refScene;
    planeWith(false, refScene);
    const Result pref = run(refScene, low, {}, fref);
    for (bool bandLimited : {false, true}) {
      Scene p3;
      planeWith(bandLimited, p3);
      const Result r = run(p3, low, {}, flat);
      std::printf("| %s | %s | %.4f | %.4f |\n", std::string(noise::presetName(preset)).c_str(),
                  bandLimited ? "band-limited" : "point", r.seconds, rmse(r.frame, pref.frame));
    }
  }

  std::printf(
      "\n## Textures in a mirror (the checkerboard plane seen in a flat mirror, 320x180, 1 spp)\n\n"
      "| filter | time (s) | RMSE vs 256-spp bilinear |\n|---|---:|---:|\n");
  {
    Material flatMirror;
    flatMirror.ambient = flatMirror.diffuse = vec3(0.0f);
    flatMirror.reflective = vec3(1.0f);
    auto mirrored = [&](Filter f, Scene& out) {
      Material mm = tex;
      mm.filter = f;
      out.addMesh(quad(400), makeTransform(dvec3(0, 2, 0), dvec3(0), dvec3(1)), {mm});
      out.addMesh(quad(400), dmat4(1.0), {flatMirror});
      out.commit();
    };
    Camera down;
    down.position = {0, 1, 0};
    down.lookAt = {0, 0.8, -1};
    down.fov = 50;
    Scene refMirror;
    mirrored(Filter::kBilinear, refMirror);
    const Result mref = run(refMirror, down, {}, fref);
    for (Filter f : {Filter::kBilinear, Filter::kTrilinear, Filter::kAnisotropic}) {
      Scene p4;
      mirrored(f, p4);
      run(p4, down, {}, flat);
      const Result r = run(p4, down, {}, flat);
      std::printf("| %s | %.4f | %.4f |\n", std::string(filterName(f)).c_str(), r.seconds,
                  rmse(r.frame, mref.frame));
    }
  }

  std::printf(
      "\n## Bump mapping vs displacement (320x180, 1 spp, light at 30 degrees)\n\n"
      "| surface | triangles | BVH (s) | render (s) | RMSE vs 1025² displacement "
      "|\n|---|---:|---:|---:|---:|\n");
  const double A = 0.02, L = 0.5;
  auto h = [=](double x, double z) {
    return A * std::sin(2 * 3.14159265358979 * x / L) * std::cos(2 * 3.14159265358979 * z / L);
  };
  Camera top;
  top.position = {0, 2.2, 2.2};
  top.lookAt = {0, 0, 0};
  top.fov = 40;
  Light sun;
  sun.direction = -glm::normalize(dvec3(-1, 0.58, 0.2));
  Settings ss;
  ss.width = 320, ss.height = 180;
  ss.shadows = false;  // shading only: bump maps cast no shadows
  auto displaced = [&](int n, Stats* stats) {
    Grid<float> g(n, n, 4.0 / (n - 1));
    g.setOrigin({-2, -2});
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) g(x, y) = float(h(-2 + 4.0 * x / (n - 1), -2 + 4.0 * y / (n - 1)));
    auto field = std::make_unique<Scene>();
    field->addHeightfield(std::move(g), 1.0, dmat4(1.0), Material{});
    field->commit(BuildQuality::kMedium, stats);
    return field;
  };
  Stats refStats;
  const auto fine = displaced(1025, &refStats);
  const Result dispRef = run(*fine, top, {sun}, ss);
  {
    Material bumped;
    bumped.mapping = Mapping::kPlanar;
    bumped.bump = std::make_shared<ProceduralTexture>(
        [=](const TexCoord& t) { return vec3(float(h(t.uv.x, -t.uv.y))); });
    mesh::TriMesh q = quad(2);
    Scene b;
    Stats bs;
    b.addMesh(q, dmat4(1.0), {bumped});
    b.commit(BuildQuality::kMedium, &bs);
    const Result r = run(b, top, {sun}, ss);
    std::printf("| bump map on one quad | 2 | %.4f | %.3f | %.4f |\n", bs.time("bvh"), r.seconds,
                rmse(r.frame, dispRef.frame));
  }
  for (int n : {33, 65, 129, 257}) {
    Stats bs;
    const auto d = displaced(n, &bs);
    const Result r = run(*d, top, {sun}, ss);
    std::printf("| displaced, %d² samples | %lld | %.4f | %.3f | %.4f |\n", n, 2LL * (n - 1) * (n - 1),
                bs.time("bvh"), r.seconds, rmse(r.frame, dispRef.frame));
  }
  std::printf("| displaced, 1025² samples | %lld | %.4f | %.3f | (reference) |\n", 2LL * 1024 * 1024,
              refStats.time("bvh"), dispRef.seconds);
  return 0;
}
