// render::Scene's geometry: validation and bounds as objects are added,
// then commit() groups the objects into coordinate frames, re-centres each
// object on its frame's centre in double and hands float copies to Embree as
// shared buffers (triangles, GRID height fields tiled past 32767 a side,
// round linear curves, sphere points), one Embree scene per frame, instanced
// in the top level.
#include "embree_scene.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat3x3.hpp>

#include "proc/core/color.hpp"
#include "proc/core/error.hpp"
#include "proc/core/format.hpp"
#include "proc/core/memory.hpp"
#include "render_context.hpp"

namespace proc::render {

using detail::finite3;
using detail::Geom;
using detail::Kind;
using detail::SubGrid;

namespace {

void grow(Bounds& b, const dvec3& p) {
  if (b.empty) {
    b.lo = b.hi = p;
    b.empty = false;
  } else {
    b.lo = glm::min(b.lo, p);
    b.hi = glm::max(b.hi, p);
  }
}

dvec3 apply(const dmat4& m, const dvec3& p) { return dvec3(m * glm::dvec4(p, 1.0)); }

// The box around `b`'s eight corners moved by `m`.
Bounds placedBounds(const Bounds& b, const dmat4& m) {
  Bounds out;
  if (b.empty) return out;
  for (int c = 0; c < 8; ++c)
    grow(out,
         apply(m, dvec3((c & 1) ? b.hi.x : b.lo.x, (c & 2) ? b.hi.y : b.lo.y, (c & 4) ? b.hi.z : b.lo.z)));
  return out;
}

// Past this no float frame can hold an object's position relative to a
// camera (instance translations are float).
void checkReach(const Bounds& b) {
  constexpr double kFar = 1e30;
  if (!b.empty && (glm::any(glm::greaterThan(glm::abs(b.lo), dvec3(kFar))) ||
                   glm::any(glm::greaterThan(glm::abs(b.hi), dvec3(kFar)))))
    throwInput("object coordinates beyond ±1e30 cannot be rendered (single-precision ray tracing)");
}

double radiusScale(const dmat4& m) { return std::cbrt(std::abs(glm::determinant(glm::dmat3(m)))); }

void checkTransform(const dmat4& m) {
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      if (!std::isfinite(m[i][j])) throwInput("object transform is not finite");
  if (!(std::abs(glm::determinant(glm::dmat3(m))) > 0))
    throwInput("object transform is singular (a zero scale?)");
}

void embreeError(void*, RTCError code, const char* message) {
  // Errors are also polled after every call that can fail; this just keeps
  // Embree from printing to stdout.
  (void)code;
  (void)message;
}

void checkDevice(RTCDevice device, const char* what) {
  const RTCError e = rtcGetDeviceError(device);
  if (e == RTC_ERROR_NONE) return;
  if (e == RTC_ERROR_OUT_OF_MEMORY) throwLimit("Embree ran out of memory in ", what);
  throwInternal("Embree error ", int(e), " in ", what);
}

}  // namespace

Scene::Impl::Impl() {
  device = rtcNewDevice(nullptr);
  if (!device) throwInternal("cannot create an Embree device (error ", int(rtcGetDeviceError(nullptr)), ")");
  rtcSetDeviceErrorFunction(device, embreeError, nullptr);
}
Scene::Impl::~Impl() {
  if (scene) rtcReleaseScene(scene);
  for (detail::CoordFrame& f : frames)
    if (f.scene) rtcReleaseScene(f.scene);
  rtcReleaseDevice(device);
}
int Scene::Impl::add(Geom&& g) {
  if (committed) throwInternal("render::Scene: add after commit");
  if (g.materials.empty()) g.materials.push_back(Material{});
  for (const Material& m : g.materials) validate(m);
  checkReach(g.bounds);
  geoms.push_back(std::move(g));
  return static_cast<int>(geoms.size() - 1);
}

Bounds Scene::Impl::worldBounds() const {
  Bounds b;
  for (const Geom& g : geoms)
    if (!g.prototype && !g.culled && !g.bounds.empty) grow(b, g.bounds.lo), grow(b, g.bounds.hi);
  for (const detail::Instance& i : instances) {
    const Bounds ib = placedBounds(geoms[i.geom].bounds, i.transform);
    if (!ib.empty) grow(b, ib.lo), grow(b, ib.hi);
  }
  return b;
}

Scene::Scene() : impl_(std::make_unique<Impl>()) {}
Scene::~Scene() = default;

int Scene::objectCount() const { return static_cast<int>(impl_->geoms.size()); }
void Scene::setObjectName(int id, std::string name) {
  if (id < 0 || id >= objectCount()) throwInternal("render::Scene::setObjectName: no object ", id);
  impl_->geoms[std::size_t(id)].name = std::move(name);
}
const std::vector<std::string>& Scene::warnings() const { return impl_->warnings; }
void Scene::addWarning(std::string line) { impl_->warnings.push_back(std::move(line)); }
int Scene::frameCount() const { return static_cast<int>(impl_->worldFrames); }
Bounds Scene::bounds() const { return impl_->worldBounds(); }

void Scene::setPrototype(int id) {
  if (impl_->committed) throwInternal("render::Scene::setPrototype after commit");
  if (id < 0 || id >= objectCount()) throwInternal("render::Scene::setPrototype: no object ", id);
  impl_->geoms[std::size_t(id)].prototype = true;
}

std::int64_t Scene::addInstance(int prototype, const dmat4& transform, vec3 tint) {
  Impl& s = *impl_;
  if (s.committed) throwInternal("render::Scene::addInstance after commit");
  if (prototype < 0 || prototype >= objectCount() || !s.geoms[std::size_t(prototype)].prototype)
    throwInternal("render::Scene::addInstance: object ", prototype, " is not a prototype");
  checkTransform(transform);
  if (!finite3(tint) || tint.x < 0 || tint.y < 0 || tint.z < 0)
    throwInput("instance tint must be finite and not negative");
  checkReach(placedBounds(s.geoms[std::size_t(prototype)].bounds, transform));
  // Embree numbers geometries with unsigned ints; the frames come first.
  if (s.instances.size() >= (std::size_t(1) << 30)) throwLimit("more than 2^30 instances");
  if ((s.instances.size() & 4095) == 0)
    checkMemory(std::uint64_t(s.instances.size() + 4096) * (sizeof(detail::Instance) + 1024),
                "the instances");
  s.instances.push_back({std::uint32_t(prototype), transform, tint});
  return std::int64_t(s.instances.size() - 1);
}

void Scene::cullBeyond(const Camera& camera, double far) {
  Impl& s = *impl_;
  if (s.committed) throwInternal("render::Scene::cullBeyond after commit");
  if (!(far > 0) || !std::isfinite(far)) return;
  const dvec3 view = glm::normalize(camera.lookAt - camera.position);
  // Beyond: every corner of the box deeper than `far` along the view.
  auto beyond = [&](const Bounds& b) {
    if (b.empty) return false;
    for (int c = 0; c < 8; ++c) {
      const dvec3 p((c & 1) ? b.hi.x : b.lo.x, (c & 2) ? b.hi.y : b.lo.y, (c & 4) ? b.hi.z : b.lo.z);
      if (glm::dot(p - camera.position, view) <= far) return false;
    }
    return true;
  };
  for (Geom& g : s.geoms)
    if (!g.prototype && !g.culled && beyond(g.bounds)) g.culled = true, ++s.culledGeoms;
  std::vector<detail::Instance> kept;
  kept.reserve(s.instances.size());
  for (const detail::Instance& in : s.instances) {
    if (beyond(placedBounds(s.geoms[in.geom].bounds, in.transform)))
      ++s.culledInstances;
    else
      kept.push_back(in);
  }
  s.instances = std::move(kept);
  // A prototype no instance uses any more is not built either.
  std::vector<bool> used(s.geoms.size(), false);
  for (const detail::Instance& in : s.instances) used[in.geom] = true;
  for (std::size_t i = 0; i < s.geoms.size(); ++i)
    if (s.geoms[i].prototype && !used[i] && !s.geoms[i].culled) s.geoms[i].culled = true, ++s.culledGeoms;
}

std::int64_t Scene::instanceCount() const { return std::int64_t(impl_->instances.size()); }
dmat4 Scene::instanceTransform(std::int64_t k) const {
  if (k < 0 || k >= instanceCount()) throwInternal("render::Scene::instanceTransform: no instance ", k);
  return impl_->instances[std::size_t(k)].transform;
}

int Scene::addMesh(mesh::TriMesh m, const dmat4& transform, std::vector<Material> materials) {
  checkTransform(transform);
  mesh::validateMesh(m);
  Geom g;
  g.kind = Kind::kMesh;
  g.transform = transform;
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    const dvec3 p = apply(transform, m.worldPosition(i));
    if (!finite3(p)) throwInput("mesh vertex ", i, " is not finite");
    grow(g.bounds, p);
  }
  if (!m.materialIds.empty()) {
    const std::size_t count = std::max<std::size_t>(materials.size(), 1);
    for (std::uint32_t id : m.materialIds)
      if (id >= count) throwInput("mesh material id ", id, " has no material (", count, " given)");
  }
  g.mesh = std::move(m);
  g.materials = std::move(materials);
  return impl_->add(std::move(g));
}

