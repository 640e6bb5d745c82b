#include "proc/render/renderer.hpp"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat3x3.hpp>

#if defined(__SSE__) || defined(__x86_64__)
#include <pmmintrin.h>
#include <xmmintrin.h>
#define PROC_HAVE_MXCSR 1
#endif

#include "proc/core/color.hpp"
#include "proc/core/error.hpp"
#include "proc/core/format.hpp"
#include "proc/core/memory.hpp"
#include "proc/core/rng.hpp"

namespace proc::render {

std::optional<Shading> parseShading(std::string_view n) {
  if (n == "flat") return Shading::kFlat;
  if (n == "gouraud") return Shading::kGouraud;
  if (n == "phong") return Shading::kPhong;
  return std::nullopt;
}
std::string_view shadingName(Shading s) {
  return s == Shading::kFlat ? "flat" : s == Shading::kGouraud ? "gouraud" : "phong";
}
std::optional<Highlight> parseHighlight(std::string_view n) {
  if (n == "phong") return Highlight::kPhong;
  if (n == "blinn") return Highlight::kBlinn;
  return std::nullopt;
}
std::string_view highlightName(Highlight h) { return h == Highlight::kPhong ? "phong" : "blinn"; }
std::optional<LightType> parseLightType(std::string_view n) {
  if (n == "directional") return LightType::kDirectional;
  if (n == "point") return LightType::kPoint;
  if (n == "spot") return LightType::kSpot;
  if (n == "sphere") return LightType::kSphere;
  if (n == "rect") return LightType::kRect;
  return std::nullopt;
}
std::string_view lightTypeName(LightType t) {
  switch (t) {
    case LightType::kDirectional: return "directional";
    case LightType::kPoint: return "point";
    case LightType::kSpot: return "spot";
    case LightType::kSphere: return "sphere";
    case LightType::kRect: return "rect";
  }
  return "?";
}
std::optional<Mapping> parseMapping(std::string_view n) {
  if (n == "uv") return Mapping::kUv;
  if (n == "planar") return Mapping::kPlanar;
  if (n == "spherical") return Mapping::kSpherical;
  if (n == "cylindrical") return Mapping::kCylindrical;
  return std::nullopt;
}
std::string_view mappingName(Mapping m) {
  switch (m) {
    case Mapping::kUv: return "uv";
    case Mapping::kPlanar: return "planar";
    case Mapping::kSpherical: return "spherical";
    case Mapping::kCylindrical: return "cylindrical";
  }
  return "?";
}
std::optional<BuildQuality> parseBuildQuality(std::string_view n) {
  if (n == "low") return BuildQuality::kLow;
  if (n == "medium") return BuildQuality::kMedium;
  if (n == "high") return BuildQuality::kHigh;
  return std::nullopt;
}
std::string_view buildQualityName(BuildQuality q) {
  return q == BuildQuality::kLow ? "low" : q == BuildQuality::kMedium ? "medium" : "high";
}

namespace {

bool finite3(const dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool finite3(const vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

void checkColor(const vec3& c, const char* what) {
  if (!finite3(c) || c.x < 0 || c.y < 0 || c.z < 0)
    throwInput(what, " must be finite and non-negative, got (", c.x, ", ", c.y, ", ", c.z, ")");
}

}  // namespace

void validate(const Settings& s) {
  if (s.width < 1 || s.height < 1 || s.width > 65536 || s.height > 65536)
    throwInput("image size ", s.width, "x", s.height, " is out of range (1 … 65536 per side)");
  const int n = static_cast<int>(std::lround(std::sqrt(double(std::max(s.spp, 0)))));
  if (s.spp < 1 || s.spp > 4096 || n * n != s.spp)
    throwInput("spp ", s.spp, " must be a square number of samples per pixel (1, 4, 9, 16, … 4096)");
  checkColor(s.globalAmbient, "ambient");
  checkColor(s.background, "background");
  if (s.maxDepth < 0 || s.maxDepth > 64) throwInput("max_depth ", s.maxDepth, " must be in 0 … 64");
  if (!(s.minWeight >= 0 && s.minWeight <= 1)) throwInput("min_weight ", s.minWeight, " must be in 0 … 1");
  const Environment& e = s.environment;
  checkColor(e.zenith, "sky zenith");
  checkColor(e.horizon, "sky horizon");
  checkColor(e.ground, "sky ground");
  checkColor(e.sunColor, "sun colour");
  if (!(e.intensity >= 0 && std::isfinite(e.intensity))) throwInput("environment intensity must be finite and >= 0");
  if (e.type == Environment::Type::kImage && !e.image) throwInput("an image environment needs an image");
  if (e.type == Environment::Type::kSky && (!finite3(e.sunDirection) || glm::length(e.sunDirection) <= 0))
    throwInput("sky sun_direction must be a finite non-zero vector");
}

void validate(const Light& l) {
  checkColor(l.ambient, "light ambient");
  checkColor(l.diffuse, "light diffuse");
  checkColor(l.specular, "light specular");
  if (l.type == LightType::kDirectional || l.type == LightType::kSpot) {
    if (!finite3(l.direction) || glm::length(l.direction) < 1e-300)
      throwInput("light direction must be a finite non-zero vector");
  }
  if (l.type != LightType::kDirectional) {
    if (!finite3(l.position)) throwInput("light position must be finite");
    if (!(l.constant >= 0 && l.linear >= 0 && l.quadratic >= 0) || !std::isfinite(l.constant + l.linear + l.quadratic) ||
        l.constant + l.linear + l.quadratic <= 0)
      throwInput("light attenuation (", l.constant, ", ", l.linear, ", ", l.quadratic,
                 ") must be finite, non-negative and not all zero");
  }
  if (l.type == LightType::kSphere && !(l.radius > 0 && std::isfinite(l.radius)))
    throwInput("sphere light radius ", l.radius, " must be positive");
  if (l.type == LightType::kRect &&
      (!finite3(l.edgeU) || !finite3(l.edgeV) || !(glm::length(glm::cross(l.edgeU, l.edgeV)) > 0)))
    throwInput("rect light edges must be finite and not parallel");
  if (l.type == LightType::kSphere || l.type == LightType::kRect) {
    const int n = int(std::lround(std::sqrt(double(std::max(l.samples, 0)))));
    if (l.samples < 1 || l.samples > 1024 || n * n != l.samples)
      throwInput("area light samples ", l.samples, " must be a square (1, 4, 9, 16, … 1024)");
  }
  if (l.type == LightType::kSpot) {
    if (!((l.cutoff >= 0 && l.cutoff <= 90) || l.cutoff == 180))
      throwInput("spot cutoff ", l.cutoff, " must be in 0 … 90 degrees or 180");
    if (!(l.exponent >= 0 && l.exponent <= 128)) throwInput("spot exponent ", l.exponent, " must be in 0 … 128");
  }
}

void validate(const Material& m) {
  checkColor(m.ambient, "material ambient");
  checkColor(m.diffuse, "material diffuse");
  checkColor(m.specular, "material specular");
  checkColor(m.emission, "material emission");
  if (!(m.shininess >= 0 && m.shininess <= 10000))
    throwInput("shininess ", m.shininess, " must be in 0 … 10000");
  checkColor(m.reflective, "material reflective");
  checkColor(m.transmissive, "material transmissive");
  if (!(m.ior >= 1 && m.ior <= 10)) throwInput("ior ", m.ior, " must be in 1 … 10");
  if (!(std::isfinite(m.bumpScale))) throwInput("bump scale must be finite");
  if (!(std::isfinite(m.uvScale.x) && std::isfinite(m.uvScale.y))) throwInput("texture scale must be finite");
}

void validate(const Camera& c) {
  if (!finite3(c.position) || !finite3(c.lookAt) || !finite3(c.up)) throwInput("camera vectors must be finite");
  const dvec3 w = c.position - c.lookAt;
  if (glm::length(w) <= 0) throwInput("camera position and look_at coincide");
  if (glm::length(glm::cross(glm::normalize(w), c.up)) < 1e-9)
    throwInput("camera up is parallel to the view direction (or zero)");
  if (!c.orthographic && !(c.fov > 0 && c.fov < 180)) throwInput("camera fov ", c.fov, " must be in (0, 180) degrees");
  if (c.orthographic && !(c.height > 0 && std::isfinite(c.height)))
    throwInput("orthographic camera height ", c.height, " must be positive");
}

dmat4 makeTransform(const dvec3& t, const dvec3& r, const dvec3& s) {
  dmat4 m = glm::translate(dmat4(1.0), t);
  m = glm::rotate(m, glm::radians(r.z), dvec3(0, 0, 1));
  m = glm::rotate(m, glm::radians(r.y), dvec3(0, 1, 0));
  m = glm::rotate(m, glm::radians(r.x), dvec3(1, 0, 0));
  return glm::scale(m, s);
}

Camera frameBounds(const Bounds& b, double aspect, double fov) {
  Camera c;
  c.fov = fov;
  const dvec3 centre = b.empty ? dvec3(0) : 0.5 * (b.lo + b.hi);
  dvec3 half = b.empty ? dvec3(1) : 0.5 * (b.hi - b.lo);
  if (!(glm::length(half) > 0)) half = dvec3(1);
  const double az = glm::radians(35.0), el = glm::radians(25.0);
  const dvec3 w(std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el));  // towards the camera
  const dvec3 u = glm::normalize(glm::cross(c.up, w)), v = glm::cross(w, u);
  const double tanH = std::tan(glm::radians(fov) / 2), tanW = tanH * aspect;
  // The nearest distance at which every corner of the box projects inside
  // the frame, plus a 5% margin.
  double dist = 0;
  for (int k = 0; k < 8; ++k) {
    const dvec3 p((k & 1) ? half.x : -half.x, (k & 2) ? half.y : -half.y, (k & 4) ? half.z : -half.z);
    const double z = glm::dot(p, w);
    dist = std::max({dist, z + std::abs(glm::dot(p, u)) / tanW, z + std::abs(glm::dot(p, v)) / tanH});
  }
  dist = std::max(dist * 1.05, 1e-3 * glm::length(half));
  c.position = centre + w * dist;
  c.lookAt = centre;
  return c;
}

Light defaultSun() {
  Light l;
  l.type = LightType::kDirectional;
  l.direction = -glm::normalize(dvec3(-0.45, 0.8, 0.4));
  l.diffuse = vec3(1.0f, 0.96f, 0.9f);
  l.specular = vec3(0.6f);
  return l;
}

// ---------------------------------------------------------------------------
// Scene

namespace {

enum class Kind { kMesh, kGrid, kCurves, kSpheres };

struct SubGrid {
  std::uint32_t x0, y0, w, h;
};

struct Geom {
  Kind kind = Kind::kMesh;
  dmat4 transform{1.0};
  Bounds bounds;
  // Sources, consumed by commit().
  mesh::TriMesh mesh;
  Grid<float> grid;
  double heightScale = 1.0;
  mesh::CurveSet curves;
  std::vector<glm::dvec4> spheres;
  std::vector<Material> materials;
  // Built, re-centred float data.
  std::vector<vec3> pos;   // mesh and grid vertices (+ padding)
  std::vector<vec3> nrm;   // vertex normals; (0,0,0) = invalid
  std::vector<vec3> col;   // linear vertex colours (mesh), empty if none
  std::vector<vec2> uv;    // mesh UVs, empty if none
  dmat4 toObject{1.0};     // re-centred world → object space
  std::vector<std::uint32_t> idx;  // mesh indices (+ padding)
  std::vector<std::uint32_t> mat;  // per primitive material, empty: 0
  std::vector<vec4> pts;   // curve points / sphere centres with radius (+ padding)
  std::vector<std::uint32_t> seg;  // curve segment starts
  std::vector<SubGrid> subgrids;
  std::uint32_t gridWidth = 0, gridHeight = 0;
  std::int64_t primitives = 0;
};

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

double radiusScale(const dmat4& m) { return std::cbrt(std::abs(glm::determinant(glm::dmat3(m)))); }

void checkTransform(const dmat4& m) {
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      if (!std::isfinite(m[i][j])) throwInput("object transform is not finite");
  if (!(std::abs(glm::determinant(glm::dmat3(m))) > 0)) throwInput("object transform is singular (a zero scale?)");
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

struct Scene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<Geom> geoms;
  Bounds bounds;
  dvec3 centre{0.0};
  bool committed = false;
  std::int64_t invalidNormals = 0;

  Impl() {
    device = rtcNewDevice(nullptr);
    if (!device) throwInternal("cannot create an Embree device (error ", int(rtcGetDeviceError(nullptr)), ")");
    rtcSetDeviceErrorFunction(device, embreeError, nullptr);
  }
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
  int add(Geom&& g) {
    if (committed) throwInternal("render::Scene: add after commit");
    if (g.materials.empty()) g.materials.push_back(Material{});
    for (const Material& m : g.materials) validate(m);
    if (!g.bounds.empty) {
      grow(bounds, g.bounds.lo);
      grow(bounds, g.bounds.hi);
    }
    geoms.push_back(std::move(g));
    return static_cast<int>(geoms.size() - 1);
  }
  void build(Geom& g, BuildQuality quality);
};

Scene::Scene() : impl_(std::make_unique<Impl>()) {}
Scene::~Scene() = default;

int Scene::objectCount() const { return static_cast<int>(impl_->geoms.size()); }
Bounds Scene::bounds() const { return impl_->bounds; }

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

int Scene::addHeightfield(Grid<float> heights, double heightScale, const dmat4& transform, Material material) {
  checkTransform(transform);
  if (heights.width() < 2 || heights.height() < 2)
    throwInput("a height field needs at least 2×2 samples, got ", heights.width(), "×", heights.height());
  if (heights.size() > (std::int64_t(1) << 31)) throwInput("height field of ", heights.size(), " samples is too large");
  if (!std::isfinite(heightScale)) throwInput("height scale must be finite");
  Geom g;
  g.kind = Kind::kGrid;
  g.transform = transform;
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (std::int64_t i = 0; i < heights.size(); ++i) {
    const float h = heights.data()[i];
    if (!std::isfinite(h)) throwInput("height field sample ", i % heights.width(), ",", i / heights.width(), " is not finite");
    lo = std::min(lo, h);
    hi = std::max(hi, h);
  }
  const double s = heights.cellSpacing();
  const dvec2 o = heights.origin();
  const double x1 = double(heights.width() - 1) * s, z1 = double(heights.height() - 1) * s;
  for (int c = 0; c < 8; ++c) {
    const dvec3 local(o.x + ((c & 1) ? x1 : 0.0), ((c & 2) ? hi : lo) * heightScale, o.y + ((c & 4) ? z1 : 0.0));
    grow(g.bounds, apply(transform, local));
  }
  g.grid = std::move(heights);
  g.heightScale = heightScale;
  g.materials = {material};
  return impl_->add(std::move(g));
}

int Scene::addCurves(mesh::CurveSet c, const dmat4& transform, std::vector<Material> materials) {
  checkTransform(transform);
  if (c.radii.size() != c.points.size()) throwInternal("curve set: ", c.radii.size(), " radii for ", c.points.size(), " points");
  const double rs = radiusScale(transform);
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    const dvec3 p = apply(transform, c.origin + dvec3(c.points[i]));
    if (!finite3(p) || !std::isfinite(c.radii[i]) || c.radii[i] < 0) throwInput("curve point ", i, " is not finite");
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
    if (!finite3(p) || !std::isfinite(s.w) || s.w <= 0) throwInput("sphere centre and radius must be finite, radius > 0");
    grow(g.bounds, p - dvec3(s.w * rs));
    grow(g.bounds, p + dvec3(s.w * rs));
  }
  g.spheres = std::move(spheres);
  g.materials = {material};
  return impl_->add(std::move(g));
}

namespace {

RTCBuildQuality toEmbree(BuildQuality q) {
  return q == BuildQuality::kLow ? RTC_BUILD_QUALITY_LOW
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
  dmat4 T = glm::translate(dmat4(1.0), -centre) * M;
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
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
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
      g.uv = std::move(m.uvs);
      g.idx = std::move(m.indices);
      g.primitives = std::int64_t(g.idx.size() / 3);
      g.idx.insert(g.idx.end(), {0u, 0u, 0u});
      g.mat = std::move(m.materialIds);
      m = mesh::TriMesh{};
      geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
      rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, g.pos.data(), 0, sizeof(vec3), n);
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
      tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, H, 8), [&](const tbb::blocked_range<std::int64_t>& r) {
        for (std::int64_t y = r.begin(); y < r.end(); ++y) {
          const float* row = h.data() + y * W;
          const float* up = h.data() + std::max<std::int64_t>(y - 1, 0) * W;
          const float* dn = h.data() + std::min<std::int64_t>(y + 1, H - 1) * W;
          const double dz = double(std::min<std::int64_t>(y + 1, H - 1) - std::max<std::int64_t>(y - 1, 0)) * s;
          for (std::int64_t x = 0; x < W; ++x) {
            const std::size_t i = std::size_t(y * W + x);
            g.pos[i] = vec3(apply(T, dvec3(o.x + double(x) * s, double(row[x]) * hs, o.y + double(y) * s)));
            const std::int64_t xl = std::max<std::int64_t>(x - 1, 0), xr = std::min<std::int64_t>(x + 1, W - 1);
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
      rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, g.pos.data(), 0, sizeof(vec3),
                                 std::size_t(W * H));
      auto* grids = static_cast<RTCGrid*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_GRID, 0, RTC_FORMAT_GRID,
                                                                  sizeof(RTCGrid), g.subgrids.size()));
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
      rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, g.pts.data(), 0, sizeof(vec4),
                                 g.pts.size() - 1);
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
      rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, g.pts.data(), 0, sizeof(vec4),
                                 g.pts.size() - 1);
      break;
    }
  }
  checkDevice(device, "geometry set-up");
  rtcSetGeometryBuildQuality(geom, toEmbree(quality));
  rtcCommitGeometry(geom);
  rtcAttachGeometryByID(scene, geom, static_cast<unsigned>(&g - geoms.data()));
  rtcReleaseGeometry(geom);
  checkDevice(device, "geometry commit");
}

