// The surface at a ray hit: position, geometric and shading normals
// (flat / Gouraud / Phong, two-sided), vertex colours, texture coordinates
// by mapping (uv, planar, spherical, cylindrical) with ray-differential
// footprints, textures and Blinn bump mapping.
#include <algorithm>
#include <cmath>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>

#include "proc/render/optics.hpp"
#include "render_context.hpp"

namespace proc::render::detail {

// Equirectangular coordinates of a direction (see Environment).
dvec2 equirect(const dvec3& d) {
  return {0.5 + std::atan2(d.x, -d.z) / (2.0 * 3.14159265358979323846),
          1.0 - std::acos(std::clamp(d.y, -1.0, 1.0)) / 3.14159265358979323846};
}

namespace {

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

dvec2 vertexUv(const Geom& g, std::uint32_t id) {
  return g.kind == Kind::kGrid ? gridUv(g, id) : dvec2(g.uv[id]);
}

// The material's coordinates at point q (relative to the rays' origin) of surface s.
dvec2 mapUv(const Surface& s, const vec3& q) {
  const Material& m = *s.mat;
  const Geom& g = *s.geom;
  dvec2 uv;
  Mapping mapping = m.mapping;
  if (mapping == Mapping::kUv && !(s.hasTri && hasVertexUv(g)))
    mapping = g.kind == Kind::kSpheres ? Mapping::kSpherical : Mapping::kPlanar;
  if (mapping == Mapping::kUv) {
    // Barycentrics of q in the triangle's plane (extrapolated outside it).
    const vec3 e1 = s.tri.v[1] - s.tri.v[0], e2 = s.tri.v[2] - s.tri.v[0], w = q - s.tri.v[0];
    const double d00 = glm::dot(e1, e1), d01 = glm::dot(e1, e2), d11 = glm::dot(e2, e2);
    const double d20 = glm::dot(w, e1), d21 = glm::dot(w, e2);
    const double den = d00 * d11 - d01 * d01;
    const double b1 = den != 0 ? (d11 * d20 - d01 * d21) / den : 0,
                 b2 = den != 0 ? (d00 * d21 - d01 * d20) / den : 0;
    uv = (1 - b1 - b2) * vertexUv(g, s.tri.id[0]) + b1 * vertexUv(g, s.tri.id[1]) +
         b2 * vertexUv(g, s.tri.id[2]);
  } else {
    const dvec3 o = dvec3(s.toObject * glm::dvec4(dvec3(q), 1.0));
    const dvec3 c =
        g.kind == Kind::kSpheres ? dvec3(s.toObject * glm::dvec4(dvec3(vec3(s.sphere)), 1.0)) : dvec3(0.0);
    const dvec3 r = o - c;
    switch (mapping) {
      case Mapping::kPlanar: uv = {o.x, -o.z}; break;
      case Mapping::kSpherical: {
        const double len = glm::length(r);
        uv = equirect(len > 0 ? r / len : dvec3(0, 1, 0));
        break;
      }
      case Mapping::kCylindrical:
        uv = {0.5 + std::atan2(r.x, -r.z) / (2 * 3.14159265358979323846), r.y};
        break;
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

}  // namespace

namespace {

// Where the ray o + t·d meets the tangent plane of s (t > 0).
bool onTangentPlane(const Surface& s, const vec3& o, const vec3& d, vec3& q) {
  const float den = glm::dot(d, s.ng);
  if (std::abs(den) < 1e-8f) return false;
  const float t = glm::dot(s.p - o, s.ng) / den;
  if (!(t > 0) || !std::isfinite(t)) return false;
  q = o + t * d;
  return finite3(q);
}

// The shading normal's change from s.p to q on the tangent plane: the
// triangle's interpolated normals at q's (extrapolated) barycentrics, the
// sphere's radial direction; zero elsewhere (flat).
vec3 normalChange(const Surface& s, const vec3& q) {
  if (s.hasTri && s.mode != Shading::kFlat) {
    const vec3 e1 = s.tri.v[1] - s.tri.v[0], e2 = s.tri.v[2] - s.tri.v[0];
    auto at = [&](const vec3& x) {
      const vec3 w = x - s.tri.v[0];
      const float d00 = glm::dot(e1, e1), d01 = glm::dot(e1, e2), d11 = glm::dot(e2, e2);
      const float d20 = glm::dot(w, e1), d21 = glm::dot(w, e2), den = d00 * d11 - d01 * d01;
      if (!(std::abs(den) > 0)) return s.tri.n[0];
      const float b1 = (d11 * d20 - d01 * d21) / den, b2 = (d00 * d21 - d01 * d20) / den;
      const vec3 n = (1 - b1 - b2) * s.tri.n[0] + b1 * s.tri.n[1] + b2 * s.tri.n[2];
      const float len = glm::length(n);
      return len > 0 ? n / len : s.tri.n[0];
    };
    return at(q) - at(s.p);
  }
  if (!s.hasTri && s.sphere.w > 0) {
    // The outward normal's change, turned as ns is (a two-sided sphere seen
    // from inside has ns pointing in).
    const vec3 out = glm::normalize(s.p - vec3(s.sphere));
    const vec3 change = glm::normalize(q - vec3(s.sphere)) - out;
    return glm::dot(s.ns, out) < 0 ? -change : change;
  }
  return vec3(0.0f);
}

}  // namespace

bool bounceDifferential(const Ctx& ctx, const Surface& s, const Differential& in, const vec3& dir,
                        bool refracted, float eta, Differential& out) {
  const vec3 n = glm::dot(dir, s.ns) < 0 ? s.ns : -s.ns;
  out.primary = false;
  for (int i = 0; i < 4; ++i) {
    vec3 o, d, q;
    neighbour(ctx.cam, ctx.W, ctx.H, in, i, o, d);
    if (!onTangentPlane(s, o, d, q)) return false;
    const vec3 change = normalChange(s, q);
    vec3 ni = n + (glm::dot(n, s.ns) > 0 ? change : -change);
    const float len = glm::length(ni);
    ni = len > 0 && std::isfinite(len) ? ni / len : n;
    const vec3 di = glm::normalize(d);
    vec3 next;
    if (!refracted || !refract(di, ni, eta, next)) next = reflect(di, ni);
    out.o[i] = q;
    out.d[i] = next;
  }
  return true;
}

// Textures and bump mapping at a surface point: the tint multiplier and the
// bumped shading normal. diff: the ray's neighbours for the footprint.
void applyTextures(const Ctx& ctx, Surface& s, const Differential* diff) {
  const Material& m = *s.mat;
  if (!ctx.settings->textures || (!m.texture && !m.bump && m.layers.empty())) return;
  TexCoord tc;
  tc.uv = mapUv(s, s.p);
  tc.p = dvec3(s.toObject * glm::dvec4(dvec3(s.p), 1.0));
  const bool periodic = m.mapping == Mapping::kSpherical || m.mapping == Mapping::kCylindrical ||
                        (m.mapping == Mapping::kUv && s.geom->kind == Kind::kSpheres);
  if (diff) {
    // Ray differentials: where the rays half a sample spacing to either side
    // meet the tangent plane (central differences: exact to second order).
    auto onPlane = [&](int i, dvec2& uvOut) {
      vec3 o, d, q;
      neighbour(ctx.cam, ctx.W, ctx.H, *diff, i, o, d);
      if (!onTangentPlane(s, o, d, q)) return false;
      uvOut = mapUv(s, q);
      return std::isfinite(uvOut.x) && std::isfinite(uvOut.y);
    };
    auto derivative = [&](int plus, vec2& out) {
      dvec2 a, b;
      if (onPlane(plus, a) && onPlane(plus + 1, b)) out = uvDelta(a, b, periodic);
    };
    derivative(0, tc.dx);
    derivative(2, tc.dy);
  }
  s.tc = tc;
  s.hasTc = true;
  if (m.texture) {
    s.texTint = m.texture->eval(tc, m.filter);
    s.tint *= s.texTint;
  }
  if (m.bump && !s.hasTri && s.geom->kind == Kind::kSpheres) {
    // No triangle to take P_u, P_v from: estimate them from the mapping at
    // two nearby points on the tangent plane (a Jacobian inverted).
    const vec3 n = s.ns;
    const vec3 t1 =
        glm::normalize(std::abs(n.x) < 0.9f ? glm::cross(n, vec3(1, 0, 0)) : glm::cross(n, vec3(0, 1, 0)));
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
namespace {

Placement placementOf(const Ctx& ctx, const Geom& g, const Instance* in) {
  Placement pl;
  if (!in) {
    pl.offset = ctx.frameOffset[std::size_t(g.frame)];
    pl.rayToFrame = glm::translate(dmat4(1.0), -ctx.frameOffsetD[std::size_t(g.frame)]);
    return pl;
  }
  // world = M (c + q): ray coordinates = L q + (M c − origin).
  const dmat4& M = in->transform;
  const glm::dmat3 L(M);
  const dvec3 t = dvec3(M * glm::dvec4(ctx.s->frames[std::size_t(g.frame)].centre, 1.0)) - ctx.s->origin;
  const glm::dmat3 Li = glm::inverse(L);
  pl.affine = true;
  pl.linear = glm::mat3(L);
  pl.normal = glm::mat3(glm::transpose(Li));
  pl.offset = vec3(t);
  pl.tint = in->tint;
  pl.radiusScale = float(std::cbrt(std::abs(glm::determinant(L))));
  pl.rayToFrame = dmat4(Li);
  pl.rayToFrame[3] = glm::dvec4(-(Li * t), 1.0);
  return pl;
}

}  // namespace

float hitId(const Ctx& ctx, unsigned instID, unsigned geomID) {
  if (const Instance* in = ctx.s->instanceOf(instID))
    return float(double(ctx.s->geoms.size()) + double(in - ctx.s->instances.data()));
  return float(ctx.s->geomOf(instID, geomID));
}

Surface surfaceAt(const Ctx& ctx, unsigned instID, unsigned geomID, unsigned primID, float u, float v,
                  const vec3& embreeNg, const vec3& org, const vec3& dir, float t) {
  const Geom& g = ctx.s->geoms[ctx.s->geomOf(instID, geomID)];
  const Placement pl = placementOf(ctx, g, ctx.s->instanceOf(instID));
  Surface s;
  s.geom = &g;
  s.toObject = g.toObject * pl.rayToFrame;
  s.mat = &materialOf(g, primID);
  s.mode =
      ctx.settings->forceShading ? ctx.settings->shading : s.mat->shading.value_or(ctx.settings->shading);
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
      s.tri.v[i] = pl.point(g.pos[vi[i]]);
      s.tri.n[i] = pl.normalDir(g.nrm[vi[i]]);
      if (s.tri.n[i] == vec3(0.0f)) allValid = false;
      s.tri.c[i] = ((g.col.empty() || !s.mat->vertexColors) ? vec3(1.0f) : g.col[vi[i]]) * pl.tint;
      nsum += s.tri.b[i] * s.tri.n[i];
    }
    s.p = s.tri.b[0] * s.tri.v[0] + s.tri.b[1] * s.tri.v[1] + s.tri.b[2] * s.tri.v[2];
    s.errMag = std::abs(s.tri.b[0]) * glm::abs(s.tri.v[0]) + std::abs(s.tri.b[1]) * glm::abs(s.tri.v[1]) +
               std::abs(s.tri.b[2]) * glm::abs(s.tri.v[2]);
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
    if (!pl.affine) {
      s.sphere = c + vec4(pl.offset, 0.0f);
      const vec3 q = org + t * dir - vec3(s.sphere);
      const float ql = glm::length(q);
      s.ng = ql > 0 ? q / ql : -dir;
      s.p = vec3(s.sphere) + s.sphere.w * s.ng;
    } else {
      // The normal of the sphere in its own frame, carried out (an ellipsoid
      // under a non-uniform scale).
      const vec3 hit = vec3(pl.rayToFrame * glm::dvec4(dvec3(org + t * dir), 1.0));
      const vec3 q = hit - vec3(c);
      const float ql = glm::length(q);
      const vec3 nl = ql > 0 ? q / ql : vec3(0, 1, 0);
      s.sphere = vec4(pl.point(vec3(c)), c.w * pl.radiusScale);
      s.p = pl.point(vec3(c) + c.w * nl);
      s.ng = pl.normalDir(nl);
      if (s.ng == vec3(0.0f)) s.ng = -dir;
    }
    s.errMag = glm::abs(vec3(s.sphere)) + s.sphere.w;
    s.ns = s.ng;
    s.tint *= pl.tint;
  } else {
    const vec3 ngw = pl.affine ? pl.normal * embreeNg : embreeNg;  // Embree's Ng is the instance's own
    const float nl = glm::length(ngw);
    s.ng = nl > 0 && std::isfinite(nl) ? ngw / nl : -dir;
    s.p = org + t * dir;
    s.errMag = glm::abs(org) + glm::abs(t * dir);
    s.ns = s.ng;
    s.tint *= pl.tint;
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

}  // namespace proc::render::detail