int Scene::addHeightfield(Grid<float> heights, double heightScale, const dmat4& transform,
                          Material material) {
  checkTransform(transform);
  if (heights.width() < 2 || heights.height() < 2)
    throwInput("a height field needs at least 2×2 samples, got ", heights.width(), "×", heights.height());
  if (heights.size() > (std::int64_t(1) << 31))
    throwInput("height field of ", heights.size(), " samples is too large");
  if (!std::isfinite(heightScale)) throwInput("height scale must be finite");
  Geom g;
  g.kind = Kind::kGrid;
  g.transform = transform;
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (std::int64_t i = 0; i < heights.size(); ++i) {
    const float h = heights.data()[i];
    if (!std::isfinite(h))
      throwInput("height field sample ", i % heights.width(), ",", i / heights.width(), " is not finite");
    lo = std::min(lo, h);
    hi = std::max(hi, h);
  }
  const double s = heights.cellSpacing();
  const dvec2 o = heights.origin();
  const double x1 = double(heights.width() - 1) * s, z1 = double(heights.height() - 1) * s;
  for (int c = 0; c < 8; ++c) {
    const dvec3 local(o.x + ((c & 1) ? x1 : 0.0), ((c & 2) ? hi : lo) * heightScale,
                      o.y + ((c & 4) ? z1 : 0.0));
    grow(g.bounds, apply(transform, local));
  }
  g.grid = std::move(heights);
  g.heightScale = heightScale;
  g.materials = {material};
  return impl_->add(std::move(g));
}

