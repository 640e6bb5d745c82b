// The scene-description types of the renderer: their names, their
// validation, object transforms and the automatic preview camera.
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "proc/core/enum_names.hpp"
#include "proc/core/error.hpp"
#include "proc/render/renderer.hpp"
#include "render_context.hpp"

namespace proc::render {

namespace {

constexpr auto kShadingNames = enumNames<Shading>(
    {{Shading::kFlat, "flat"}, {Shading::kGouraud, "gouraud"}, {Shading::kPhong, "phong"}});
constexpr auto kHighlightNames =
    enumNames<Highlight>({{Highlight::kPhong, "phong"}, {Highlight::kBlinn, "blinn"}});
constexpr auto kLightTypeNames = enumNames<LightType>({{LightType::kDirectional, "directional"},
                                                       {LightType::kPoint, "point"},
                                                       {LightType::kSpot, "spot"},
                                                       {LightType::kSphere, "sphere"},
                                                       {LightType::kRect, "rect"}});
constexpr auto kMappingNames = enumNames<Mapping>({{Mapping::kUv, "uv"},
                                                   {Mapping::kPlanar, "planar"},
                                                   {Mapping::kSpherical, "spherical"},
                                                   {Mapping::kCylindrical, "cylindrical"}});
constexpr auto kBuildQualityNames = enumNames<BuildQuality>(
    {{BuildQuality::kLow, "low"}, {BuildQuality::kMedium, "medium"}, {BuildQuality::kHigh, "high"}});
constexpr auto kCombineNames = enumNames<Combine>({{Combine::kReplace, "replace"},
                                                   {Combine::kModulate, "modulate"},
                                                   {Combine::kDecal, "decal"},
                                                   {Combine::kBlend, "blend"},
                                                   {Combine::kAdd, "add"}});
constexpr auto kBlendFactorNames =
    enumNames<BlendFactor>({{BlendFactor::kZero, "zero"},
                            {BlendFactor::kOne, "one"},
                            {BlendFactor::kSrcColor, "src_color"},
                            {BlendFactor::kOneMinusSrcColor, "one_minus_src_color"},
                            {BlendFactor::kDstColor, "dst_color"},
                            {BlendFactor::kOneMinusDstColor, "one_minus_dst_color"},
                            {BlendFactor::kSrcAlpha, "src_alpha"},
                            {BlendFactor::kOneMinusSrcAlpha, "one_minus_src_alpha"},
                            {BlendFactor::kDstAlpha, "dst_alpha"},
                            {BlendFactor::kOneMinusDstAlpha, "one_minus_dst_alpha"}});

}  // namespace

std::optional<Shading> parseShading(std::string_view name) { return kShadingNames.parse(name); }
std::string_view shadingName(Shading value) { return kShadingNames.name(value); }
std::optional<Highlight> parseHighlight(std::string_view name) { return kHighlightNames.parse(name); }
std::string_view highlightName(Highlight value) { return kHighlightNames.name(value); }
std::optional<LightType> parseLightType(std::string_view name) { return kLightTypeNames.parse(name); }
std::string_view lightTypeName(LightType value) { return kLightTypeNames.name(value); }
std::optional<Mapping> parseMapping(std::string_view name) { return kMappingNames.parse(name); }
std::string_view mappingName(Mapping value) { return kMappingNames.name(value); }
std::optional<BuildQuality> parseBuildQuality(std::string_view name) {
  return kBuildQualityNames.parse(name);
}
std::string_view buildQualityName(BuildQuality value) { return kBuildQualityNames.name(value); }
std::optional<Combine> parseCombine(std::string_view name) { return kCombineNames.parse(name); }
std::string_view combineName(Combine value) { return kCombineNames.name(value); }
std::optional<BlendFactor> parseBlendFactor(std::string_view name) { return kBlendFactorNames.parse(name); }
std::string_view blendFactorName(BlendFactor value) { return kBlendFactorNames.name(value); }

vec4 combine(Combine mode, const vec4& f, const vec4& t, bool textureHasAlpha, const vec3& cc) {
  const vec3 cf(f), ct(t);
  switch (mode) {
    case Combine::kReplace: return vec4(ct, textureHasAlpha ? t.a : f.a);
    case Combine::kModulate: return vec4(cf * ct, f.a * t.a);
    case Combine::kDecal: return vec4(cf * (1.0f - t.a) + ct * t.a, f.a);
    case Combine::kBlend: return vec4(cf * (vec3(1.0f) - ct) + cc * ct, f.a * t.a);
    case Combine::kAdd: return vec4(cf + ct, f.a * t.a);
  }
  return f;
}

namespace {
vec3 factor(BlendFactor b, const vec4& src, const vec3& dst) {
  switch (b) {
    case BlendFactor::kZero: return vec3(0.0f);
    case BlendFactor::kOne: return vec3(1.0f);
    case BlendFactor::kSrcColor: return vec3(src);
    case BlendFactor::kOneMinusSrcColor: return vec3(1.0f) - vec3(src);
    case BlendFactor::kDstColor: return dst;
    case BlendFactor::kOneMinusDstColor: return vec3(1.0f) - dst;
    case BlendFactor::kSrcAlpha: return vec3(src.a);
    case BlendFactor::kOneMinusSrcAlpha: return vec3(1.0f - src.a);
    case BlendFactor::kDstAlpha: return vec3(1.0f);
    case BlendFactor::kOneMinusDstAlpha: return vec3(0.0f);
  }
  return vec3(0.0f);
}
}  // namespace

vec3 blend(BlendFactor s, BlendFactor d, const vec4& src, const vec3& dst) {
  return vec3(src) * factor(s, src, dst) + dst * factor(d, src, dst);
}

namespace {

using detail::finite3;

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
  if (!(e.intensity >= 0 && std::isfinite(e.intensity)))
    throwInput("environment intensity must be finite and >= 0");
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
    if (!(l.constant >= 0 && l.linear >= 0 && l.quadratic >= 0) ||
        !std::isfinite(l.constant + l.linear + l.quadratic) || l.constant + l.linear + l.quadratic <= 0)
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
    if (!(l.exponent >= 0 && l.exponent <= 128))
      throwInput("spot exponent ", l.exponent, " must be in 0 … 128");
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
  for (const TextureLayer& l : m.layers) {
    if (!l.texture) throwInput("a texture layer needs a texture");
    checkColor(l.color, "texture layer colour");
    if (!(std::isfinite(l.scale.x) && std::isfinite(l.scale.y)))
      throwInput("texture layer scale must be finite");
  }
  if (!(m.alpha >= 0 && m.alpha <= 1)) throwInput("material alpha ", m.alpha, " must be in 0 … 1");
  if (m.blend && m.transmissive != vec3(0.0f))
    throwInput("a material blends (glBlendFunc) or refracts (transmissive), not both");
}

void validate(const Camera& c) {
  if (!finite3(c.position) || !finite3(c.lookAt) || !finite3(c.up))
    throwInput("camera vectors must be finite");
  const dvec3 w = c.position - c.lookAt;
  if (glm::length(w) <= 0) throwInput("camera position and look_at coincide");
  if (glm::length(glm::cross(glm::normalize(w), c.up)) < 1e-9)
    throwInput("camera up is parallel to the view direction (or zero)");
  if (!c.orthographic && !(c.fov > 0 && c.fov < 180))
    throwInput("camera fov ", c.fov, " must be in (0, 180) degrees");
  if (c.orthographic && !(c.height > 0 && std::isfinite(c.height)))
    throwInput("orthographic camera height ", c.height, " must be positive");
  // Past 1e9 the lens's ray origins overflow Embree's ray set-up (origin
  // times reciprocal direction) for nearly axis-aligned rays.
  if (!(c.aperture >= 0) || !(c.aperture <= 1e9))
    throwInput("camera aperture ", c.aperture, " must be in 0 … 1e9");
  if (!(c.far >= 0) || !std::isfinite(c.far))
    throwInput("camera far ", c.far, " must be finite and ≥ 0 (0: none)");
  if (!(c.focusDistance >= 0) || !std::isfinite(c.focusDistance))
    throwInput("camera focus_distance ", c.focusDistance, " must be finite and ≥ 0 (0: look_at's)");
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
  const dvec3 w(std::sin(az) * std::cos(el), std::sin(el),
                std::cos(az) * std::cos(el));  // towards the camera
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

}  // namespace proc::render
