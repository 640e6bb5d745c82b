// What the integrator, the lighting model and the surface shading share
// (internal to the render module): the per-render context, a shaded
// surface point, ray set-up and the robust ray offset. Small functions are
// inline: they sit on every ray.
#pragma once
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <embree3/rtcore.h>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "embree_scene.hpp"
#include "proc/render/renderer.hpp"

namespace proc::render::detail {

inline bool finite3(const dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
inline bool finite3(const vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// The start of a secondary ray: p moved along n by more than the float error
// of p in the direction of n, as pbrt-v4 does (Pharr, Jakob & Humphreys,
// "Physically Based Rendering" 4th ed., §6.8): the error of each coordinate is
// bounded by a multiple of the magnitudes p was computed from (`mag`, per
// axis: Σ bᵢ|vᵢ| over a triangle's vertices for a barycentric point, |c| + r
// for a sphere, |o| + |t·d| for a curve), and only its component along n can
// put the new ray on the wrong side. 2^-16 of that (256 ulps, the margin of
// Wächter & Binder's offset), plus 2^-24 of the largest magnitude so that an
// axis-aligned surface (whose normal component is exact) still moves by a
// normal, scaled amount. No absolute term: the image of a scene scaled by
// 1e-6 or 1e6 is the same (a fixed 1/65536 near the origin, as before, left a
// scene scaled by 1e-6 without shadows).
inline vec3 absMax(const vec3& a, const vec3& b) { return glm::max(glm::abs(a), glm::abs(b)); }
inline vec3 offsetRay(const vec3& p, const vec3& n, const vec3& mag) {
  const vec3 m = absMax(p, mag);
  const float d = (std::abs(n.x) * m.x + std::abs(n.y) * m.y + std::abs(n.z) * m.z +
                   std::max(m.x, std::max(m.y, m.z)) * (1.0f / 256.0f)) *
                  (1.0f / 65536.0f);
  vec3 r = p + d * n;
  // Where d·n[i] rounds away next to a large p[i]: at least one ulp.
  for (int i = 0; i < 3; ++i)
    if (r[i] == p[i] && n[i] != 0.0f)
      r[i] = std::nextafter(
          p[i], n[i] > 0 ? std::numeric_limits<float>::infinity() : -std::numeric_limits<float>::infinity());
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
  float radius;       // sphere light
  vec3 edgeU, edgeV;  // rect light
  int samples, n;     // area lights: n × n strata
};

// Secondary rays one primary sample may spawn: a tree of mirrors, glass and
// blended surfaces that do not attenuate (kr = 1 between blended panes)
// branches at every hit, 2^max_depth rays without a bound.
constexpr int kRayBudget = 1024;

struct Counters {
  std::int64_t primary = 0, shadow = 0, nan = 0, reflection = 0, refraction = 0, blend = 0, depthLimited = 0;
  std::int64_t budgetLimited = 0;
  int budget = kRayBudget;  // left for the current primary sample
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
  vec4 sphere{0.0f};    // spheres: centre, radius
  vec3 errMag{0.0f};    // per axis, the magnitudes p was computed from (see offsetRay)
  dmat4 toObject{1.0};  // ray coordinates → the object's own space (texture projections)
  TexCoord tc;          // the material's coordinates here (with footprint), when it has textures
  bool hasTc = false;
};

// Where a hit's geometry sits relative to the rays' origin: its frame's
// offset, or for an instance its transform (linear part and offset).
struct Placement {
  bool affine = false;
  glm::mat3 linear{1.0f}, normal{1.0f};
  vec3 offset{0.0f};
  vec3 tint{1.0f};
  float radiusScale = 1.0f;
  dmat4 rayToFrame{1.0};  // ray coordinates → the geometry's frame coordinates
  vec3 point(const vec3& q) const { return affine ? linear * q + offset : q + offset; }
  // A normal (zero stays zero: an invalid vertex normal).
  vec3 normalDir(const vec3& n) const {
    if (!affine || n == vec3(0.0f)) return n;
    const vec3 m = normal * n;
    const float len = glm::length(m);
    return len > 0 && std::isfinite(len) ? m / len : vec3(0.0f);
  }
};

struct CameraRT {
  vec3 origin, u, v, w;
  float halfW, halfH;
  bool ortho;
  float lensRadius = 0.0f;  // thin lens (0: pinhole)
  float far = 0.0f;         // far plane along −w (0: none)
  float focus = 1.0f;       // distance of the plane in focus along −w
};

// Where a primary ray along dir meets the far plane (infinity without one).
inline float farOf(const CameraRT& cam, const vec3& dir) {
  if (!(cam.far > 0.0f)) return std::numeric_limits<float>::infinity();
  const float along = glm::dot(dir, -cam.w);
  return along > 0 ? cam.far / along : std::numeric_limits<float>::infinity();
}

// Shirley & Chiu's concentric map of [0, 1)² onto the unit disk (strata stay
// compact: the lens samples keep the stratification of the pixel's).
inline vec2 concentricDisk(float a, float b) {
  const float x = 2.0f * a - 1.0f, y = 2.0f * b - 1.0f;
  if (x == 0.0f && y == 0.0f) return vec2(0.0f);
  constexpr float kQuarterPi = 0.78539816339744830962f;
  if (std::abs(x) > std::abs(y)) return x * vec2(std::cos(kQuarterPi * y / x), std::sin(kQuarterPi * y / x));
  return y * vec2(std::sin(kQuarterPi * x / y), std::cos(kQuarterPi * x / y));
}

// The thin lens: the pinhole ray from org along dir moved to lens point
// `lens` (unit disk), aimed at the point it meets on the plane in focus.
inline void throughLens(const CameraRT& cam, vec2 lens, vec3& org, vec3& dir) {
  if (cam.lensRadius <= 0.0f) return;
  const float along = glm::dot(dir, -cam.w);
  const vec3 focal = org + dir * (cam.focus / along);
  const vec3 o = org + cam.lensRadius * (lens.x * cam.u + lens.y * cam.v);
  const vec3 d = focal - o;
  const float len = glm::length(d);
  if (!(len > 0) || !std::isfinite(len) || !finite3(o)) return;  // the pinhole ray
  org = o;
  dir = d / len;
}

inline void primaryRay(const CameraRT& cam, float px, float py, int W, int H, vec3& org, vec3& dir) {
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
  // Per coordinate frame: its centre relative to the ray origin (float for
  // positions, double for texture coordinates).
  std::vector<vec3> frameOffset;
  std::vector<dvec3> frameOffsetD;
  vec3 sunDir{0.0f};
  float cosSun = 1.0f;
};

// A ray's differentials as its neighbours half a sample spacing to either
// side in x and y (+x, −x, +y, −y), carried through reflection and
// refraction: Igehy, "Tracing Ray Differentials" (SIGGRAPH 1999), to first
// order by finite offsets — each neighbour is transferred to the hit's
// tangent plane and reflected or refracted about the normal interpolated
// there.
struct Differential {
  // A primary ray's neighbours are made from its sample position when asked
  // (most hits read no texture); bounced ones are carried as rays.
  bool primary = false;
  float sx = 0, sy = 0, h = 0;
  vec3 o[4], d[4];
};
inline Differential primaryDifferential(float sx, float sy, float h) {
  Differential d;
  d.primary = true;
  d.sx = sx, d.sy = sy, d.h = h;
  return d;
}
// Neighbour i of the differential (+x, −x, +y, −y).
inline void neighbour(const CameraRT& cam, int W, int H, const Differential& diff, int i, vec3& o, vec3& d) {
  if (!diff.primary) {
    o = diff.o[i], d = diff.d[i];
    return;
  }
  const float dx[4] = {0.5f, -0.5f, 0.0f, 0.0f}, dy[4] = {0.0f, 0.0f, 0.5f, -0.5f};
  primaryRay(cam, diff.sx + dx[i] * diff.h, diff.sy + dy[i] * diff.h, W, H, o, d);
}

// A single ray from org along dir, unbounded, no hit yet.
inline RTCRayHit rayHit(const vec3& org, const vec3& dir) {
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

inline bool occluded(const Ctx& ctx, const vec3& org, const vec3& dir, float tfar, Counters& k) {
  RTCIntersectContext ic;
  rtcInitIntersectContext(&ic);
  RTCRay ray = rayHit(org, dir).ray;
  ray.tfar = tfar;
  ++k.shadow;
  rtcOccluded1(ctx.s->scene, &ic, &ray);
  return ray.tfar < 0.0f;
}

/// Equirectangular coordinates of a direction (see Environment).
dvec2 equirect(const dvec3& d);

// --- lighting.cpp ---------------------------------------------------------
// OpenGL's lighting equation at one point: p (for distances), n the lighting
// normal, v towards the viewer, shadowFrom the shadow-ray origin before the
// offset, ng the geometric normal (offset direction), errMag the offset's
// scale (Surface::errMag). Area lights average N stratified point samples,
// each with its own shadow ray.
vec3 light(const Ctx& ctx, const vec3& p, const vec3& n, const vec3& v, const Material& m, const vec3& tint,
           const vec3& shadowFrom, const vec3& ng, const vec3& errMag, Counters& k);
// Hanika, "Hacking the shadow terminator" (Ray Tracing Gems II ch. 4): lift
// the shadow-ray origin onto the interpolated tangent planes of the vertices.
vec3 terminatorOrigin(const Tri& t, const vec3& p);
/// The lights of a render, re-centred and in float.
std::vector<LightRT> lightsRT(const std::vector<Light>& lights, const Settings& st, const dvec3& centre);

// --- surface.cpp ----------------------------------------------------------
// Textures and bump mapping at a surface point: the tint multiplier and the
// bumped shading normal. diff: the primary ray's neighbours for the footprint.
void applyTextures(const Ctx& ctx, Surface& s, const Differential* diff);
// The differential of the ray leaving s in direction `out` (reflected, or
// refracted with `eta` when `refracted`); false where a neighbour misses the
// tangent plane.
bool bounceDifferential(const Ctx& ctx, const Surface& s, const Differential& in, const vec3& dir,
                        bool refracted, float eta, Differential& out);
// Builds the surface at a hit. instID, geomID: Embree's (the frame or
// instance, the object in it); org/dir/t: the ray; u, v, Ng: Embree's hit.
Surface surfaceAt(const Ctx& ctx, unsigned instID, unsigned geomID, unsigned primID, float u, float v,
                  const vec3& embreeNg, const vec3& org, const vec3& dir, float t);
// The object id of a hit for the id AOV: the object, or for an instance
// objectCount() + its number.
float hitId(const Ctx& ctx, unsigned instID, unsigned geomID);

}  // namespace proc::render::detail
