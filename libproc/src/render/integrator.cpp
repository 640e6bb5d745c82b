// The integrator: primary rays in 4×4 packets over n×n stratified samples
// per pixel, tile by tile in parallel (deterministic for any thread count),
// Whitted recursion (mirror reflection, Snell refraction with total internal
// reflection, opacity 1 − kt over what is behind), the environment for
// misses, AOVs and the per-pixel standard error of the mean.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#if defined(__SSE__) || defined(__x86_64__)
#include <pmmintrin.h>
#include <xmmintrin.h>
#define PROC_HAVE_MXCSR 1
#endif

#include "proc/core/error.hpp"
#include "proc/core/memory.hpp"
#include "proc/core/rng.hpp"
#include "proc/render/optics.hpp"
#include "render_context.hpp"

namespace proc::render {

using namespace detail;

namespace {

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

vec3 viewDir(const Ctx& ctx, const vec3& p) {
  if (ctx.ortho) return -ctx.orthoDir;
  const vec3 d = ctx.camPos - p;
  const float len = glm::length(d);
  return len > 0 ? d / len : -ctx.orthoDir;
}

float maxc(const vec3& v) { return std::max({v.x, v.y, v.z}); }

struct Sample {
  vec3 color;
  float depth;
  vec3 normal;
  float id;
};

vec3 traceRay(const Ctx& ctx, const vec3& org, const vec3& dir, int depth, float weight,
              const Differential* diff, Counters& k);

vec3 shade(const Ctx& ctx, Surface& s, const vec3& dir, const vec3& v, int depth, float weight,
           const Differential* diff, Counters& k) {
  applyTextures(ctx, s, diff);
  const Material& m = *s.mat;
  vec3 c;
  if (s.mode == Shading::kGouraud && s.hasTri) {
    c = vec3(0.0f);
    for (int i = 0; i < 3; ++i) {
      const vec3 vi = viewDir(ctx, s.tri.v[i]);
      c += s.tri.b[i] *
           light(ctx, s.tri.v[i], s.tri.n[i], vi, m, s.tri.c[i] * s.texTint, s.tri.v[i], s.ng, s.errMag, k);
    }
  } else {
    vec3 from = s.p;
    if (s.mode == Shading::kPhong && s.hasTri && ctx.settings->terminatorFix)
      from = terminatorOrigin(s.tri, s.p);
    c = light(ctx, s.p, s.ns, v, m, s.tint, from, s.ng, s.errMag, k);
  }
  // Texture units on the lit colour, in order (glTexEnv).
  float alpha = m.alpha;
  if (s.hasTc && !m.layers.empty()) {
    vec4 f(c, alpha);
    for (const TextureLayer& l : m.layers) {
      TexCoord t = s.tc;
      t.uv *= dvec2(l.scale);
      t.dx *= l.scale;
      t.dy *= l.scale;
      f = combine(l.mode, f, l.texture->evalRgba(t, m.filter), l.texture->hasAlpha(), l.color);
    }
    c = vec3(f);
    alpha = f.a;
  }
  // glBlendFunc with what is behind: the ray continued through the surface.
  if (m.blend) {
    vec3 behind;
    // What is behind counts at most by the destination factor (its colour
    // bounded by 1): the ray tree stops where that falls below min_weight.
    const float through = weight * maxc(blend(BlendFactor::kZero, m.blendDst, vec4(c, alpha), vec3(1.0f)));
    if (through <= ctx.settings->minWeight) {
      behind = vec3(0.0f);
    } else if (k.budget <= 0) {
      ++k.budgetLimited;
      behind = environment(ctx, dir);
    } else if (depth >= ctx.settings->maxDepth) {
      ++k.depthLimited;
      behind = environment(ctx, dir);
    } else {
      const vec3 away = glm::dot(dir, s.ng) > 0 ? s.ng : -s.ng;
      ++k.blend;
      --k.budget;
      behind = traceRay(ctx, offsetRay(s.p, away, s.errMag), dir, depth + 1, through, diff, k);
    }
    c = blend(m.blendSrc, m.blendDst, vec4(c, alpha), behind);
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
  // The bounced ray carries its differentials (textures in mirrors and
  // behind glass are filtered by their footprint there).
  auto bounce = [&](const vec3& d, float w, bool refracted, float eta) {
    if (k.budget <= 0) {
      ++k.budgetLimited;
      return vec3(0.0f);
    }
    --k.budget;
    const vec3 o = offsetRay(s.p, glm::dot(d, ngFacing) > 0 ? ngFacing : -ngFacing, s.errMag);
    Differential next;
    const bool carried = diff && bounceDifferential(ctx, s, *diff, dir, refracted, eta, next);
    return traceRay(ctx, o, d, depth + 1, w, carried ? &next : nullptr, k);
  };
  vec3 result = c;
  if (m.reflective != vec3(0.0f) && weight * maxc(m.reflective) > ctx.settings->minWeight) {
    vec3 r = reflect(dir, n);
    if (glm::dot(r, ngFacing) <= 0) r = reflect(dir, ngFacing);  // shading normal bent past the horizon
    ++k.reflection;
    result += m.reflective * bounce(r, weight * maxc(m.reflective), false, 1.0f);
  }
  if (m.transmissive != vec3(0.0f)) {
    // Opacity 1 − kt: the surface over what is behind it.
    result -= m.transmissive * c;
    if (weight * maxc(m.transmissive) > ctx.settings->minWeight) {
      const float eta = s.front ? 1.0f / m.ior : m.ior;
      vec3 t;
      if (!refract(dir, n, eta, t)) t = reflect(dir, n);  // total internal reflection
      ++k.refraction;
      result += m.transmissive * bounce(t, weight * maxc(m.transmissive), true, eta);
    }
  }
  return result;
}

// instID, geomID: Embree's hit (the frame's instance, the object in it).
Sample shadeHit(const Ctx& ctx, unsigned instID, unsigned geomID, unsigned primID, float u, float v,
                const vec3& Ng, const vec3& org, const vec3& dir, float t, int depth, float weight,
                const Differential* diff, Counters& k) {
  if (geomID == RTC_INVALID_GEOMETRY_ID) {
    const vec3 env = (depth == 0 && ctx.settings->environment.type == Environment::Type::kBackground)
                         ? ctx.settings->background
                         : environment(ctx, dir);
    return {env, std::numeric_limits<float>::infinity(), vec3(0.0f), -1.0f};
  }
  if (depth == 0) k.budget = kRayBudget;  // a primary sample's tree starts
  Surface s = surfaceAt(ctx, instID, geomID, primID, u, v, Ng, org, dir, t);
  vec3 c = shade(ctx, s, dir, ctx.ortho && depth == 0 ? -dir : viewDir(ctx, s.p), depth, weight, diff, k);
  if (!finite3(c)) {
    ++k.nan;
    c = vec3(0.0f);
  }
  return {c, t, s.ns, hitId(ctx, instID, geomID)};
}

vec3 traceRay(const Ctx& ctx, const vec3& org, const vec3& dir, int depth, float weight,
              const Differential* diff, Counters& k) {
  RTCIntersectContext ic;
  rtcInitIntersectContext(&ic);
  RTCRayHit rh = rayHit(org, dir);
  rtcIntersect1(ctx.s->scene, &ic, &rh);
  return shadeHit(ctx, rh.hit.instID[0], rh.hit.geomID, rh.hit.primID, rh.hit.u, rh.hit.v,
                  vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z), org, dir, rh.ray.tfar, depth, weight, diff, k)
      .color;
}

// origin: where s's instances are placed (Scene::Impl::rebase).
Ctx makeContext(const Scene::Impl& s, const Camera& camera, const std::vector<Light>& lights,
                const Settings& st) {
  Ctx ctx{};
  ctx.s = &s;
  ctx.settings = &st;
  ctx.lights = lightsRT(lights, st, s.origin);
  for (const CoordFrame& fr : s.frames) {
    ctx.frameOffsetD.push_back(fr.centre - s.origin);
    ctx.frameOffset.push_back(vec3(fr.centre - s.origin));
  }
  const dvec3 w = glm::normalize(camera.position - camera.lookAt);
  const dvec3 u = glm::normalize(glm::cross(camera.up, w));
  const dvec3 v = glm::cross(w, u);
  CameraRT& cam = ctx.cam;
  cam.origin = vec3(camera.position - s.origin);
  cam.u = vec3(u), cam.v = vec3(v), cam.w = vec3(w);
  cam.ortho = camera.orthographic;
  const double aspect = double(st.width) / double(st.height);
  cam.halfH = camera.orthographic ? float(camera.height / 2) : float(std::tan(glm::radians(camera.fov) / 2));
  cam.halfW = float(cam.halfH * aspect);
  cam.lensRadius = float(camera.aperture / 2);
  cam.far = float(camera.far);
  cam.focus =
      float(camera.focusDistance > 0 ? camera.focusDistance : glm::length(camera.lookAt - camera.position));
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
  Impl& s = *impl_;
  if (!s.committed) throwInternal("render::Scene::followPath before commit");
  static const Settings st;
  std::lock_guard<std::mutex> lock(s.originLock);
  if (s.origin != org) s.rebase(org);
  Camera camera;
  const Ctx ctx = makeContext(s, camera, {}, st);
  std::vector<PathVertex> path;
  vec3 o = vec3(org - s.origin), d = vec3(glm::normalize(dir));
  RTCIntersectContext ic;
  rtcInitIntersectContext(&ic);
  for (int depth = 0; depth < maxDepth; ++depth) {
    RTCRayHit rh = rayHit(o, d);
    rtcIntersect1(s.scene, &ic, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) break;
    const Surface surf = surfaceAt(ctx, rh.hit.instID[0], rh.hit.geomID, rh.hit.primID, rh.hit.u, rh.hit.v,
                                   vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z), o, d, rh.ray.tfar);
    const Material& m = *surf.mat;
    const vec3 n = glm::dot(d, surf.ns) < 0 ? surf.ns : -surf.ns;
    const vec3 ngFacing = glm::dot(d, surf.ng) < 0 ? surf.ng : -surf.ng;
    PathVertex pv;
    pv.point = dvec3(surf.p) + s.origin;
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
    o = offsetRay(surf.p, glm::dot(next, ngFacing) > 0 ? ngFacing : -ngFacing, surf.errMag);
    d = next;
  }
  return path;
}

Frame Scene::render(const Camera& camera, const std::vector<Light>& lights, const Settings& st, Stats* stats,
                    ProgressSink* progress) const {
  Impl& s = *impl_;
  if (!s.committed) throwInternal("render::Scene::render before commit");
  validate(st);
  // Checked here, not in validate(): a scene's settings are validated when
  // the file is parsed, before its environment image is loaded.
  if (st.environment.type == Environment::Type::kImage && !st.environment.image)
    throwInput("an image environment needs an image");
  validate(camera);
  for (const Light& l : lights) validate(l);
  const int W = st.width, H = st.height;
  const std::uint64_t pixels = std::uint64_t(W) * std::uint64_t(H);
  checkMemory(pixels * 4 * (3 + (st.aovDepth ? 1 : 0) + (st.aovNormal ? 3 : 0) + (st.aovId ? 1 : 0)) +
                  (st.spp > 1 ? pixels * 4 : 0),
              "the rendered image");

  const int n = static_cast<int>(std::lround(std::sqrt(double(st.spp))));
  // Rays are traced relative to the camera: the instances are placed there.
  std::lock_guard<std::mutex> lock(s.originLock);
  if (s.origin != camera.position) s.rebase(camera.position);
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
  std::atomic<std::int64_t> primary{0}, shadow{0}, nans{0}, reflection{0}, refraction{0}, blended{0},
      depthLimited{0}, budgetLimited{0};
  Progress prog(progress, "render", std::int64_t(tilesX) * tilesY);
  Timer timer;
  const float inv = 1.0f / float(st.spp);
  // The standard error of a pixel's mean from its stratified samples. The
  // usual variance of the samples over-reads it (1.3–3× the measured error):
  // stratification removes most of it. Instead the strata are split into two
  // checkerboard halves A and B, each itself a stratified estimate; with
  // V(m) = K·N^-1.5 (the stratified rate for an edge through the pixel, what
  // anti-aliasing is for), E[(mA − mB)²] = K·(nA^-1.5 + nB^-1.5), so
  // V(m) ≈ (mA − mB)² · N^-1.5 / (nA^-1.5 + nB^-1.5). For noise that does not
  // stratify (area-light sampling, rate N^-1) this reads 0.84× the error, for
  // smooth shading (rate N^-2) 1.19×.
  const int halfB = (n * n) / 2, halfA = n * n - halfB;
  const float halfScale =
      halfB > 0 ? float(std::pow(double(st.spp), -1.5) / (std::pow(halfA, -1.5) + std::pow(halfB, -1.5)))
                : 0.0f;

  auto renderTile = [&](int tile) {
#ifdef PROC_HAVE_MXCSR
    const unsigned csr = _mm_getcsr();
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
#endif
    Counters k;
    const int tx0 = (tile % tilesX) * kTile, ty0 = (tile / tilesX) * kTile;
    const int tx1 = std::min(tx0 + kTile, W), ty1 = std::min(ty0 + kTile, H);
    // Per pixel of the tile: running sums for the mean, and the luminance of
    // each half of the strata (a checkerboard) for its standard error.
    vec3 sum[kTile * kTile];
    float sumY[kTile * kTile], sumYB[kTile * kTile];
    for (int i = 0; i < kTile * kTile; ++i) sum[i] = vec3(0.0f), sumY[i] = 0, sumYB[i] = 0;
    auto record = [&](int px, int py, int sample, const Sample& r) {
      const int li = (py - ty0) * kTile + (px - tx0);
      sum[li] += r.color;
      const float Y = 0.2126f * r.color.x + 0.7152f * r.color.y + 0.0722f * r.color.z;
      sumY[li] += Y;
      if (((sample % n) + (sample / n)) & 1) sumYB[li] += Y;
      if (sample == 0) {
        const std::size_t pi = std::size_t(py) * std::size_t(W) + std::size_t(px);
        if (st.aovDepth) f.depth[pi] = r.depth;
        if (st.aovNormal)
          f.normal[3 * pi] = r.normal.x, f.normal[3 * pi + 1] = r.normal.y, f.normal[3 * pi + 2] = r.normal.z;
        if (st.aovId) f.id[pi] = r.id;
      }
    };
    // The lens point of a sample: its own n × n strata, visited in an order
    // shuffled per pixel (a stratified lens, decorrelated from the pixel's).
    auto lensPos = [&](int px, int py, int sample) {
      if (cam.lensRadius <= 0.0f) return vec2(0.0f);
      const int N = n * n;
      const std::uint64_t key = rng::hash(0x1E45ull, px, py, 0);
      // An affine permutation of 0 … N−1: i ↦ (a·i + c) mod N with a odd and
      // coprime to N (N is a square: retry a until gcd = 1).
      std::uint64_t a = (key >> 32) % std::uint64_t(N) | 1u;
      while (std::gcd(a, std::uint64_t(N)) != 1) a += 2;
      const int cell = int((a * std::uint64_t(sample) + (key & 0xFFFFFFFFu)) % std::uint64_t(N));
      const std::uint64_t h = rng::hash(0x1E45ull, px, py, std::uint64_t(sample) + 1);
      const float jx = float(h >> 40) * 0x1p-24f, jy = float((h >> 16) & 0xFFFFFFu) * 0x1p-24f;
      return concentricDisk((float(cell % n) + jx) / float(n), (float(cell / n) + jy) / float(n));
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
              if (valid[i]) throughLens(cam, lensPos(bx + (i & 3), by + (i >> 2), sample), orgs[i], dirs[i]);
              rh.ray.org_x[i] = orgs[i].x, rh.ray.org_y[i] = orgs[i].y, rh.ray.org_z[i] = orgs[i].z;
              rh.ray.dir_x[i] = dirs[i].x, rh.ray.dir_y[i] = dirs[i].y, rh.ray.dir_z[i] = dirs[i].z;
              rh.ray.tnear[i] = 0.0f;
              rh.ray.tfar[i] = farOf(cam, dirs[i]);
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
              const Differential diff = primaryDifferential(sxs[i], sys[i], ctx.footprint);
              const Sample r =
                  shadeHit(ctx, rh.hit.instID[0][i], rh.hit.geomID[i], rh.hit.primID[i], rh.hit.u[i],
                           rh.hit.v[i], vec3(rh.hit.Ng_x[i], rh.hit.Ng_y[i], rh.hit.Ng_z[i]), orgs[i],
                           dirs[i], rh.ray.tfar[i], 0, 1.0f, &diff, k);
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
              throughLens(cam, lensPos(px, py, sample), org, dir);
              RTCRayHit rh = rayHit(org, dir);
              rh.ray.tfar = farOf(cam, dir);
              ++k.primary;
              rtcIntersect1(s.scene, &ic, &rh);
              const Differential diff = primaryDifferential(sx, sy, ctx.footprint);
              const Sample r = shadeHit(ctx, rh.hit.instID[0], rh.hit.geomID, rh.hit.primID, rh.hit.u,
                                        rh.hit.v, vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z), org, dir,
                                        rh.ray.tfar, 0, 1.0f, &diff, k);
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
          const float d = (sumY[li] - sumYB[li]) / halfA - sumYB[li] / halfB;
          stderrs[pi] = d * d * halfScale;  // squared standard error of the mean
        }
      }
    primary += k.primary;
    shadow += k.shadow;
    nans += k.nan;
    reflection += k.reflection;
    refraction += k.refraction;
    blended += k.blend;
    depthLimited += k.depthLimited;
    budgetLimited += k.budgetLimited;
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
    stats->setCount("rays.blend", blended.load());
    stats->setCount("depth_limited", depthLimited.load());
    stats->setCount("budget_limited", budgetLimited.load());
    stats->setCount("nan_samples", nans.load());
    const double rays =
        double(primary.load() + shadow.load() + reflection.load() + refraction.load() + blended.load());
    stats->setMetric("mrays_per_s", rays / std::max(seconds, 1e-9) / 1e6, "Mrays/s");
    if (st.spp > 1) {
      double acc = 0;
      for (float e : stderrs) acc += e;
      stats->setMetric("aa_standard_error", std::sqrt(acc / double(pixels)), "linear luminance");
    } else if (W >= 3 && H >= 3) {
      // One sample at each pixel's centre: its error is aliasing, estimated
      // from the neighbours. An edge of contrast Δ through a pixel at a
      // uniform offset costs it Δ²/12 on average, and gives the two pixels
      // beside it a central difference of Δ each: error² ≈ (dx² + dy²)/24.
      auto lum = [&](int x, int y) {
        const float* c = f.color.data() + 3 * (std::size_t(y) * std::size_t(W) + std::size_t(x));
        return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
      };
      double acc = 0;
      for (int y = 1; y + 1 < H; ++y)
        for (int x = 1; x + 1 < W; ++x) {
          const double dx = lum(x + 1, y) - lum(x - 1, y), dy = lum(x, y + 1) - lum(x, y - 1);
          acc += (dx * dx + dy * dy) / 24.0;
        }
      stats->setMetric("aa_error_estimate", std::sqrt(acc / double(W - 2) / double(H - 2)),
                       "linear luminance, 1 spp: from neighbouring pixels");
    }
  }
  return f;
}

}  // namespace proc::render
