// OpenGL's fixed-function lighting equation with shadow rays: global
// ambient; per light ambient, diffuse and specular; directional, point and
// spot lights with attenuation; sphere and rect area lights by stratified
// samples; Phong or Blinn highlights; the shadow-terminator fix.
#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "proc/core/rng.hpp"
#include "render_context.hpp"

namespace proc::render {

Light defaultSun() {
  Light l;
  l.type = LightType::kDirectional;
  l.direction = -glm::normalize(dvec3(-0.45, 0.8, 0.4));
  l.diffuse = vec3(1.0f, 0.96f, 0.9f);
  l.specular = vec3(0.6f);
  return l;
}

namespace detail {

namespace {

constexpr float kTwoPi = 6.28318530717958647692f;

// 2D stratified sample k of n × n with a jitter hashed from `seed`.
vec2 stratum(int k, int n, std::uint64_t seed) {
  const std::uint64_t h = rng::hash(seed, k, n, 0x1A4Eull);
  const float jx = float(h >> 40) * 0x1p-24f, jy = float((h >> 16) & 0xFFFFFFu) * 0x1p-24f;
  return {(float(k % n) + jx) / float(n), (float(k / n) + jy) / float(n)};
}

std::uint64_t pointSeed(const vec3& p) {
  return rng::mix64((std::uint64_t(std::bit_cast<std::uint32_t>(p.x)) << 32) ^
                    (std::uint64_t(std::bit_cast<std::uint32_t>(p.y)) << 16) ^
                    std::bit_cast<std::uint32_t>(p.z));
}

}  // namespace

// OpenGL's lighting equation at one point: p (for distances), n the lighting
// normal, v towards the viewer, shadowFrom the shadow-ray origin before the
// offset, ng the geometric normal (offset direction), errMag the offset's
// scale. Area lights average N stratified point samples, each with its own
// shadow ray.
vec3 light(const Ctx& ctx, const vec3& p, const vec3& n, const vec3& v, const Material& m, const vec3& tint,
           const vec3& shadowFrom, const vec3& ng, const vec3& errMag, Counters& k) {
  const Settings& st = *ctx.settings;
  vec3 c = m.emission + m.ambient * tint * st.globalAmbient;
  const vec3 kd = m.diffuse * tint, ka = m.ambient * tint;
  const bool spec = m.specular != vec3(0.0f);
  // Always to the lit side of the geometric normal (ng is oriented with the
  // shading normal, and ndl > 0 where it is used): in the terminator region,
  // where the facet faces away but the smooth normal does not, an offset
  // towards the light would start the ray inside the surface.
  const vec3 off = offsetRay(shadowFrom, ng, errMag);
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
        if (sx == 0 && sy == 0)
          r = 0, phi = 0;
        else if (std::abs(sx) > std::abs(sy))
          r = sx, phi = (kTwoPi / 8) * (sy / sx);
        else
          r = sy, phi = (kTwoPi / 4) - (kTwoPi / 8) * (sx / sy);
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

}  // namespace detail
}  // namespace proc::render