int Scene::addCurves(mesh::CurveSet c, const dmat4& transform, std::vector<Material> materials) {
  checkTransform(transform);
  if (c.radii.size() != c.points.size())
    throwInternal("curve set: ", c.radii.size(), " radii for ", c.points.size(), " points");
  const double rs = radiusScale(transform);
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    const dvec3 p = apply(transform, c.origin + dvec3(c.points[i]));
    if (!finite3(p) || !std::isfinite(c.radii[i]) || c.radii[i] < 0)
      throwInput("curve point ", i, " is not finite");
  }
  Geom g;
  g.kind = Kind::kCurves;
  g.transform = transform;
  for (std::size_t s = 0; s < c.segmentStart.size(); ++s) {
    const std::uint32_t i = c.segmentStart[s];
    if (std::size_t(i) + 1 >= c.points.size()) throwInternal("curve segment ", s, " starts past the points");
    for (std::uint32_t k = i; k <= i + 1; ++k) {
      const dvec3 p = apply(transform, c.origin + dvec3(c.points[k]));
      const double r = c.radii[k] * rs;
      grow(g.bounds, p - dvec3(r));
      grow(g.bounds, p + dvec3(r));
    }
  }
  if (!c.materialIds.empty()) {
    const std::size_t count = std::max<std::size_t>(materials.size(), 1);
    for (std::uint32_t id : c.materialIds)
      if (id >= count) throwInput("curve material id ", id, " has no material (", count, " given)");
  }
  g.curves = std::move(c);
  g.materials = std::move(materials);
  return impl_->add(std::move(g));
}

