// The renderer on a 1025² diamond-square terrain (2,097,152 triangles), a
// 1920×1080 frame, one sun with shadows, 1 spp, against a bare Embree loop in
// the same binary that casts one primary and one shadow ray per pixel with no
// shading (same BVH settings, same camera, same thread count).
//
//   Render/mesh, Render/grid     the renderer (packets on), frame time
//   Render/mesh_single           the renderer with one ray at a time
//   Bare/mesh, Bare/grid         the bare loop
//   Build/mesh, Build/grid       BVH build, MEDIUM quality
//
// Counters: rays (primary + shadow) per second.
//   build/release/bench/bench_render --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "proc/mesh/heightfield_mesh.hpp"
#include "proc/render/renderer.hpp"
#include "proc/terrain/diamond_square.hpp"

namespace {

using namespace proc;

constexpr int kW = 1920, kH = 1080;

const Grid<float>& terrainGrid() {
  static const Grid<float> g = [] {
    terrain::TerrainParams p;
    p.hurst = 0.8;
    p.amplitude = 100;
    p.seed = 7;
    p.latticeLog2 = 10;
    return terrain::generate(p, {0, 0, 1025, 1025});
  }();
  return g;
}

render::Camera camera() {
  render::Camera c;
  c.position = dvec3(512, 380, 1300);
  c.lookAt = dvec3(512, -60, 380);
  c.fov = 50;
  return c;
}

render::Light sun() {
  render::Light l;
  l.direction = -glm::normalize(dvec3(-0.5, 0.7, 0.3));
  return l;
}

struct Built {
  render::Scene scene;
  Stats stats;
};

Built* build(bool grid, render::BuildQuality q = render::BuildQuality::kMedium) {
  auto* b = new Built;
  if (grid) {
    b->scene.addHeightfield(terrainGrid(), 1.0, render::dmat4(1.0), render::Material{});
  } else {
    mesh::HeightfieldMeshOptions o;
    o.uvs = false;
    b->scene.addMesh(mesh::heightfieldToMesh(terrainGrid(), o), render::dmat4(1.0));
  }
  b->scene.commit(q, &b->stats);
  return b;
}

void renderFrame(benchmark::State& state, bool grid, bool packets) {
  static Built* scenes[2] = {nullptr, nullptr};
  Built*& b = scenes[grid ? 1 : 0];
  if (!b) b = build(grid);
  render::Settings st;
  st.width = kW, st.height = kH;
  st.packets = packets;
  std::int64_t rays = 0;
  for (auto _ : state) {
    Stats stats;
    benchmark::DoNotOptimize(b->scene.render(camera(), {sun()}, st, &stats));
    rays += stats.count("rays.primary") + stats.count("rays.shadow");
    state.counters["shadow_rays"] = double(stats.count("rays.shadow"));
  }
  state.counters["rays_per_s"] = benchmark::Counter(double(rays), benchmark::Counter::kIsRate);
}

// ---------------------------------------------------------------------------
// The bare loop: Embree only.

struct Bare {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<vec3> pos;
  std::vector<std::uint32_t> idx;
};

Bare* bareScene(bool grid) {
  auto* b = new Bare;
  const Grid<float>& g = terrainGrid();
  const std::int64_t W = g.width(), H = g.height();
  b->device = rtcNewDevice(nullptr);
  b->scene = rtcNewScene(b->device);
  rtcSetSceneBuildQuality(b->scene, RTC_BUILD_QUALITY_MEDIUM);
  rtcSetSceneFlags(b->scene, RTC_SCENE_FLAG_ROBUST);
  // Centred like the renderer's geometry, so both cast the same rays.
  const dvec3 centre(512,
                     0.5 * (double(*std::min_element(g.data(), g.data() + g.size())) +
                            double(*std::max_element(g.data(), g.data() + g.size()))),
                     512);
  b->pos.resize(std::size_t(W * H) + 1);
  for (std::int64_t y = 0; y < H; ++y)
    for (std::int64_t x = 0; x < W; ++x)
      b->pos[std::size_t(y * W + x)] = vec3(dvec3(double(x), g(x, y), double(y)) - centre);
  RTCGeometry geom;
  if (grid) {
    geom = rtcNewGeometry(b->device, RTC_GEOMETRY_TYPE_GRID);
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, b->pos.data(), 0,
                               sizeof(vec3), std::size_t(W * H));
    auto* grids = static_cast<RTCGrid*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_GRID, 0, RTC_FORMAT_GRID, sizeof(RTCGrid), 1));
    grids[0] = {0u, std::uint32_t(W), static_cast<unsigned short>(W), static_cast<unsigned short>(H)};
  } else {
    for (std::int64_t y = 0; y + 1 < H; ++y)
      for (std::int64_t x = 0; x + 1 < W; ++x) {
        const auto a = std::uint32_t(y * W + x), c = a + std::uint32_t(W);
        b->idx.insert(b->idx.end(), {a, c, a + 1, a + 1, c, c + 1});
      }
    b->idx.insert(b->idx.end(), {0, 0, 0});
    geom = rtcNewGeometry(b->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, b->pos.data(), 0,
                               sizeof(vec3), std::size_t(W * H));
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, b->idx.data(), 0, 12,
                               b->idx.size() / 3 - 1);
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(b->scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(b->scene);
  return b;
}