void Scene::commit(BuildQuality quality, Stats* stats) {
  Impl& s = *impl_;
  if (s.committed) throwInternal("render::Scene committed twice");
  StageTimer timer(stats, "bvh");
  s.centre = s.bounds.empty ? dvec3(0.0) : 0.5 * (s.bounds.lo + s.bounds.hi);
  s.scene = rtcNewScene(s.device);
  rtcSetSceneFlags(s.scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(s.scene, toEmbree(quality));
  std::int64_t counts[4] = {0, 0, 0, 0};
  for (Geom& g : s.geoms) {
    s.build(g, quality);
    counts[int(g.kind)] += g.primitives;
  }
  rtcCommitScene(s.scene);
  checkDevice(s.device, "BVH build");
  s.committed = true;
  if (stats) {
    stats->setCount("triangles", counts[0]);
    stats->setCount("grid_quads", counts[1]);
    stats->setCount("curve_segments", counts[2]);
    stats->setCount("spheres", counts[3]);
    stats->setCount("invalid_normals", s.invalidNormals);
  }
}

// ---------------------------------------------------------------------------
// Rendering

namespace {

// Wächter & Binder, "A Fast and Robust Method for Avoiding Self-Intersection",
// Ray Tracing Gems ch. 6: move p along the normal by a fixed number of ulps of
// its own coordinates (near zero, by a small absolute amount).
vec3 offsetRay(const vec3& p, const vec3& n) {
  constexpr float kOrigin = 1.0f / 32.0f, kFloatScale = 1.0f / 65536.0f, kIntScale = 256.0f;
  vec3 r;
  for (int i = 0; i < 3; ++i) {
    const auto of = static_cast<std::int32_t>(kIntScale * n[i]);
    const std::int32_t bits = std::bit_cast<std::int32_t>(p[i]);
    const float pi = std::bit_cast<float>(bits + (p[i] < 0 ? -of : of));
    r[i] = std::abs(p[i]) < kOrigin ? p[i] + kFloatScale * n[i] : pi;
  }
  return r;
}

struct LightRT {
  LightType type;
  vec3 toLight;  // directional: unit vector towards the light
  vec3 pos;      // point / spot / area centre, re-centred
  vec3 axis;     // spot axis (unit)
  float cosCutoff;
  bool spot;
  float exponent;
  vec3 ambient, diffuse, specular;
  float kc, kl, kq;
  bool shadows;
  float radius;      // sphere light
  vec3 edgeU, edgeV; // rect light
  int samples, n;    // area lights: n × n strata
};

struct Counters {
  std::int64_t primary = 0, shadow = 0, nan = 0, reflection = 0, refraction = 0, depthLimited = 0;
};

struct Tri {
  vec3 v[3];
  vec3 n[3];
  vec3 c[3];
  float b[3];
  std::uint32_t id[3];
};

// A shaded point: position, normals, material and (for triangles) the
// triangle for Gouraud shading, the terminator fix and texture coordinates.
struct Surface {
  vec3 p;
  vec3 ng;
  vec3 ns;
  vec3 tint{1.0f};     // vertex colour × texture
  vec3 texTint{1.0f};  // texture alone (Gouraud's vertices have their own colours)
  const Material* mat = nullptr;
  const Geom* geom = nullptr;
  Shading mode = Shading::kPhong;
  bool hasTri = false;
  bool front = true;  // the ray arrived on the side the geometric normal points to
  Tri tri;
  vec4 sphere{0.0f};  // spheres: centre, radius
};

struct CameraRT {
  vec3 origin, u, v, w;
  float halfW, halfH;
  bool ortho;
};

void primaryRay(const CameraRT& cam, float px, float py, int W, int H, vec3& org, vec3& dir) {
  const float x = (2.0f * px / float(W) - 1.0f) * cam.halfW;
  const float y = (1.0f - 2.0f * py / float(H)) * cam.halfH;
  if (cam.ortho) {
    org = cam.origin + x * cam.u + y * cam.v;
    dir = -cam.w;
  } else {
    org = cam.origin;
    dir = glm::normalize(x * cam.u + y * cam.v - cam.w);
  }
}

struct Ctx {
  const Scene::Impl* s;
  const Settings* settings;
  std::vector<LightRT> lights;
  vec3 camPos;  // re-centred
  bool ortho;
  vec3 orthoDir;
  CameraRT cam;
  int W = 1, H = 1;
  float footprint = 1.0f;  // pixel fraction a sample covers (1/n)
  glm::dmat3 envRotate{1.0};
  vec3 sunDir{0.0f};
  float cosSun = 1.0f;
};

// Where a primary ray's neighbours (one sample spacing away) land.
struct Differential {
  float sx, sy;
};

// A single ray from org along dir, unbounded, no hit yet.
RTCRayHit rayHit(const vec3& org, const vec3& dir) {
  RTCRayHit rh;
  rh.ray.org_x = org.x, rh.ray.org_y = org.y, rh.ray.org_z = org.z;
  rh.ray.dir_x = dir.x, rh.ray.dir_y = dir.y, rh.ray.dir_z = dir.z;
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = std::numeric_limits<float>::infinity();
  rh.ray.time = 0.0f;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

bool occluded(const Ctx& ctx, const vec3& org, const vec3& dir, float tfar, Counters& k) {
  RTCIntersectContext ic;
  rtcInitIntersectContext(&ic);
  RTCRay ray = rayHit(org, dir).ray;
  ray.tfar = tfar;
  ++k.shadow;
  rtcOccluded1(ctx.s->scene, &ic, &ray);
  return ray.tfar < 0.0f;
}

constexpr float kTwoPi = 6.28318530717958647692f;

// Equirectangular coordinates of a direction (see Environment).
dvec2 equirect(const dvec3& d) {
  return {0.5 + std::atan2(d.x, -d.z) / (2.0 * 3.14159265358979323846),
          1.0 - std::acos(std::clamp(d.y, -1.0, 1.0)) / 3.14159265358979323846};
}

vec3 environment(const Ctx& ctx, const vec3& dir) {
  const Environment& e = ctx.settings->environment;
  switch (e.type) {
    case Environment::Type::kBackground: return ctx.settings->background;
    case Environment::Type::kSky: {
      if (glm::dot(dir, ctx.sunDir) >= ctx.cosSun) return e.sunColor * e.intensity;
      if (dir.y < 0) return e.ground * e.intensity;
      return glm::mix(e.horizon, e.zenith, std::sqrt(std::clamp(dir.y, 0.0f, 1.0f))) * e.intensity;
    }
    case Environment::Type::kImage: {
      TexCoord t;
      t.uv = equirect(ctx.envRotate * dvec3(dir));
      return e.image->eval(t, Filter::kBilinear) * e.intensity;
    }
  }
  return ctx.settings->background;
}

// 2D stratified sample k of n × n with a jitter hashed from `seed`.
vec2 stratum(int k, int n, std::uint64_t seed) {
  const std::uint64_t h = rng::hash(seed, k, n, 0x1A4Eull);
  const float jx = float(h >> 40) * 0x1p-24f, jy = float((h >> 16) & 0xFFFFFFu) * 0x1p-24f;
  return {(float(k % n) + jx) / float(n), (float(k / n) + jy) / float(n)};
}

std::uint64_t pointSeed(const vec3& p) {
  return rng::mix64((std::uint64_t(std::bit_cast<std::uint32_t>(p.x)) << 32) ^
                    (std::uint64_t(std::bit_cast<std::uint32_t>(p.y)) << 16) ^ std::bit_cast<std::uint32_t>(p.z));
}

// OpenGL's lighting equation at one point: p (for distances), n the lighting
// normal, v towards the viewer, shadowFrom the shadow-ray origin before the
// offset, ng the geometric normal (offset direction). Area lights average
// N stratified point samples, each with its own shadow ray.
vec3 light(const Ctx& ctx, const vec3& p, const vec3& n, const vec3& v, const Material& m, const vec3& tint,
           const vec3& shadowFrom, const vec3& ng, Counters& k) {
  const Settings& st = *ctx.settings;
  vec3 c = m.emission + m.ambient * tint * st.globalAmbient;
  const vec3 kd = m.diffuse * tint, ka = m.ambient * tint;
  const bool spec = m.specular != vec3(0.0f);
  // Always to the lit side of the geometric normal (ng is oriented with the
  // shading normal, and ndl > 0 where it is used): in the terminator region,
  // where the facet faces away but the smooth normal does not, an offset
  // towards the light would start the ray inside the surface.
  const vec3 off = offsetRay(shadowFrom, ng);
  // Diffuse + specular from direction l (unit), shadowed up to `target`.
  auto direct = [&](const LightRT& L, const vec3& l, float dist, bool castShadow) -> vec3 {
    const float ndl = glm::dot(n, l);
    if (!(ndl > 0.0f)) return vec3(0.0f);
    if (castShadow) {
      const float tfar = std::isinf(dist) ? dist : glm::length(p + dist * l - off) * (1.0f - 1.0f / 65536.0f);
      if (occluded(ctx, off, l, tfar, k)) return vec3(0.0f);
    }
    vec3 term = kd * L.diffuse * ndl;
    if (spec) {
      float s;
      if (st.highlight == Highlight::kPhong) {
        const vec3 r = 2.0f * ndl * n - l;
        s = std::max(glm::dot(r, v), 0.0f);
      } else {
        const vec3 h = l + v;
        const float hl = glm::length(h);
        s = hl > 0.0f ? std::max(glm::dot(n, h / hl), 0.0f) : 0.0f;
      }
      s = std::min(s, 1.0f);
      term += m.specular * L.specular * std::pow(s, m.shininess);
    }
    return term;
  };
  auto attenuation = [](const LightRT& L, float dist) {
    return 1.0f / std::max(L.kc + L.kl * dist + L.kq * dist * dist, 1e-30f);
  };
  for (const LightRT& L : ctx.lights) {
    if (L.type == LightType::kDirectional) {
      c += ka * L.ambient + direct(L, L.toLight, std::numeric_limits<float>::infinity(), L.shadows);
      continue;
    }
    if (L.type == LightType::kPoint || L.type == LightType::kSpot) {
      const vec3 d = L.pos - p;
      const float dist = glm::length(d);
      const vec3 l = dist > 0 ? d / dist : n;
      float att = attenuation(L, dist);
      if (L.spot) {
        const float ca = -glm::dot(l, L.axis);
        if (ca < L.cosCutoff) continue;  // outside the cone: nothing, ambient included
        att *= L.exponent == 0.0f ? 1.0f : std::pow(std::max(ca, 0.0f), L.exponent);
      }
      if (att == 0.0f) continue;
      c += att * (ka * L.ambient + direct(L, l, dist, L.shadows));
      continue;
    }
    // Area lights: sphere (samples on the disk facing p) or rectangle.
    vec3 a(0.0f), bvec(0.0f);
    const vec3 toP = p - L.pos;
    const float centreDist = glm::length(toP);
    if (L.type == LightType::kSphere) {
      const vec3 w = centreDist > 0 ? toP / centreDist : vec3(0, 1, 0);
      a = glm::normalize(std::abs(w.x) > 0.5f ? glm::cross(w, vec3(0, 1, 0)) : glm::cross(w, vec3(1, 0, 0)));
      bvec = glm::cross(w, a);
    }
    const std::uint64_t seed = pointSeed(p);
    vec3 sum(0.0f);
    for (int i = 0; i < L.samples; ++i) {
      const vec2 u = stratum(i, L.n, seed);
      vec3 q;
      if (L.type == LightType::kRect) {
        q = L.pos + (u.x - 0.5f) * L.edgeU + (u.y - 0.5f) * L.edgeV;
      } else if (centreDist <= L.radius) {
        q = L.pos;
      } else {
        // Concentric map of the square onto the disk (Shirley & Chiu 1997).
        const float sx = 2 * u.x - 1, sy = 2 * u.y - 1;
        float r, phi;
        if (sx == 0 && sy == 0) r = 0, phi = 0;
        else if (std::abs(sx) > std::abs(sy)) r = sx, phi = (kTwoPi / 8) * (sy / sx);
        else r = sy, phi = (kTwoPi / 4) - (kTwoPi / 8) * (sx / sy);
        q = L.pos + L.radius * r * (std::cos(phi) * a + std::sin(phi) * bvec);
      }
      const vec3 d = q - p;
      const float dist = glm::length(d);
      const vec3 l = dist > 0 ? d / dist : n;
      sum += attenuation(L, dist) * direct(L, l, dist, L.shadows);
    }
    c += attenuation(L, centreDist) * ka * L.ambient + sum / float(L.samples);
  }
  return c;
}

// Hanika, "Hacking the shadow terminator" (Ray Tracing Gems II ch. 4): lift
// the shadow-ray origin onto the interpolated tangent planes of the vertices.
vec3 terminatorOrigin(const Tri& t, const vec3& p) {
  vec3 q = p;
  for (int i = 0; i < 3; ++i) {
    const float d = std::min(0.0f, glm::dot(p - t.v[i], t.n[i]));
    q -= t.b[i] * d * t.n[i];
  }
  return q;
}

vec3 viewDir(const Ctx& ctx, const vec3& p) {
  if (ctx.ortho) return -ctx.orthoDir;
  const vec3 d = ctx.camPos - p;
  const float len = glm::length(d);
  return len > 0 ? d / len : -ctx.orthoDir;
}

const Material& materialOf(const Geom& g, std::uint32_t prim) {
  const std::uint32_t id = g.mat.empty() ? 0u : g.mat[prim];
  return g.materials[std::min<std::size_t>(id, g.materials.size() - 1)];
}

// --- Texture coordinates ------------------------------------------------------

dvec2 gridUv(const Geom& g, std::uint32_t id) {
  const std::uint32_t x = id % g.gridWidth, y = id / g.gridWidth;
  return {double(x) / double(g.gridWidth - 1), 1.0 - double(y) / double(g.gridHeight - 1)};
}

bool hasVertexUv(const Geom& g) { return g.kind == Kind::kGrid || (g.kind == Kind::kMesh && !g.uv.empty()); }

dvec2 vertexUv(const Geom& g, std::uint32_t id) { return g.kind == Kind::kGrid ? gridUv(g, id) : dvec2(g.uv[id]); }

// The material's coordinates at point q (re-centred world) of surface s.
dvec2 mapUv(const Surface& s, const vec3& q) {
  const Material& m = *s.mat;
  const Geom& g = *s.geom;
  dvec2 uv;
  Mapping mapping = m.mapping;
  if (mapping == Mapping::kUv && !(s.hasTri && hasVertexUv(g))) mapping = g.kind == Kind::kSpheres ? Mapping::kSpherical : Mapping::kPlanar;
  if (mapping == Mapping::kUv) {
    // Barycentrics of q in the triangle's plane (extrapolated outside it).
    const vec3 e1 = s.tri.v[1] - s.tri.v[0], e2 = s.tri.v[2] - s.tri.v[0], w = q - s.tri.v[0];
    const double d00 = glm::dot(e1, e1), d01 = glm::dot(e1, e2), d11 = glm::dot(e2, e2);
    const double d20 = glm::dot(w, e1), d21 = glm::dot(w, e2);
    const double den = d00 * d11 - d01 * d01;
    const double b1 = den != 0 ? (d11 * d20 - d01 * d21) / den : 0, b2 = den != 0 ? (d00 * d21 - d01 * d20) / den : 0;
    uv = (1 - b1 - b2) * vertexUv(g, s.tri.id[0]) + b1 * vertexUv(g, s.tri.id[1]) + b2 * vertexUv(g, s.tri.id[2]);
  } else {
    const dvec3 o = dvec3(g.toObject * glm::dvec4(dvec3(q), 1.0));
    const dvec3 c = g.kind == Kind::kSpheres ? dvec3(g.toObject * glm::dvec4(dvec3(vec3(s.sphere)), 1.0)) : dvec3(0.0);
    const dvec3 r = o - c;
    switch (mapping) {
      case Mapping::kPlanar: uv = {o.x, -o.z}; break;
      case Mapping::kSpherical: {
        const double len = glm::length(r);
        uv = equirect(len > 0 ? r / len : dvec3(0, 1, 0));
        break;
      }
      case Mapping::kCylindrical: uv = {0.5 + std::atan2(r.x, -r.z) / (2 * 3.14159265358979323846), r.y}; break;
      case Mapping::kUv: break;
    }
  }
  return uv * dvec2(m.uvScale);
}

// Seam-aware difference of two coordinates of a periodic (angular) mapping.
vec2 uvDelta(dvec2 a, dvec2 b, bool periodicU) {
  dvec2 d = a - b;
  if (periodicU) d.x -= std::round(d.x);
  return vec2(d);
}

// Blinn 1978: the surface displaced by h along n has the normal
// (P_u + h_u n) × (P_v + h_v n) ≈ P_u×P_v + h_u (n×P_v) + h_v (P_u×n),
// h from central differences of the height texture around tc.
vec3 bumpNormal(const vec3& n, const vec3& pu, const vec3& pv, const Material& m, const TexCoord& tc) {
  const double res = m.bump->resolution();
  const double h = res > 0 ? 1.0 / res : 1e-4;
  auto height = [&](double du, double dv) {
    TexCoord q = tc;
    q.uv += dvec2(du, dv);
    q.dx = q.dy = vec2(0.0f);
    return double(m.bump->eval(q, Filter::kBilinear).x) * double(m.bumpScale);
  };
  const float hu = float((height(h, 0) - height(-h, 0)) / (2 * h));
  const float hv = float((height(0, h) - height(0, -h)) / (2 * h));
  const vec3 base = glm::cross(pu, pv);
  const vec3 bumped = base + hu * glm::cross(n, pv) + hv * glm::cross(pu, n);
  const float sign = glm::dot(base, n) < 0 ? -1.0f : 1.0f;
  const float len = glm::length(bumped);
  return len > 0 && std::isfinite(len) ? sign * bumped / len : n;
}

// P_u, P_v from two surface steps e1, e2 and the uv steps d1, d2 they make.
bool tangentsFrom(const vec3& e1, const vec3& e2, const dvec2& d1, const dvec2& d2, vec3& pu, vec3& pv) {
  const double det = d1.x * d2.y - d1.y * d2.x;
  if (det == 0 || !std::isfinite(det)) return false;
  pu = vec3((dvec3(e1) * d2.y - dvec3(e2) * d1.y) / det);
  pv = vec3((dvec3(e2) * d1.x - dvec3(e1) * d2.x) / det);
  return true;
}

// Textures and bump mapping at a surface point: the tint multiplier and the
// bumped shading normal. diff: the primary ray's neighbours for the footprint.
void applyTextures(const Ctx& ctx, Surface& s, const Differential* diff) {
  const Material& m = *s.mat;
  if (!ctx.settings->textures || (!m.texture && !m.bump)) return;
  TexCoord tc;
  tc.uv = mapUv(s, s.p);
  tc.p = dvec3(s.geom->toObject * glm::dvec4(dvec3(s.p), 1.0));
  const bool periodic = m.mapping == Mapping::kSpherical || m.mapping == Mapping::kCylindrical ||
                        (m.mapping == Mapping::kUv && s.geom->kind == Kind::kSpheres);
  if (diff) {
    // Ray differentials: where the rays half a sample spacing to either side
    // meet the tangent plane (central differences: exact to second order).
    auto onPlane = [&](float dxp, float dyp, dvec2& uvOut) {
      vec3 o, d;
      primaryRay(ctx.cam, diff->sx + dxp, diff->sy + dyp, ctx.W, ctx.H, o, d);
      const float den = glm::dot(d, s.ng);
      if (std::abs(den) < 1e-8f) return false;
      const float t = glm::dot(s.p - o, s.ng) / den;
      if (!(t > 0) || !std::isfinite(t)) return false;
      uvOut = mapUv(s, o + t * d);
      return std::isfinite(uvOut.x) && std::isfinite(uvOut.y);
    };
    auto derivative = [&](float ex, float ey, vec2& out) {
      dvec2 a, b;
      const float h = 0.5f * ctx.footprint;
      if (onPlane(ex * h, ey * h, a) && onPlane(-ex * h, -ey * h, b)) out = uvDelta(a, b, periodic);
    };
    derivative(1, 0, tc.dx);
    derivative(0, 1, tc.dy);
  }
  if (m.texture) {
    s.texTint = m.texture->eval(tc, m.filter);
    s.tint *= s.texTint;
  }
  if (m.bump && !s.hasTri && s.geom->kind == Kind::kSpheres) {
    // No triangle to take P_u, P_v from: estimate them from the mapping at
    // two nearby points on the tangent plane (a Jacobian inverted).
    const vec3 n = s.ns;
    const vec3 t1 = glm::normalize(std::abs(n.x) < 0.9f ? glm::cross(n, vec3(1, 0, 0)) : glm::cross(n, vec3(0, 1, 0)));
    const vec3 t2 = glm::cross(n, t1);
    const float e = 1e-3f * s.sphere.w;
    const dvec2 j1 = dvec2(uvDelta(mapUv(s, s.p + e * t1), tc.uv, periodic));
    const dvec2 j2 = dvec2(uvDelta(mapUv(s, s.p + e * t2), tc.uv, periodic));
    vec3 pu, pv;
    if (tangentsFrom(e * t1, e * t2, j1, j2, pu, pv)) s.ns = bumpNormal(n, pu, pv, m, tc);
  }
  if (m.bump && s.hasTri && s.mode != Shading::kGouraud) {
    dvec2 uv[3];
    for (int i = 0; i < 3; ++i) {
      uv[i] = mapUv(s, s.tri.v[i]);
      if (periodic) uv[i].x = tc.uv.x + std::remainder(uv[i].x - tc.uv.x, 1.0);
    }
    vec3 pu, pv;
    if (tangentsFrom(s.tri.v[1] - s.tri.v[0], s.tri.v[2] - s.tri.v[0], uv[1] - uv[0], uv[2] - uv[0], pu, pv))
      s.ns = bumpNormal(s.ns, pu, pv, m, tc);
  }
}

// Builds the surface at a hit. org/dir/t: the ray; u, v, Ng: Embree's hit.
Surface surfaceAt(const Ctx& ctx, unsigned geomID, unsigned primID, float u, float v, const vec3& embreeNg,
                  const vec3& org, const vec3& dir, float t) {
  const Geom& g = ctx.s->geoms[geomID];
  Surface s;
  s.geom = &g;
  s.mat = &materialOf(g, primID);
  s.mode = ctx.settings->forceShading ? ctx.settings->shading : s.mat->shading.value_or(ctx.settings->shading);
  std::uint32_t* vi = s.tri.id;
  bool tri = false;
  if (g.kind == Kind::kMesh) {
    vi[0] = g.idx[3 * std::size_t(primID)];
    vi[1] = g.idx[3 * std::size_t(primID) + 1];
    vi[2] = g.idx[3 * std::size_t(primID) + 2];
    s.tri.b[0] = 1.0f - u - v, s.tri.b[1] = u, s.tri.b[2] = v;
    tri = true;
  } else if (g.kind == Kind::kGrid) {
    const SubGrid& sg = g.subgrids[primID];
    const float gx = u * float(sg.w - 1), gy = v * float(sg.h - 1);
    const std::uint32_t ix = std::min<std::uint32_t>(std::uint32_t(std::max(gx, 0.0f)), sg.w - 2);
    const std::uint32_t iy = std::min<std::uint32_t>(std::uint32_t(std::max(gy, 0.0f)), sg.h - 2);
    const float fu = std::clamp(gx - float(ix), 0.0f, 1.0f), fv = std::clamp(gy - float(iy), 0.0f, 1.0f);
    const std::uint32_t i00 = (sg.y0 + iy) * g.gridWidth + sg.x0 + ix;
    if (fu + fv <= 1.0f) {
      vi[0] = i00, vi[1] = i00 + 1, vi[2] = i00 + g.gridWidth;
      s.tri.b[0] = 1.0f - fu - fv, s.tri.b[1] = fu, s.tri.b[2] = fv;
    } else {
      vi[0] = i00 + g.gridWidth + 1, vi[1] = i00 + g.gridWidth, vi[2] = i00 + 1;
      s.tri.b[0] = fu + fv - 1.0f, s.tri.b[1] = 1.0f - fu, s.tri.b[2] = 1.0f - fv;
    }
    tri = true;
  }
  if (tri) {
    s.hasTri = true;
    vec3 nsum(0.0f);
    bool allValid = true;
    for (int i = 0; i < 3; ++i) {
      s.tri.v[i] = g.pos[vi[i]];
      s.tri.n[i] = g.nrm[vi[i]];
      if (s.tri.n[i] == vec3(0.0f)) allValid = false;
      s.tri.c[i] = (g.col.empty() || !s.mat->vertexColors) ? vec3(1.0f) : g.col[vi[i]];
      nsum += s.tri.b[i] * s.tri.n[i];
    }
    s.p = s.tri.b[0] * s.tri.v[0] + s.tri.b[1] * s.tri.v[1] + s.tri.b[2] * s.tri.v[2];
    vec3 ng = glm::cross(s.tri.v[1] - s.tri.v[0], s.tri.v[2] - s.tri.v[0]);
    float len = glm::length(ng);
    if (!(len > 0) || !std::isfinite(len)) {
      ng = embreeNg;
      len = glm::length(ng);
    }
    ng = len > 0 && std::isfinite(len) ? ng / len : -dir;
    const float nl = glm::length(nsum);
    if (allValid && nl > 0 && glm::dot(ng, nsum) < 0) ng = -ng;
    s.ng = ng;
    for (int i = 0; i < 3; ++i)
      if (s.tri.n[i] == vec3(0.0f)) s.tri.n[i] = ng;
    s.ns = (s.mode == Shading::kFlat || !allValid || !(nl > 1e-20f)) ? ng : nsum / nl;
    if (s.mode == Shading::kFlat) {
      for (auto& n : s.tri.n) n = ng;
    }
    s.tint = s.tri.b[0] * s.tri.c[0] + s.tri.b[1] * s.tri.c[1] + s.tri.b[2] * s.tri.c[2];
  } else if (g.kind == Kind::kSpheres) {
    const vec4 c = g.pts[primID];
    s.sphere = c;
    const vec3 q = org + t * dir - vec3(c);
    const float ql = glm::length(q);
    s.ng = ql > 0 ? q / ql : -dir;
    s.p = vec3(c) + c.w * s.ng;
    s.ns = s.ng;
  } else {
    const float nl = glm::length(embreeNg);
    s.ng = nl > 0 && std::isfinite(nl) ? embreeNg / nl : -dir;
    s.p = org + t * dir;
    s.ns = s.ng;
  }
  s.front = glm::dot(s.ng, dir) <= 0;
  // Two-sided lighting: a face seen from behind is lit as its other side.
  if (s.mat->twoSided && !s.front) {
    s.ng = -s.ng;
    s.ns = -s.ns;
    for (auto& n : s.tri.n) n = -n;
  }
  return s;
}

vec3 reflect(const vec3& d, const vec3& n) { return d - 2.0f * glm::dot(d, n) * n; }

// Snell's law; false at total internal reflection. eta = n_from / n_to;
// n faces the incoming ray (dot(d, n) < 0).
bool refract(const vec3& d, const vec3& n, float eta, vec3& out) {
  const float cosi = -glm::dot(d, n);
  const float k = 1.0f - eta * eta * (1.0f - cosi * cosi);
  if (k < 0.0f) return false;
  out = glm::normalize(eta * d + (eta * cosi - std::sqrt(k)) * n);
  return true;
}

float maxc(const vec3& v) { return std::max({v.x, v.y, v.z}); }

struct Sample {
  vec3 color;
  float depth;
  vec3 normal;
  float id;
};

vec3 traceRay(const Ctx& ctx, const vec3& org, const vec3& dir, int depth, float weight, Counters& k);

vec3 shade(const Ctx& ctx, Surface& s, const vec3& dir, const vec3& v, int depth, float weight,
           const Differential* diff, Counters& k) {
  applyTextures(ctx, s, diff);
  const Material& m = *s.mat;
  vec3 c;
  if (s.mode == Shading::kGouraud && s.hasTri) {
    c = vec3(0.0f);
    for (int i = 0; i < 3; ++i) {
      const vec3 vi = viewDir(ctx, s.tri.v[i]);
      c += s.tri.b[i] * light(ctx, s.tri.v[i], s.tri.n[i], vi, m, s.tri.c[i] * s.texTint, s.tri.v[i], s.ng, k);
    }
  } else {
    vec3 from = s.p;
    if (s.mode == Shading::kPhong && s.hasTri && ctx.settings->terminatorFix) from = terminatorOrigin(s.tri, s.p);
    c = light(ctx, s.p, s.ns, v, m, s.tint, from, s.ng, k);
  }
  const bool specular = m.reflective != vec3(0.0f) || m.transmissive != vec3(0.0f);
  if (!specular) return c;
  if (depth >= ctx.settings->maxDepth) {
    ++k.depthLimited;
    return c;
  }
  // The normal facing the incoming ray, for reflection and refraction.
  vec3 n = glm::dot(dir, s.ns) < 0 ? s.ns : -s.ns;
  const vec3 ngFacing = glm::dot(dir, s.ng) < 0 ? s.ng : -s.ng;
  auto bounce = [&](const vec3& d, float w) {
    const vec3 o = offsetRay(s.p, glm::dot(d, ngFacing) > 0 ? ngFacing : -ngFacing);
    return traceRay(ctx, o, d, depth + 1, w, k);
  };
  vec3 result = c;
  if (m.reflective != vec3(0.0f) && weight * maxc(m.reflective) > ctx.settings->minWeight) {
    vec3 r = reflect(dir, n);
    if (glm::dot(r, ngFacing) <= 0) r = reflect(dir, ngFacing);  // shading normal bent past the horizon
    ++k.reflection;
    result += m.reflective * bounce(r, weight * maxc(m.reflective));
  }
  if (m.transmissive != vec3(0.0f)) {
    // Opacity 1 − kt: the surface over what is behind it.
    result -= m.transmissive * c;
    if (weight * maxc(m.transmissive) > ctx.settings->minWeight) {
      const float eta = s.front ? 1.0f / m.ior : m.ior;
      vec3 t;
      if (!refract(dir, n, eta, t)) t = reflect(dir, n);  // total internal reflection
      ++k.refraction;
      result += m.transmissive * bounce(t, weight * maxc(m.transmissive));
    }
  }
  return result;
}

Sample shadeHit(const Ctx& ctx, unsigned geomID, unsigned primID, float u, float v, const vec3& Ng, const vec3& org,
                const vec3& dir, float t, int depth, float weight, const Differential* diff, Counters& k) {
  if (geomID == RTC_INVALID_GEOMETRY_ID) {
    const vec3 env = (depth == 0 && ctx.settings->environment.type == Environment::Type::kBackground)
                         ? ctx.settings->background
                         : environment(ctx, dir);
    return {env, std::numeric_limits<float>::infinity(), vec3(0.0f), -1.0f};
  }
  Surface s = surfaceAt(ctx, geomID, primID, u, v, Ng, org, dir, t);
  vec3 c = shade(ctx, s, dir, ctx.ortho && depth == 0 ? -dir : viewDir(ctx, s.p), depth, weight, diff, k);
  if (!finite3(c)) {
    ++k.nan;
    c = vec3(0.0f);
  }
  return {c, t, s.ns, float(geomID)};
}

vec3 traceRay(const Ctx& ctx, const vec3& org, const vec3& dir, int depth, float weight, Counters& k) {
  RTCIntersectContext ic;
  rtcInitIntersectContext(&ic);
  RTCRayHit rh = rayHit(org, dir);
  rtcIntersect1(ctx.s->scene, &ic, &rh);
  return shadeHit(ctx, rh.hit.geomID, rh.hit.primID, rh.hit.u, rh.hit.v, vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z),
                  org, dir, rh.ray.tfar, depth, weight, nullptr, k)
      .color;
}

std::vector<LightRT> lightsRT(const std::vector<Light>& lights, const Settings& st, const dvec3& centre) {
  std::vector<LightRT> out;
  for (const Light& l : lights) {
    LightRT r{};
    r.type = l.type;
    r.toLight = (l.type == LightType::kDirectional) ? vec3(-glm::normalize(l.direction)) : vec3(0.0f);
    r.pos = vec3(l.position - centre);
    r.axis = l.type == LightType::kSpot ? vec3(glm::normalize(l.direction)) : vec3(0.0f);
    r.spot = l.type == LightType::kSpot && l.cutoff < 180.0;
    r.cosCutoff = r.spot ? float(std::cos(glm::radians(l.cutoff))) : -2.0f;
    r.exponent = float(l.exponent);
    r.ambient = l.ambient, r.diffuse = l.diffuse, r.specular = l.specular;
    r.kc = float(l.constant), r.kl = float(l.linear), r.kq = float(l.quadratic);
    r.shadows = st.shadows && l.shadows;
    r.radius = float(l.radius);
    r.edgeU = vec3(l.edgeU), r.edgeV = vec3(l.edgeV);
    r.samples = l.samples;
    r.n = int(std::lround(std::sqrt(double(l.samples))));
    out.push_back(r);
  }
  return out;
}

}  // namespace

namespace {

Ctx makeContext(const Scene::Impl& s, const Camera& camera, const std::vector<Light>& lights, const Settings& st) {
  Ctx ctx{};
  ctx.s = &s;
  ctx.settings = &st;
  ctx.lights = lightsRT(lights, st, s.centre);
  const dvec3 w = glm::normalize(camera.position - camera.lookAt);
  const dvec3 u = glm::normalize(glm::cross(camera.up, w));
  const dvec3 v = glm::cross(w, u);
  CameraRT& cam = ctx.cam;
  cam.origin = vec3(camera.position - s.centre);
  cam.u = vec3(u), cam.v = vec3(v), cam.w = vec3(w);
  cam.ortho = camera.orthographic;
  const double aspect = double(st.width) / double(st.height);
  cam.halfH = camera.orthographic ? float(camera.height / 2) : float(std::tan(glm::radians(camera.fov) / 2));
  cam.halfW = float(cam.halfH * aspect);
  ctx.ortho = camera.orthographic;
  ctx.camPos = cam.origin;
  ctx.orthoDir = -cam.w;
  ctx.W = st.width, ctx.H = st.height;
  ctx.footprint = 1.0f / float(std::lround(std::sqrt(double(st.spp))));
  const Environment& e = st.environment;
  ctx.envRotate = glm::dmat3(glm::rotate(dmat4(1.0), glm::radians(-e.rotate), dvec3(0, 1, 0)));
  if (glm::length(e.sunDirection) > 0) ctx.sunDir = vec3(glm::normalize(e.sunDirection));
  ctx.cosSun = float(std::cos(glm::radians(double(e.sunAngle) / 2)));
  return ctx;
}

}  // namespace

std::vector<Scene::PathVertex> Scene::followPath(const dvec3& org, const dvec3& dir, int maxDepth) const {
  const Impl& s = *impl_;
  if (!s.committed) throwInternal("render::Scene::followPath before commit");
  static const Settings st;
  Camera camera;
  const Ctx ctx = makeContext(s, camera, {}, st);
  std::vector<PathVertex> path;
  vec3 o = vec3(org - s.centre), d = vec3(glm::normalize(dir));
  RTCIntersectContext ic;
  rtcInitIntersectContext(&ic);
  for (int depth = 0; depth < maxDepth; ++depth) {
    RTCRayHit rh = rayHit(o, d);
    rtcIntersect1(s.scene, &ic, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) break;
    const Surface surf = surfaceAt(ctx, rh.hit.geomID, rh.hit.primID, rh.hit.u, rh.hit.v,
                                   vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z), o, d, rh.ray.tfar);
    const Material& m = *surf.mat;
    const vec3 n = glm::dot(d, surf.ns) < 0 ? surf.ns : -surf.ns;
    const vec3 ngFacing = glm::dot(d, surf.ng) < 0 ? surf.ng : -surf.ng;
    PathVertex pv;
    pv.point = dvec3(surf.p) + s.centre;
    vec3 next;
    if (m.transmissive != vec3(0.0f)) {
      if (!refract(d, n, surf.front ? 1.0f / m.ior : m.ior, next)) {
        next = reflect(d, n);
        pv.totalInternalReflection = true;
      }
    } else if (m.reflective != vec3(0.0f)) {
      next = reflect(d, n);
    } else {
      pv.direction = dvec3(0.0);
      path.push_back(pv);
      break;
    }
    pv.direction = dvec3(next);
    path.push_back(pv);
    o = offsetRay(surf.p, glm::dot(next, ngFacing) > 0 ? ngFacing : -ngFacing);
    d = next;
  }
  return path;
}