int Scene::addSpheres(std::vector<glm::dvec4> spheres, const dmat4& transform, Material material) {
  checkTransform(transform);
  Geom g;
  g.kind = Kind::kSpheres;
  g.transform = transform;
  const double rs = radiusScale(transform);
  for (const glm::dvec4& s : spheres) {
    const dvec3 p = apply(transform, dvec3(s));
    if (!finite3(p) || !std::isfinite(s.w) || s.w <= 0)
      throwInput("sphere centre and radius must be finite, radius > 0");
    grow(g.bounds, p - dvec3(s.w * rs));
    grow(g.bounds, p + dvec3(s.w * rs));
  }
  g.spheres = std::move(spheres);
  g.materials = {material};
  return impl_->add(std::move(g));
}

namespace {

RTCBuildQuality toEmbree(BuildQuality q) {
  return q == BuildQuality::kLow    ? RTC_BUILD_QUALITY_LOW
         : q == BuildQuality::kHigh ? RTC_BUILD_QUALITY_HIGH
                                    : RTC_BUILD_QUALITY_MEDIUM;
}

vec3 transformNormal(const glm::dmat3& nm, const vec3& n) {
  const dvec3 t = nm * dvec3(n);
  const double len = glm::length(t);
  if (!(len > 1e-30) || !std::isfinite(len)) return vec3(0.0f);
  return vec3(t / len);
}

}  // namespace

