// Scene files written back (--save-scene): every resolved value in fixed,
// shortest round-trip form, so a saved scene reloads to the same render.
#include "proc/scene/scene.hpp"

#include <filesystem>

#include <sstream>

#include "proc/core/error.hpp"
#include "proc/core/format.hpp"

namespace proc::scene {

namespace {

// −0 is written as 0: TOML reads "-0" as the integer 0, so "-0" would not
// save again to itself.
std::string num(double v) { return shortest(v == 0 ? 0.0 : v); }
std::string arr(const dvec3& v) { return cat("[", num(v.x), ", ", num(v.y), ", ", num(v.z), "]"); }
std::string arr(const vec3& v) { return arr(dvec3(v)); }
std::string str(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\')
      out += '\\', out += c;
    else if (static_cast<unsigned char>(c) < 0x20)
      out += cat("\\u00", "0123456789abcdef"[(c >> 4) & 15], "0123456789abcdef"[c & 15]);
    else
      out += c;
  }
  return out + "\"";
}
std::string key(std::string_view k) {
  const bool bare = !k.empty() && std::all_of(k.begin(), k.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
  return bare ? std::string(k) : str(k);
}
std::string seedValue(std::uint64_t seed) {
  return seed > std::uint64_t(std::numeric_limits<std::int64_t>::max()) ? str(std::to_string(seed))
                                                                        : std::to_string(seed);
}
const char* b(bool v) { return v ? "true" : "false"; }

}  // namespace

// A file name as the saved scene must write it: as written when it was
// resolved against the scene's own folder, else (read from an included
// file in another folder) the resolved path, absolute.
std::string fileName(const SceneDesc& s, const std::string& written, const std::string& resolved) {
  const std::string here = (std::filesystem::path(written).is_absolute() || s.dir.empty())
                               ? written
                               : (std::filesystem::path(s.dir) / written).lexically_normal().string();
  if (here == resolved) return written;
  std::error_code ec;
  const std::filesystem::path abs = std::filesystem::absolute(resolved, ec);
  return ec ? resolved : abs.lexically_normal().string();
}

std::string textureName(const SceneDesc& s, const TextureDesc& t) {
  return t.path.empty() ? t.spec : fileName(s, t.spec, t.path);
}

std::string displacement(const ObjectDesc& ob) {
  if (ob.displace.empty()) return "";
  return cat("displace = ", str(ob.displace), "\ndisplace_scale = ", num(ob.displaceScale),
             "\ndisplace_frequency = ", num(ob.displaceFrequency), "\nresolution = ", ob.resolution,
             "\nseed = ", seedValue(ob.seed), "\n");
}

std::string nameList(const std::vector<std::string>& names) {
  std::string out = "[";
  for (std::size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + str(names[i]);
  return out + "]";
}

std::string saveScene(const SceneDesc& s, const render::Bounds* bounds) {
  std::ostringstream o;
  o << "# Resolved scene: every value explicit (written by proc render --save-scene).\n";
  o << "objects = [";
  for (std::size_t i = 0; i < s.rendered.size(); ++i) o << (i ? ", " : "") << str(s.rendered[i]);
  o << "]\n\n[render]\n";
  const render::Settings& st = s.settings;
  o << "size = [" << st.width << ", " << st.height << "]\nspp = " << st.spp
    << "\nshading = " << str(render::shadingName(st.shading)) << "\nforce_shading = " << b(st.forceShading)
    << "\nhighlight = " << str(render::highlightName(st.highlight)) << "\nshadows = " << b(st.shadows)
    << "\nquality = " << str(render::buildQualityName(s.quality)) << "\nambient = " << arr(st.globalAmbient)
    << "\nbackground = " << arr(st.background) << "\nterminator_fix = " << b(st.terminatorFix)
    << "\npackets = " << b(st.packets) << "\nmax_depth = " << st.maxDepth
    << "\nmin_weight = " << num(st.minWeight) << "\ntextures = " << b(st.textures) << "\n";
  {
    const render::Environment& e = st.environment;
    using T = render::Environment::Type;
    o << "\n[environment]\ntype = "
      << str(e.type == T::kBackground ? "background"
             : e.type == T::kSky      ? "sky"
                                      : "image")
      << "\n";
    if (e.type == T::kImage) o << "file = " << str(textureName(s, s.environmentImage)) << "\n";
    o << "zenith = " << arr(e.zenith) << "\nhorizon = " << arr(e.horizon) << "\nground = " << arr(e.ground)
      << "\nsun_direction = " << arr(e.sunDirection) << "\nsun_color = " << arr(e.sunColor)
      << "\nsun_angle = " << num(e.sunAngle) << "\nintensity = " << num(e.intensity)
      << "\nrotate = " << num(e.rotate) << "\n";
  }
  o << "\n[camera]\n";
  render::Camera c = s.camera;
  bool autoCam = s.cameraAuto;
  if (autoCam && bounds) {
    c = resolveCamera(s, *bounds);
    autoCam = false;
  }
  o << "auto = " << b(autoCam) << "\ntype = " << str(c.orthographic ? "orthographic" : "perspective")
    << "\nposition = " << arr(c.position) << "\nlook_at = " << arr(c.lookAt) << "\nup = " << arr(c.up)
    << "\nfov = " << num(c.fov) << "\nheight = " << num(c.height) << "\naperture = " << num(c.aperture)
    << "\n";
  if (c.aperture > 0 && c.focusDistance > 0) o << "focus_distance = " << num(c.focusDistance) << "\n";
  o << "far = " << num(c.far) << "\n";
  for (const render::Light& l : resolveLights(s)) {
    o << "\n[[light]]\ntype = " << str(render::lightTypeName(l.type)) << "\n";
    if (l.type == render::LightType::kDirectional || l.type == render::LightType::kSpot)
      o << "direction = " << arr(l.direction) << "\n";
    if (l.type != render::LightType::kDirectional)
      o << "position = " << arr(l.position) << "\nattenuation = [" << num(l.constant) << ", " << num(l.linear)
        << ", " << num(l.quadratic) << "]\n";
    if (l.type == render::LightType::kSpot)
      o << "cutoff = " << num(l.cutoff) << "\nexponent = " << num(l.exponent) << "\n";
    if (l.type == render::LightType::kSphere) o << "radius = " << num(l.radius) << "\n";
    if (l.type == render::LightType::kRect)
      o << "edge_u = " << arr(l.edgeU) << "\nedge_v = " << arr(l.edgeV) << "\n";
    if (l.type == render::LightType::kSphere || l.type == render::LightType::kRect)
      o << "samples = " << l.samples << "\n";
    o << "ambient = " << arr(l.ambient) << "\ndiffuse = " << arr(l.diffuse)
      << "\nspecular = " << arr(l.specular) << "\nshadows = " << b(l.shadows) << "\n";
  }
  for (const MaterialDesc& md : s.materials) {
    const render::Material& m = md.material;
    o << "\n[material." << key(md.name) << "]\nambient = " << arr(m.ambient)
      << "\ndiffuse = " << arr(m.diffuse) << "\nspecular = " << arr(m.specular)
      << "\nemission = " << arr(m.emission) << "\nshininess = " << num(m.shininess)
      << "\ntwo_sided = " << b(m.twoSided)
      << "\nshading = " << str(m.shading ? render::shadingName(*m.shading) : "default")
      << "\nvertex_colors = " << b(m.vertexColors) << "\nreflective = " << arr(m.reflective)
      << "\ntransmissive = " << arr(m.transmissive) << "\nior = " << num(m.ior) << "\n";
    if (!md.texture.empty()) o << "texture = " << str(textureName(s, md.texture)) << "\n";
    if (!md.bump.empty()) o << "bump = " << str(textureName(s, md.bump)) << "\n";
    o << "texture_filter = " << str(render::filterName(m.filter)) << "\ntexture_scale = [" << num(m.uvScale.x)
      << ", " << num(m.uvScale.y) << "]\ntexture_seed = " << seedValue(md.textureSeed)
      << "\nmapping = " << str(render::mappingName(m.mapping)) << "\nbump_scale = " << num(m.bumpScale)
      << "\nalpha = " << num(m.alpha) << "\n";
    if (!md.layers.empty()) {
      o << "layers = [";
      for (std::size_t i = 0; i < md.layers.size(); ++i) {
        const LayerDesc& l = md.layers[i];
        o << (i ? ", " : "") << "{ texture = " << str(textureName(s, l.texture))
          << ", mode = " << str(render::combineName(l.mode)) << ", color = " << arr(l.color) << ", scale = ["
          << num(l.scale.x) << ", " << num(l.scale.y) << "] }";
      }
      o << "]\n";
    }
    if (m.blend)
      o << "blend = [" << str(render::blendFactorName(m.blendSrc)) << ", "
        << str(render::blendFactorName(m.blendDst)) << "]\n";
  }
  for (const ObjectDesc& ob : s.objects) {
    o << "\n[object." << key(ob.name) << "]\ntype = " << str(objectTypeName(ob.type)) << "\n";
    if (!ob.material.empty()) o << "material = " << str(ob.material) << "\n";
    if (ob.type != ObjectType::kScatter)
      o << "translate = " << arr(ob.translate) << "\nrotate = " << arr(ob.rotate)
        << "\nscale = " << arr(ob.scale) << "\n";
    const std::string file = ob.file.empty() ? "" : str(fileName(s, ob.file, ob.path));
    switch (ob.type) {
      case ObjectType::kMesh: o << "file = " << file << "\n"; break;
      case ObjectType::kHeightmap:
        o << "file = " << file << "\nheight_scale = " << num(ob.heightScale) << "\ncell = " << num(ob.cell)
          << "\nas = " << str(ob.as) << "\n";
        break;
      case ObjectType::kTerrain:
        o << "size = " << ob.size << "\nmethod = " << str(ob.method) << "\nhurst = " << num(ob.hurst)
          << "\namplitude = " << num(ob.amplitude) << "\ncell = " << num(ob.cell)
          << "\nseed = " << seedValue(ob.seed) << "\nas = " << str(ob.as) << "\n";
        break;
      case ObjectType::kLsystem:
        o << "file = " << file << "\n";
        if (ob.iterations) o << "iterations = " << *ob.iterations << "\n";
        if (ob.seedSet) o << "seed = " << seedValue(ob.seed) << "\n";
        o << "sides = " << ob.sides << "\nas = " << str(ob.as) << "\n";
        break;
      case ObjectType::kSphere:
        o << "center = " << arr(ob.center) << "\nradius = " << num(ob.radius) << "\n" << displacement(ob);
        break;
      case ObjectType::kPlane:
        o << "size = [" << num(ob.extent.x) << ", " << num(ob.extent.y) << "]\n" << displacement(ob);
        break;
      case ObjectType::kFractal:
        o << "kind = " << str(ob.kind) << "\n";
        if (ob.kind == "ifs")
          o << "file = " << file << "\npoints = " << ob.points << "\nradius = " << num(ob.pointRadius)
            << "\nseed = " << seedValue(ob.seed) << "\n";
        else
          o << "level = " << ob.level << "\n";
        if (ob.kind == "snowflake") o << "height = " << num(ob.height) << "\n";
        break;
      case ObjectType::kInstance:
        o << "source = " << str(ob.sources.at(0)) << "\ntint = " << arr(ob.tint) << "\n";
        break;
      case ObjectType::kScatter:
        o << "source = " << nameList(ob.sources) << "\non = " << str(ob.on) << "\n";
        if (ob.count > 0)
          o << "count = " << ob.count << "\n";
        else
          o << "density = " << num(ob.density) << "\n";
        if (ob.seedSet) o << "seed = " << seedValue(ob.seed) << "\n";
        o << "min_distance = " << num(ob.minDistance) << "\nslope_max = " << num(ob.slopeMax)
          << "\nheight_range = [" << num(ob.heightRange.x) << ", " << num(ob.heightRange.y)
          << "]\nscale_range = [" << num(ob.scaleRange.x) << ", " << num(ob.scaleRange.y)
          << "]\nalign = " << str(ob.align) << "\nvariants = " << ob.variants << "\n";
        if (!ob.densityMap.empty())
          o << "density_map = " << str(textureName(s, ob.densityMap))
            << "\ndensity_scale = " << num(ob.densityScale) << "\n";
        break;
    }
  }
  return o.str();
}

}  // namespace proc::scene