Frame Scene::render(const Camera& camera, const std::vector<Light>& lights, const Settings& st, Stats* stats,
                    ProgressSink* progress) const {
  const Impl& s = *impl_;
  if (!s.committed) throwInternal("render::Scene::render before commit");
  validate(st);
  validate(camera);
  for (const Light& l : lights) validate(l);
  const int W = st.width, H = st.height;
  const std::uint64_t pixels = std::uint64_t(W) * std::uint64_t(H);
  checkMemory(pixels * 4 * (3 + (st.aovDepth ? 1 : 0) + (st.aovNormal ? 3 : 0) + (st.aovId ? 1 : 0)) +
                  (st.spp > 1 ? pixels * 4 : 0),
              "the rendered image");

  const int n = static_cast<int>(std::lround(std::sqrt(double(st.spp))));
  Ctx ctx = makeContext(s, camera, lights, st);
  const CameraRT& cam = ctx.cam;

  Frame f;
  f.width = W, f.height = H;
  f.color.assign(pixels * 3, 0.0f);
  if (st.aovDepth) f.depth.assign(pixels, 0.0f);
  if (st.aovNormal) f.normal.assign(pixels * 3, 0.0f);
  if (st.aovId) f.id.assign(pixels, -1.0f);
  std::vector<float> stderrs(st.spp > 1 ? pixels : 0);

  constexpr int kTile = 16;
  const int tilesX = (W + kTile - 1) / kTile, tilesY = (H + kTile - 1) / kTile;
  std::atomic<std::int64_t> primary{0}, shadow{0}, nans{0}, reflection{0}, refraction{0}, depthLimited{0};
  Progress prog(progress, "render", std::int64_t(tilesX) * tilesY);
  Timer timer;
  const float inv = 1.0f / float(st.spp);

  auto renderTile = [&](int tile) {
#ifdef PROC_HAVE_MXCSR
    const unsigned csr = _mm_getcsr();
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
#endif
    Counters k;
    const int tx0 = (tile % tilesX) * kTile, ty0 = (tile / tilesX) * kTile;
    const int tx1 = std::min(tx0 + kTile, W), ty1 = std::min(ty0 + kTile, H);
    // Per pixel of the tile: running sums for the mean and its variance.
    vec3 sum[kTile * kTile];
    float sumY[kTile * kTile], sumY2[kTile * kTile];
    for (int i = 0; i < kTile * kTile; ++i) sum[i] = vec3(0.0f), sumY[i] = 0, sumY2[i] = 0;
    auto record = [&](int px, int py, int sample, const Sample& r) {
      const int li = (py - ty0) * kTile + (px - tx0);
      sum[li] += r.color;
      const float Y = 0.2126f * r.color.x + 0.7152f * r.color.y + 0.0722f * r.color.z;
      sumY[li] += Y;
      sumY2[li] += Y * Y;
      if (sample == 0) {
        const std::size_t pi = std::size_t(py) * std::size_t(W) + std::size_t(px);
        if (st.aovDepth) f.depth[pi] = r.depth;
        if (st.aovNormal) f.normal[3 * pi] = r.normal.x, f.normal[3 * pi + 1] = r.normal.y, f.normal[3 * pi + 2] = r.normal.z;
        if (st.aovId) f.id[pi] = r.id;
      }
    };
    auto samplePos = [&](int px, int py, int sample, float& sx, float& sy) {
      if (n == 1) {
        sx = float(px) + 0.5f, sy = float(py) + 0.5f;
        return;
      }
      const int a = sample % n, b = sample / n;
      const std::uint64_t h = rng::hash(0x5EEDull, px, py, std::uint64_t(sample));
      const float jx = float(h >> 40) * 0x1p-24f, jy = float((h >> 16) & 0xFFFFFFu) * 0x1p-24f;
      sx = float(px) + (float(a) + jx) / float(n);
      sy = float(py) + (float(b) + jy) / float(n);
    };
    RTCIntersectContext ic;
    rtcInitIntersectContext(&ic);
    ic.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    for (int by = ty0; by < ty1; by += 4)
      for (int bx = tx0; bx < tx1; bx += 4)
        for (int sample = 0; sample < st.spp; ++sample) {
          if (st.packets) {
            alignas(64) RTCRayHit16 rh;
            alignas(64) int valid[16];
            vec3 orgs[16], dirs[16];
            float sxs[16], sys[16];
            for (int i = 0; i < 16; ++i) {
              const int px = bx + (i & 3), py = by + (i >> 2);
              valid[i] = (px < tx1 && py < ty1) ? -1 : 0;
              float sx = 0, sy = 0;
              if (valid[i]) samplePos(px, py, sample, sx, sy);
              sxs[i] = sx, sys[i] = sy;
              primaryRay(cam, sx, sy, W, H, orgs[i], dirs[i]);
              rh.ray.org_x[i] = orgs[i].x, rh.ray.org_y[i] = orgs[i].y, rh.ray.org_z[i] = orgs[i].z;
              rh.ray.dir_x[i] = dirs[i].x, rh.ray.dir_y[i] = dirs[i].y, rh.ray.dir_z[i] = dirs[i].z;
              rh.ray.tnear[i] = 0.0f;
              rh.ray.tfar[i] = std::numeric_limits<float>::infinity();
              rh.ray.time[i] = 0.0f;
              rh.ray.mask[i] = 0xFFFFFFFFu;
              rh.ray.id[i] = unsigned(i);
              rh.ray.flags[i] = 0;
              rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
              rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
              if (valid[i]) ++k.primary;
            }
            rtcIntersect16(valid, s.scene, &ic, &rh);
            for (int i = 0; i < 16; ++i) {
              if (!valid[i]) continue;
              const Differential diff{sxs[i], sys[i]};
              const Sample r = shadeHit(ctx, rh.hit.geomID[i], rh.hit.primID[i], rh.hit.u[i], rh.hit.v[i],
                                        vec3(rh.hit.Ng_x[i], rh.hit.Ng_y[i], rh.hit.Ng_z[i]), orgs[i], dirs[i],
                                        rh.ray.tfar[i], 0, 1.0f, &diff, k);
              record(bx + (i & 3), by + (i >> 2), sample, r);
            }
          } else {
            for (int i = 0; i < 16; ++i) {
              const int px = bx + (i & 3), py = by + (i >> 2);
              if (px >= tx1 || py >= ty1) continue;
              float sx, sy;
              samplePos(px, py, sample, sx, sy);
              vec3 org, dir;
              primaryRay(cam, sx, sy, W, H, org, dir);
              RTCRayHit rh = rayHit(org, dir);
              ++k.primary;
              rtcIntersect1(s.scene, &ic, &rh);
              const Differential diff{sx, sy};
              const Sample r = shadeHit(ctx, rh.hit.geomID, rh.hit.primID, rh.hit.u, rh.hit.v,
                                        vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z), org, dir, rh.ray.tfar, 0, 1.0f,
                                        &diff, k);
              record(px, py, sample, r);
            }
          }
        }
    for (int py = ty0; py < ty1; ++py)
      for (int px = tx0; px < tx1; ++px) {
        const int li = (py - ty0) * kTile + (px - tx0);
        const std::size_t pi = std::size_t(py) * std::size_t(W) + std::size_t(px);
        const vec3 c = sum[li] * inv;
        f.color[3 * pi] = c.x, f.color[3 * pi + 1] = c.y, f.color[3 * pi + 2] = c.z;
        if (st.spp > 1) {
          const float mean = sumY[li] * inv;
          const float var = std::max(0.0f, sumY2[li] * inv - mean * mean) * float(st.spp) / float(st.spp - 1);
          stderrs[pi] = var * inv;  // squared standard error of the mean
        }
      }
    primary += k.primary;
    shadow += k.shadow;
    nans += k.nan;
    reflection += k.reflection;
    refraction += k.refraction;
    depthLimited += k.depthLimited;
    prog.advance();
#ifdef PROC_HAVE_MXCSR
    _mm_setcsr(csr);
#endif
  };
  tbb::parallel_for(tbb::blocked_range<int>(0, tilesX * tilesY, 1), [&](const tbb::blocked_range<int>& r) {
    for (int t = r.begin(); t < r.end(); ++t) renderTile(t);
  });
  const double seconds = timer.seconds();
  if (stats) {
    stats->addTime("render", seconds);
    stats->setCount("pixels", std::int64_t(pixels));
    stats->setCount("samples", std::int64_t(pixels) * st.spp);
    stats->setCount("rays.primary", primary.load());
    stats->setCount("rays.shadow", shadow.load());
    stats->setCount("rays.reflection", reflection.load());
    stats->setCount("rays.refraction", refraction.load());
    stats->setCount("depth_limited", depthLimited.load());
    stats->setCount("nan_samples", nans.load());
    const double rays = double(primary.load() + shadow.load() + reflection.load() + refraction.load());
    stats->setMetric("mrays_per_s", rays / std::max(seconds, 1e-9) / 1e6, "Mrays/s");
    if (st.spp > 1) {
      double acc = 0;
      for (float e : stderrs) acc += e;
      stats->setMetric("aa_standard_error", std::sqrt(acc / double(pixels)), "linear luminance");
    }
  }
  return f;
}

}  // namespace proc::render