void Scene::Impl::build(Geom& g, BuildQuality quality) {
  const dmat4& M = g.transform;
  const glm::dmat3 normalMatrix = glm::inverseTranspose(glm::dmat3(M));
  // Translate first so that the re-centring subtraction is exact in double
  // before the cast to float.
  detail::CoordFrame& frame = frames[std::size_t(g.frame)];
  dmat4 T = glm::translate(dmat4(1.0), -frame.centre) * M;
  g.toObject = glm::inverse(T);
  RTCGeometry geom = nullptr;
  switch (g.kind) {
    case Kind::kMesh: {
      mesh::TriMesh& m = g.mesh;
      if (m.normals.empty()) mesh::computeVertexNormals(m);
      const std::size_t n = m.positions.size();
      g.pos.resize(n + 1);
      g.nrm.resize(n);
      const dmat4 TM = T * glm::translate(dmat4(1.0), m.origin);
      std::atomic<std::int64_t> invalid{0};
      tbb::parallel_for(
          tbb::blocked_range<std::size_t>(0, n, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
            std::int64_t bad = 0;
            for (std::size_t i = r.begin(); i < r.end(); ++i) {
              g.pos[i] = vec3(apply(TM, dvec3(m.positions[i])));
              g.nrm[i] = finite3(m.normals[i]) ? transformNormal(normalMatrix, m.normals[i]) : vec3(0.0f);
              if (g.nrm[i] == vec3(0.0f)) ++bad;
            }
            invalid += bad;
          });
      invalidNormals += invalid.load();
      g.pos[n] = vec3(0.0f);
      if (!m.colors.empty()) {
        g.col.resize(n);
        for (std::size_t i = 0; i < n; ++i)
          g.col[i] = vec3(srgbToLinear(m.colors[i].x / 255.0f), srgbToLinear(m.colors[i].y / 255.0f),
                          srgbToLinear(m.colors[i].z / 255.0f));
      }
      // UVs only where a texture or bump map will read them.
      if (std::any_of(g.materials.begin(), g.materials.end(),
                      [](const Material& mt) { return mt.texture || mt.bump || !mt.layers.empty(); }))
        g.uv = std::move(m.uvs);
      g.idx = std::move(m.indices);
      g.primitives = std::int64_t(g.idx.size() / 3);
      g.idx.insert(g.idx.end(), {0u, 0u, 0u});
      g.mat = std::move(m.materialIds);
      m = mesh::TriMesh{};
      geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
      rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, g.pos.data(), 0,
                                 sizeof(vec3), n);
      rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, g.idx.data(), 0,
                                 3 * sizeof(std::uint32_t), std::size_t(g.primitives));
      break;
    }
    case Kind::kGrid: {
      const Grid<float>& h = g.grid;
      const std::int64_t W = h.width(), H = h.height();
      const double s = h.cellSpacing(), hs = g.heightScale;
      const dvec2 o = h.origin();
      g.gridWidth = std::uint32_t(W);
      g.gridHeight = std::uint32_t(H);
      g.pos.resize(std::size_t(W * H) + 1);
      g.nrm.resize(std::size_t(W * H));
      tbb::parallel_for(
          tbb::blocked_range<std::int64_t>(0, H, 8), [&](const tbb::blocked_range<std::int64_t>& r) {
            for (std::int64_t y = r.begin(); y < r.end(); ++y) {
              const float* row = h.data() + y * W;
              const float* up = h.data() + std::max<std::int64_t>(y - 1, 0) * W;
              const float* dn = h.data() + std::min<std::int64_t>(y + 1, H - 1) * W;
              const double dz =
                  double(std::min<std::int64_t>(y + 1, H - 1) - std::max<std::int64_t>(y - 1, 0)) * s;
              for (std::int64_t x = 0; x < W; ++x) {
                const std::size_t i = std::size_t(y * W + x);
                g.pos[i] =
                    vec3(apply(T, dvec3(o.x + double(x) * s, double(row[x]) * hs, o.y + double(y) * s)));
                const std::int64_t xl = std::max<std::int64_t>(x - 1, 0),
                                   xr = std::min<std::int64_t>(x + 1, W - 1);
                const double gx = (double(row[xr]) - double(row[xl])) * hs / (double(xr - xl) * s);
                const double gz = (double(dn[x]) - double(up[x])) * hs / dz;
                g.nrm[i] = transformNormal(normalMatrix, vec3(glm::normalize(dvec3(-gx, 1.0, -gz))));
              }
            }
          });
      g.pos.back() = vec3(0.0f);
      g.grid = Grid<float>();
      // Embree grids are at most 32767 vertices a side: tile larger fields,
      // neighbouring tiles sharing their edge vertices.
      constexpr std::int64_t kMax = 32767;
      for (std::int64_t y0 = 0; y0 < H - 1; y0 += kMax - 1)
        for (std::int64_t x0 = 0; x0 < W - 1; x0 += kMax - 1)
          g.subgrids.push_back({std::uint32_t(x0), std::uint32_t(y0), std::uint32_t(std::min(kMax, W - x0)),
                                std::uint32_t(std::min(kMax, H - y0))});
      g.primitives = (W - 1) * (H - 1);
      geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_GRID);
      rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, g.pos.data(), 0,
                                 sizeof(vec3), std::size_t(W * H));
      auto* grids = static_cast<RTCGrid*>(rtcSetNewGeometryBuffer(
          geom, RTC_BUFFER_TYPE_GRID, 0, RTC_FORMAT_GRID, sizeof(RTCGrid), g.subgrids.size()));
      checkDevice(device, "grid buffer");
      for (std::size_t i = 0; i < g.subgrids.size(); ++i) {
        const SubGrid& sg = g.subgrids[i];
        grids[i].startVertexID = sg.y0 * std::uint32_t(W) + sg.x0;
        grids[i].stride = std::uint32_t(W);
        grids[i].width = static_cast<unsigned short>(sg.w);
        grids[i].height = static_cast<unsigned short>(sg.h);
      }
      break;
    }
    case Kind::kCurves: {
      mesh::CurveSet& c = g.curves;
      const double rs = radiusScale(M);
      const dmat4 TM = T * glm::translate(dmat4(1.0), c.origin);
      g.pts.resize(c.points.size() + 1);
      for (std::size_t i = 0; i < c.points.size(); ++i)
        g.pts[i] = vec4(vec3(apply(TM, dvec3(c.points[i]))), float(double(c.radii[i]) * rs));
      g.pts.back() = vec4(0.0f);
      g.seg = std::move(c.segmentStart);
      g.primitives = std::int64_t(g.seg.size());
      g.seg.push_back(0);
      g.mat = std::move(c.materialIds);
      c = mesh::CurveSet{};
      geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE);
      rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, g.pts.data(), 0,
                                 sizeof(vec4), g.pts.size() - 1);
      rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT, g.seg.data(), 0,
                                 sizeof(std::uint32_t), std::size_t(g.primitives));
      break;
    }
    case Kind::kSpheres: {
      const double rs = radiusScale(M);
      g.pts.resize(g.spheres.size() + 1);
      for (std::size_t i = 0; i < g.spheres.size(); ++i)
        g.pts[i] = vec4(vec3(apply(T, dvec3(g.spheres[i]))), float(g.spheres[i].w * rs));
      g.pts.back() = vec4(0.0f);
      g.primitives = std::int64_t(g.spheres.size());
      g.spheres.clear();
      geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
      rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, g.pts.data(), 0,
                                 sizeof(vec4), g.pts.size() - 1);
      break;
    }
  }
  checkDevice(device, "geometry set-up");
  rtcSetGeometryBuildQuality(geom, toEmbree(quality));
  rtcCommitGeometry(geom);
  rtcAttachGeometryByID(frame.scene, geom, static_cast<unsigned>(frame.geoms.size()));
  frame.geoms.push_back(static_cast<std::uint32_t>(&g - geoms.data()));
  rtcReleaseGeometry(geom);
  checkDevice(device, "geometry commit");
}