void bareLoop(benchmark::State& state, bool grid) {
  static Bare* scenes[2] = {nullptr, nullptr};
  Bare*& b = scenes[grid ? 1 : 0];
  if (!b) b = bareScene(grid);
  const render::Camera c = camera();
  const dvec3 w = glm::normalize(c.position - c.lookAt), u = glm::normalize(glm::cross(c.up, w)),
              v = glm::cross(w, u);
  // Same centring as bareScene (x, z = 512; y = mid height).
  const Grid<float>& g = terrainGrid();
  const double midY = 0.5 * (double(*std::min_element(g.data(), g.data() + g.size())) +
                             double(*std::max_element(g.data(), g.data() + g.size())));
  const vec3 org = vec3(c.position - dvec3(512, midY, 512));
  const float halfH = float(std::tan(glm::radians(c.fov) / 2)), halfW = halfH * float(kW) / float(kH);
  const vec3 toSun = vec3(-glm::normalize(sun().direction));
  std::int64_t rays = 0;
  for (auto _ : state) {
    std::atomic<std::int64_t> count{0};
    tbb::parallel_for(tbb::blocked_range<int>(0, kH, 8), [&](const tbb::blocked_range<int>& r) {
      RTCIntersectContext ctx;
      rtcInitIntersectContext(&ctx);
      std::int64_t n = 0;
      for (int y = r.begin(); y < r.end(); ++y)
        for (int x = 0; x < kW; ++x) {
          const float px = (2.0f * (float(x) + 0.5f) / kW - 1.0f) * halfW,
                      py = (1.0f - 2.0f * (float(y) + 0.5f) / kH) * halfH;
          const vec3 d = glm::normalize(px * vec3(u) + py * vec3(v) - vec3(w));
          RTCRayHit rh;
          rh.ray.org_x = org.x, rh.ray.org_y = org.y, rh.ray.org_z = org.z;
          rh.ray.dir_x = d.x, rh.ray.dir_y = d.y, rh.ray.dir_z = d.z;
          rh.ray.tnear = 0, rh.ray.tfar = std::numeric_limits<float>::infinity();
          rh.ray.mask = ~0u, rh.ray.flags = 0, rh.ray.time = 0;
          rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
          rtcIntersect1(b->scene, &ctx, &rh);
          ++n;
          if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
          const vec3 p = org + rh.ray.tfar * d;
          const vec3 ng = glm::normalize(vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z));
          const vec3 o = p + 1e-3f * (glm::dot(ng, toSun) > 0 ? ng : -ng);
          RTCRay s;
          s.org_x = o.x, s.org_y = o.y, s.org_z = o.z;
          s.dir_x = toSun.x, s.dir_y = toSun.y, s.dir_z = toSun.z;
          s.tnear = 0, s.tfar = std::numeric_limits<float>::infinity();
          s.mask = ~0u, s.flags = 0, s.time = 0;
          rtcOccluded1(b->scene, &ctx, &s);
          ++n;
          benchmark::DoNotOptimize(s.tfar);
        }
      count += n;
    });
    rays += count.load();
  }
  state.counters["rays_per_s"] = benchmark::Counter(double(rays), benchmark::Counter::kIsRate);
}

void buildBvh(benchmark::State& state, bool grid) {
  for (auto _ : state) {
    Built* b = build(grid);
    state.counters["bvh_s"] = b->stats.time("bvh");
    delete b;
  }
}

}  // namespace

BENCHMARK_CAPTURE(renderFrame, mesh, false, true)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(renderFrame, grid, true, true)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(renderFrame, mesh_single, false, false)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(bareLoop, mesh, false)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(bareLoop, grid, true)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(buildBvh, mesh, false)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK_CAPTURE(buildBvh, grid, true)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

BENCHMARK_MAIN();