// Frames, greedily, largest object first: an object joins the first frame
// whose centre is within 2^11 of its own half-extent (float coordinates
// around that centre then resolve it to 2^-13 of its size: 24 bits less 11),
// or starts a frame of its own. Ordinary scenes get one frame. Past
// kMaxFrames an object joins the frame that suits it best, with a warning
// naming it if that loses precision.
void Scene::Impl::assignFrames() {
  constexpr double kReach = 2048.0;
  constexpr std::size_t kMaxFrames = 1024;
  std::vector<std::uint32_t> order;
  std::vector<double> half(geoms.size());
  std::vector<dvec3> mid(geoms.size());
  for (std::size_t i = 0; i < geoms.size(); ++i) {
    if (!geoms[i].prototype && !geoms[i].culled) order.push_back(std::uint32_t(i));
    const Bounds& b = geoms[i].bounds;
    mid[i] = b.empty ? dvec3(0.0) : 0.5 * (b.lo + b.hi);
    const dvec3 e = b.empty ? dvec3(0.0) : 0.5 * (b.hi - b.lo);
    half[i] = std::max(std::max(e.x, e.y), std::max(e.z, std::numeric_limits<double>::min()));
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return half[a] > half[b]; });
  std::vector<std::string> lost;
  std::size_t lostCount = 0;
  for (std::uint32_t i : order) {
    auto reach = [&](const detail::CoordFrame& f) {
      const dvec3 d = glm::abs(mid[i] - f.centre);
      return (std::max(d.x, std::max(d.y, d.z)) + half[i]) / half[i];
    };
    std::size_t best = frames.size();
    double bestReach = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const double r = reach(frames[k]);
      if (r <= kReach) {
        best = k;
        bestReach = r;
        break;
      }
      if (r < bestReach) bestReach = r, best = k;
    }
    if (best == frames.size() || (bestReach > kReach && frames.size() < kMaxFrames)) {
      detail::CoordFrame f;
      f.centre = mid[i];
      frames.push_back(f);
      best = frames.size() - 1;
    } else if (bestReach > kReach) {
      if (lost.size() < 5) lost.push_back(geoms[i].name.empty() ? cat("object ", i) : geoms[i].name);
      ++lostCount;
    }
    geoms[i].frame = int(best);
  }
  // A prototype is placed by its instances: a frame of its own, about its
  // own centre.
  worldFrames = frames.size();
  for (std::size_t i = 0; i < geoms.size(); ++i) {
    if (!geoms[i].prototype || geoms[i].culled) continue;
    detail::CoordFrame f;
    f.centre = mid[i];
    frames.push_back(f);
    geoms[i].frame = int(frames.size() - 1);
  }
  if (lostCount > 0) {
    std::string names;
    for (const std::string& n : lost) names += (names.empty() ? "" : ", ") + n;
    warnings.push_back(cat(lostCount, " object(s) too small for how far apart the scene's objects are (",
                           kMaxFrames, " coordinate frames used): ", names,
                           lostCount > lost.size() ? ", …" : "", " may render coarsely or not at all"));
  }
}

void Scene::Impl::rebase(const dvec3& o) {
  if (!instanced) return;  // one frame: rays stay in its coordinates
  for (std::size_t k = 0; k < worldFrames; ++k) {
    const dvec3 t = frames[k].centre - o;
    // 3×4 column-major: identity, then the translation.
    const float xfm[12] = {1, 0, 0, 0, 1, 0, 0, 0, 1, float(t.x), float(t.y), float(t.z)};
    RTCGeometry inst = rtcGetGeometry(scene, unsigned(k));
    rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm);
    rtcCommitGeometry(inst);
  }
  // An instance: world = M (c + q) for frame coordinates q about the
  // prototype's centre c, so its linear part with M c − o as translation,
  // that sum in double.
  // One thread: Embree 3 does not promise that committing geometries of one
  // scene from several threads is safe (10^5 instances: a few ms).
  for (std::size_t k = 0; k < instances.size(); ++k) {
    const detail::Instance& in = instances[k];
    const dmat4& M = in.transform;
    const dvec3 t = apply(M, frames[std::size_t(geoms[in.geom].frame)].centre) - o;
    float xfm[12];
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) xfm[3 * c + r] = float(M[c][r]);
    xfm[9] = float(t.x), xfm[10] = float(t.y), xfm[11] = float(t.z);
    RTCGeometry inst = rtcGetGeometry(scene, unsigned(worldFrames + k));
    rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm);
    rtcCommitGeometry(inst);
  }
  rtcCommitScene(scene);
  checkDevice(device, "placing the instances");
  origin = o;
}

namespace {
// Embree's build progress (n in [0, 1] per scene, from its build threads)
// as one "bvh" stage over the frames' scenes, in thousandths.
struct BuildProgress {
  Progress* progress;
  std::atomic<std::int64_t> reached{0};
  std::int64_t frame = 0, frames = 1;
};
bool onBuildProgress(void* ptr, double n) {
  auto* b = static_cast<BuildProgress*>(ptr);
  const std::int64_t target =
      std::int64_t((double(b->frame) + std::clamp(n, 0.0, 1.0)) / double(b->frames) * 1000);
  std::int64_t prev = b->reached.load();
  while (target > prev && !b->reached.compare_exchange_weak(prev, target)) {
  }
  if (target > prev) b->progress->advance(target - prev);
  return true;  // never cancel: a signal ends the process
}
}  // namespace

void Scene::commit(BuildQuality quality, Stats* stats, ProgressSink* sink) {
  Impl& s = *impl_;
  if (s.committed) throwInternal("render::Scene committed twice");
  StageTimer timer(stats, "bvh");
  s.assignFrames();
  for (std::size_t k = 0; k < s.frames.size(); ++k) {
    detail::CoordFrame& f = s.frames[k];
    f.scene = rtcNewScene(s.device);
    // A prototype's BVH is shared by all its instances: compact.
    rtcSetSceneFlags(
        f.scene, k < s.worldFrames ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_COMPACT);
    rtcSetSceneBuildQuality(f.scene, toEmbree(quality));
  }
  std::int64_t counts[4] = {0, 0, 0, 0};
  for (Geom& g : s.geoms) {
    if (g.culled) continue;
    s.build(g, quality);
    counts[int(g.kind)] += g.primitives;
  }
  {
    Progress progress(sink, "bvh", 1000);
    BuildProgress state;
    state.progress = &progress;
    state.frames = std::int64_t(s.frames.size());
    for (detail::CoordFrame& f : s.frames) {
      if (sink) rtcSetSceneProgressMonitorFunction(f.scene, onBuildProgress, &state);
      rtcCommitScene(f.scene);
      if (sink) rtcSetSceneProgressMonitorFunction(f.scene, nullptr, nullptr);
      ++state.frame;
    }
  }
  checkDevice(s.device, "BVH build");
  // One frame (every ordinary scene): no instance level, rays are traced in
  // the frame's own coordinates. With the camera near the objects, as in any
  // view that shows them, that is as precise as placing them relative to
  // it, and a level of traversal (12–14% of render time) cheaper.
  s.instanced = s.worldFrames != 1 || !s.instances.empty();
  if (!s.instanced) {
    s.scene = s.frames[0].scene;
    rtcRetainScene(s.scene);
    s.origin = s.frames[0].centre;
  } else {
    // Embree 3 keeps a geometry object per instance (about 1 KiB with its
    // share of the top-level BVH, measured on the forest).
    checkMemory(std::uint64_t(s.instances.size()) * 1024, "the instances' Embree geometries");
    s.scene = rtcNewScene(s.device);
    rtcSetSceneFlags(s.scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(s.scene, toEmbree(quality));
    for (std::size_t k = 0; k < s.worldFrames + s.instances.size(); ++k) {
      RTCGeometry inst = rtcNewGeometry(s.device, RTC_GEOMETRY_TYPE_INSTANCE);
      const std::size_t frame =
          k < s.worldFrames ? k : std::size_t(s.geoms[s.instances[k - s.worldFrames].geom].frame);
      rtcSetGeometryInstancedScene(inst, s.frames[frame].scene);
      rtcAttachGeometryByID(s.scene, inst, unsigned(k));
      rtcReleaseGeometry(inst);
    }
    checkDevice(s.device, "BVH build");
    const Bounds b = s.worldBounds();
    s.rebase(b.empty ? dvec3(0.0) : 0.5 * (b.lo + b.hi));
  }
  s.committed = true;
  if (stats) {
    stats->setCount("triangles", counts[0]);
    stats->setCount("grid_quads", counts[1]);
    stats->setCount("curve_segments", counts[2]);
    stats->setCount("spheres", counts[3]);
    stats->setCount("invalid_normals", s.invalidNormals);
    stats->setCount("frames", std::int64_t(s.worldFrames));
    stats->setCount("instances", std::int64_t(s.instances.size()));
    if (s.culledGeoms + s.culledInstances > 0) {
      stats->setCount("culled.objects", s.culledGeoms);
      stats->setCount("culled.instances", s.culledInstances);
    }
    std::int64_t placed = 0;
    for (const detail::Instance& i : s.instances) placed += s.geoms[i.geom].primitives;
    stats->setCount("instanced_primitives", placed);
  }
}

}  // namespace proc::render
