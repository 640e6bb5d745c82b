#include "proc/scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

#include <toml++/toml.h>

#include "proc/core/color.hpp"
#include "proc/core/error.hpp"
#include "proc/core/format.hpp"
#include "proc/io/image.hpp"
#include "proc/io/mesh_io.hpp"
#include "proc/lsystem/derivation.hpp"
#include "proc/lsystem/grammar.hpp"
#include "proc/lsystem/plant.hpp"
#include "proc/mesh/heightfield_mesh.hpp"
#include "proc/noise/texture.hpp"
#include "proc/render/texture.hpp"
#include "proc/terrain/fractal_terrain.hpp"

namespace proc::scene {

std::string_view objectTypeName(ObjectType t) {
  switch (t) {
    case ObjectType::kMesh: return "mesh";
    case ObjectType::kHeightmap: return "heightmap";
    case ObjectType::kTerrain: return "terrain";
    case ObjectType::kLsystem: return "lsystem";
    case ObjectType::kSphere: return "sphere";
    case ObjectType::kPlane: return "plane";
  }
  return "?";
}

namespace {

std::optional<ObjectType> parseObjectType(std::string_view n) {
  for (ObjectType t : {ObjectType::kMesh, ObjectType::kHeightmap, ObjectType::kTerrain, ObjectType::kLsystem,
                       ObjectType::kSphere, ObjectType::kPlane})
    if (objectTypeName(t) == n) return t;
  return std::nullopt;
}

class Parser {
 public:
  explicit Parser(std::string path) : path_(std::move(path)) {}

  std::string where(const toml::source_region& s) const {
    int column = int(s.begin.column);
    if (columns_) {
      const auto it = columns_->find(int(s.begin.line));
      if (it != columns_->end() && column >= 1 && std::size_t(column) <= it->second.size())
        column = it->second[std::size_t(column) - 1];
    }
    return cat(path_, ":", s.begin.line, ":", column);
  }
  void setColumns(const std::map<int, std::vector<int>>* columns) { columns_ = columns; }
  template <class... A>
  [[noreturn]] void fail(const toml::source_region& s, const A&... a) const {
    throwInput(where(s), ": ", a...);
  }

  void keys(const toml::table& t, const std::vector<std::string_view>& allowed, std::string_view section) const {
    for (auto&& [k, v] : t) {
      (void)v;
      if (std::find(allowed.begin(), allowed.end(), k.str()) == allowed.end())
        fail(k.source(), "unknown key '", k.str(), "' in ", section, didYouMean(k.str(), allowed));
    }
  }

  double number(const toml::node& n, std::string_view key, double lo, double hi) const {
    double v;
    if (auto i = n.as_integer()) v = double(i->get());
    else if (auto f = n.as_floating_point()) v = f->get();
    else fail(n.source(), "'", key, "' must be a number");
    if (!std::isfinite(v) || v < lo || v > hi)
      fail(n.source(), "'", key, "' = ", shortest(v), " is out of range (", shortest(lo), " … ", shortest(hi), ")");
    return v;
  }
  std::int64_t integer(const toml::node& n, std::string_view key, std::int64_t lo, std::int64_t hi) const {
    auto i = n.as_integer();
    if (!i) fail(n.source(), "'", key, "' must be an integer");
    if (i->get() < lo || i->get() > hi) fail(n.source(), "'", key, "' = ", i->get(), " is out of range (", lo, " … ", hi, ")");
    return i->get();
  }
  bool boolean(const toml::node& n, std::string_view key) const {
    auto b = n.as_boolean();
    if (!b) fail(n.source(), "'", key, "' must be true or false");
    return b->get();
  }
  std::string string(const toml::node& n, std::string_view key) const {
    auto s = n.as_string();
    if (!s) fail(n.source(), "'", key, "' must be a string");
    return s->get();
  }
  template <int N>
  glm::vec<N, double> vector(const toml::node& n, std::string_view key, double lo, double hi) const {
    auto a = n.as_array();
    if (!a || a->size() != N) fail(n.source(), "'", key, "' must be an array of ", N, " numbers");
    glm::vec<N, double> v;
    for (int i = 0; i < N; ++i) v[i] = number(*a->get(std::size_t(i)), key, lo, hi);
    return v;
  }
  vec3 color(const toml::node& n, std::string_view key) const {
    if (n.is_integer() || n.is_floating_point()) return vec3(float(number(n, key, 0, 1e6)));
    return vec3(vector<3>(n, key, 0, 1e6));
  }
  std::uint64_t seed(const toml::node& n, std::string_view key) const {
    if (auto i = n.as_integer()) {
      if (i->get() < 0) fail(n.source(), "'", key, "' must not be negative");
      return std::uint64_t(i->get());
    }
    if (auto s = n.as_string()) {
      const std::string& t = s->get();
      std::uint64_t v = 0;
      if (t.empty() || t.size() > 20 || !std::all_of(t.begin(), t.end(), [](char c) { return c >= '0' && c <= '9'; }))
        fail(n.source(), "'", key, "' must be a decimal integer (a string above 2^63 − 1)");
      for (char c : t) {
        if (v > (std::numeric_limits<std::uint64_t>::max() - std::uint64_t(c - '0')) / 10)
          fail(n.source(), "'", key, "' = ", t, " exceeds 2^64 − 1");
        v = v * 10 + std::uint64_t(c - '0');
      }
      return v;
    }
    fail(n.source(), "'", key, "' must be an integer (or a decimal string above 2^63 − 1)");
  }
  const toml::table& table(const toml::node& n, std::string_view key) const {
    auto t = n.as_table();
    if (!t) fail(n.source(), "'", key, "' must be a table");
    return *t;
  }
  template <class Fn>
  void rethrowAt(const toml::source_region& s, Fn&& fn) const {
    try {
      fn();
    } catch (const Error& e) {
      fail(s, e.what());
    }
  }

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  const std::map<int, std::vector<int>>* columns_ = nullptr;
};

void parseRender(const Parser& P, const toml::table& t, SceneDesc& s) {
  P.keys(t,
         {"size", "spp", "shading", "force_shading", "highlight", "shadows", "quality", "ambient", "background",
          "terminator_fix", "packets", "max_depth", "min_weight", "textures"},
         "[render]");
  render::Settings& st = s.settings;
  if (auto n = t.get("size")) {
    if (auto str = n->as_string()) {
      const std::string& v = str->get();
      int w = 0, h = 0;
      char x = 0, extra = 0;
      std::istringstream in(v);
      if (!(in >> w >> x >> h) || x != 'x' || (in >> extra)) P.fail(n->source(), "'size' must be \"WIDTHxHEIGHT\" or [W, H]");
      st.width = w, st.height = h;
    } else {
      const auto v = P.vector<2>(*n, "size", 1, 65536);
      if (v.x != std::floor(v.x) || v.y != std::floor(v.y)) P.fail(n->source(), "'size' must be whole pixels");
      st.width = int(v.x), st.height = int(v.y);
    }
    if (st.width < 1 || st.height < 1 || st.width > 65536 || st.height > 65536)
      P.fail(n->source(), "'size' ", st.width, "x", st.height, " is out of range (1 … 65536 per side)");
  }
  if (auto n = t.get("spp")) {
    st.spp = int(P.integer(*n, "spp", 1, 4096));
    P.rethrowAt(n->source(), [&] { render::validate(st); });
  }
  if (auto n = t.get("shading")) {
    auto m = render::parseShading(P.string(*n, "shading"));
    if (!m) P.fail(n->source(), "'shading' must be \"phong\", \"gouraud\" or \"flat\"");
    st.shading = *m;
  }
  if (auto n = t.get("force_shading")) st.forceShading = P.boolean(*n, "force_shading");
  if (auto n = t.get("highlight")) {
    auto h = render::parseHighlight(P.string(*n, "highlight"));
    if (!h) P.fail(n->source(), "'highlight' must be \"phong\" (r·v) or \"blinn\" (n·h)");
    st.highlight = *h;
  }
  if (auto n = t.get("shadows")) st.shadows = P.boolean(*n, "shadows");
  if (auto n = t.get("quality")) {
    auto q = render::parseBuildQuality(P.string(*n, "quality"));
    if (!q) P.fail(n->source(), "'quality' must be \"low\", \"medium\" or \"high\"");
    s.quality = *q;
  }
  if (auto n = t.get("ambient")) st.globalAmbient = P.color(*n, "ambient");
  if (auto n = t.get("background")) st.background = P.color(*n, "background");
  if (auto n = t.get("terminator_fix")) st.terminatorFix = P.boolean(*n, "terminator_fix");
  if (auto n = t.get("packets")) st.packets = P.boolean(*n, "packets");
  if (auto n = t.get("max_depth")) st.maxDepth = int(P.integer(*n, "max_depth", 0, 64));
  if (auto n = t.get("min_weight")) st.minWeight = float(P.number(*n, "min_weight", 0, 1));
  if (auto n = t.get("textures")) st.textures = P.boolean(*n, "textures");
}

const std::vector<std::string_view> kPresets = {"marble", "wood", "clouds", "granite", "checker"};

TextureDesc parseTexture(const Parser& P, const toml::node& n, std::string_view key, const SceneDesc& s) {
  TextureDesc d;
  d.spec = P.string(n, key);
  d.where = P.where(n.source());
  if (d.spec.empty()) P.fail(n.source(), "'", key, "' is empty");
  if (std::find(kPresets.begin(), kPresets.end(), d.spec) != kPresets.end()) return d;
  if (!io::imageFormatFromPath(d.spec))
    P.fail(n.source(), "'", key, "' = \"", d.spec, "\" is neither a procedural texture (marble, wood, clouds, granite, checker)",
           didYouMean(d.spec, kPresets), " nor an image (", io::imageExtensions(), ")");
  d.path = (std::filesystem::path(d.spec).is_absolute() || s.dir.empty())
               ? d.spec
               : (std::filesystem::path(s.dir) / d.spec).lexically_normal().string();
  return d;
}

void parseEnvironment(const Parser& P, const toml::table& t, SceneDesc& s) {
  P.keys(t, {"type", "file", "zenith", "horizon", "ground", "sun_direction", "sun_color", "sun_angle", "intensity", "rotate"},
         "[environment]");
  render::Environment& e = s.settings.environment;
  e.type = render::Environment::Type::kSky;
  if (auto n = t.get("type")) {
    const std::string v = P.string(*n, "type");
    if (v == "background") e.type = render::Environment::Type::kBackground;
    else if (v == "sky") e.type = render::Environment::Type::kSky;
    else if (v == "image") e.type = render::Environment::Type::kImage;
    else P.fail(n->source(), "environment 'type' must be \"background\", \"sky\" or \"image\"");
  }
  if (auto n = t.get("file")) {
    if (e.type != render::Environment::Type::kImage) P.fail(n->source(), "'file' needs type = \"image\"");
    s.environmentImage = parseTexture(P, *n, "file", s);
    if (s.environmentImage.path.empty()) P.fail(n->source(), "an environment 'file' must be an image");
  } else if (e.type == render::Environment::Type::kImage) {
    P.fail(t.source(), "an image environment needs a 'file' (equirectangular)");
  }
  if (auto n = t.get("zenith")) e.zenith = P.color(*n, "zenith");
  if (auto n = t.get("horizon")) e.horizon = P.color(*n, "horizon");
  if (auto n = t.get("ground")) e.ground = P.color(*n, "ground");
  if (auto n = t.get("sun_direction")) {
    e.sunDirection = P.vector<3>(*n, "sun_direction", -1e300, 1e300);
    if (glm::length(e.sunDirection) <= 0) P.fail(n->source(), "'sun_direction' must not be zero");
  }
  if (auto n = t.get("sun_color")) e.sunColor = P.color(*n, "sun_color");
  if (auto n = t.get("sun_angle")) e.sunAngle = float(P.number(*n, "sun_angle", 0, 180));
  if (auto n = t.get("intensity")) e.intensity = float(P.number(*n, "intensity", 0, 1e6));
  if (auto n = t.get("rotate")) e.rotate = P.number(*n, "rotate", -1e6, 1e6);
}

void parseCamera(const Parser& P, const toml::table& t, SceneDesc& s) {
  P.keys(t, {"auto", "type", "position", "look_at", "up", "fov", "height"}, "[camera]");
  render::Camera& c = s.camera;
  if (auto n = t.get("type")) {
    const std::string v = P.string(*n, "type");
    if (v != "perspective" && v != "orthographic")
      P.fail(n->source(), "camera 'type' must be \"perspective\" or \"orthographic\"");
    c.orthographic = v == "orthographic";
  }
  const double big = 1e300;
  if (auto n = t.get("position")) c.position = P.vector<3>(*n, "position", -big, big);
  if (auto n = t.get("look_at")) c.lookAt = P.vector<3>(*n, "look_at", -big, big);
  if (auto n = t.get("up")) c.up = P.vector<3>(*n, "up", -big, big);
  if (auto n = t.get("fov")) c.fov = P.number(*n, "fov", 1e-6, 179.999);
  if (auto n = t.get("height")) c.height = P.number(*n, "height", 1e-300, big);
  s.cameraAuto = !t.get("position") && !t.get("look_at");
  if (auto n = t.get("auto")) s.cameraAuto = P.boolean(*n, "auto");
  if (!s.cameraAuto) P.rethrowAt(t.source(), [&] { render::validate(c); });
}

void parseLight(const Parser& P, const toml::table& t, SceneDesc& s) {
  P.keys(t,
         {"type", "direction", "position", "ambient", "diffuse", "specular", "attenuation", "cutoff", "exponent",
          "shadows", "radius", "edge_u", "edge_v", "samples"},
         "[[light]]");
  render::Light l;
  if (auto n = t.get("type")) {
    auto ty = render::parseLightType(P.string(*n, "type"));
    if (!ty) P.fail(n->source(), "light 'type' must be \"directional\", \"point\", \"spot\", \"sphere\" or \"rect\"");
    l.type = *ty;
  }
  const double big = 1e300;
  if (auto n = t.get("direction")) l.direction = P.vector<3>(*n, "direction", -big, big);
  if (auto n = t.get("position")) l.position = P.vector<3>(*n, "position", -big, big);
  if (l.type == render::LightType::kDirectional && t.get("position"))
    P.fail(t.get("position")->source(), "a directional light has a 'direction', not a 'position'");
  if (l.type != render::LightType::kDirectional && !t.get("position"))
    P.fail(t.source(), "a ", render::lightTypeName(l.type), " light needs a 'position'");
  if (auto n = t.get("ambient")) l.ambient = P.color(*n, "ambient");
  if (auto n = t.get("diffuse")) l.diffuse = P.color(*n, "diffuse");
  if (auto n = t.get("specular")) l.specular = P.color(*n, "specular");
  if (auto n = t.get("attenuation")) {
    const dvec3 a = P.vector<3>(*n, "attenuation", 0, 1e30);
    if (a.x + a.y + a.z <= 0) P.fail(n->source(), "'attenuation' [constant, linear, quadratic] must not be all zero");
    l.constant = a.x, l.linear = a.y, l.quadratic = a.z;
  }
  if (auto n = t.get("cutoff")) {
    l.cutoff = P.number(*n, "cutoff", 0, 180);
    if (l.cutoff > 90 && l.cutoff != 180) P.fail(n->source(), "'cutoff' must be in 0 … 90 degrees, or 180 (no cone)");
  }
  if (auto n = t.get("exponent")) l.exponent = P.number(*n, "exponent", 0, 128);
  if (auto n = t.get("shadows")) l.shadows = P.boolean(*n, "shadows");
  const bool area = l.type == render::LightType::kSphere || l.type == render::LightType::kRect;
  for (const char* key : {"radius", "edge_u", "edge_v", "samples"})
    if (auto n = t.get(key); n && !area) P.fail(n->source(), "'", key, "' is for area lights (type sphere or rect)");
  if (auto n = t.get("radius")) {
    if (l.type != render::LightType::kSphere) P.fail(n->source(), "'radius' is for sphere lights");
    l.radius = P.number(*n, "radius", 1e-30, 1e30);
  }
  if (auto n = t.get("edge_u")) l.edgeU = P.vector<3>(*n, "edge_u", -1e30, 1e30);
  if (auto n = t.get("edge_v")) l.edgeV = P.vector<3>(*n, "edge_v", -1e30, 1e30);
  if (auto n = t.get("samples")) l.samples = int(P.integer(*n, "samples", 1, 1024));
  P.rethrowAt(t.source(), [&] { render::validate(l); });
  s.lights.push_back(l);
}

void parseMaterial(const Parser& P, const std::string& name, const toml::table& t, SceneDesc& s) {
  P.keys(t,
         {"ambient", "diffuse", "specular", "emission", "shininess", "two_sided", "shading", "vertex_colors",
          "reflective", "transmissive", "ior", "texture", "texture_filter", "texture_scale", "texture_seed", "mapping",
          "bump", "bump_scale"},
         cat("[material.", name, "]"));
  MaterialDesc md;
  md.name = name;
  render::Material& m = md.material;
  if (auto n = t.get("ambient")) m.ambient = P.color(*n, "ambient");
  if (auto n = t.get("diffuse")) m.diffuse = P.color(*n, "diffuse");
  if (auto n = t.get("specular")) m.specular = P.color(*n, "specular");
  if (auto n = t.get("emission")) m.emission = P.color(*n, "emission");
  if (auto n = t.get("shininess")) m.shininess = float(P.number(*n, "shininess", 0, 10000));
  if (auto n = t.get("two_sided")) m.twoSided = P.boolean(*n, "two_sided");
  if (auto n = t.get("vertex_colors")) m.vertexColors = P.boolean(*n, "vertex_colors");
  if (auto n = t.get("shading")) {
    const std::string v = P.string(*n, "shading");
    if (v != "default") {
      auto sh = render::parseShading(v);
      if (!sh) P.fail(n->source(), "'shading' must be \"phong\", \"gouraud\", \"flat\" or \"default\"");
      m.shading = *sh;
    }
  }
  if (auto n = t.get("reflective")) m.reflective = P.color(*n, "reflective");
  if (auto n = t.get("transmissive")) m.transmissive = P.color(*n, "transmissive");
  if (auto n = t.get("ior")) m.ior = float(P.number(*n, "ior", 1, 10));
  if (auto n = t.get("texture")) md.texture = parseTexture(P, *n, "texture", s);
  if (auto n = t.get("bump")) md.bump = parseTexture(P, *n, "bump", s);
  if (auto n = t.get("texture_filter")) {
    auto f = render::parseFilter(P.string(*n, "texture_filter"));
    if (!f) P.fail(n->source(), "'texture_filter' must be nearest, bilinear, bicubic, trilinear or anisotropic");
    m.filter = *f;
  }
  if (auto n = t.get("texture_scale")) {
    if (n->is_array()) m.uvScale = vec2(P.vector<2>(*n, "texture_scale", -1e30, 1e30));
    else m.uvScale = vec2(float(P.number(*n, "texture_scale", -1e30, 1e30)));
  }
  if (auto n = t.get("texture_seed")) md.textureSeed = P.seed(*n, "texture_seed");
  if (auto n = t.get("mapping")) {
    auto mp = render::parseMapping(P.string(*n, "mapping"));
    if (!mp) P.fail(n->source(), "'mapping' must be uv, planar, spherical or cylindrical");
    m.mapping = *mp;
  }
  if (auto n = t.get("bump_scale")) m.bumpScale = float(P.number(*n, "bump_scale", -1e30, 1e30));
  s.materials.push_back(std::move(md));
}

void parseObject(const Parser& P, const std::string& name, const toml::table& t, SceneDesc& s) {
  ObjectDesc o;
  o.name = name;
  o.where = P.where(t.source());
  const std::string section = cat("[object.", name, "]");
  const toml::node* tn = t.get("type");
  if (!tn) P.fail(t.source(), section, " needs a 'type' (mesh, heightmap, terrain, lsystem, sphere, plane)");
  const std::string type = P.string(*tn, "type");
  auto ty = parseObjectType(type);
  if (!ty) {
    const std::vector<std::string_view> names = {"mesh", "heightmap", "terrain", "lsystem", "sphere", "plane"};
    P.fail(tn->source(), "unknown object type '", type, "'", didYouMean(type, names),
           " (mesh, heightmap, terrain, lsystem, sphere, plane)");
  }
  o.type = *ty;
  std::vector<std::string_view> allowed = {"type", "material", "translate", "rotate", "scale"};
  switch (o.type) {
    case ObjectType::kMesh: allowed.insert(allowed.end(), {"file"}); break;
    case ObjectType::kHeightmap: allowed.insert(allowed.end(), {"file", "height_scale", "cell", "as"}); break;
    case ObjectType::kTerrain:
      allowed.insert(allowed.end(), {"size", "method", "hurst", "amplitude", "cell", "seed", "as"});
      break;
    case ObjectType::kLsystem: allowed.insert(allowed.end(), {"file", "iterations", "seed", "sides", "as"}); break;
    case ObjectType::kSphere: allowed.insert(allowed.end(), {"center", "radius"}); break;
    case ObjectType::kPlane: allowed.insert(allowed.end(), {"size"}); break;
  }
  P.keys(t, allowed, cat(section, " (type ", type, ")"));
  const double big = 1e300;
  if (auto n = t.get("material")) o.material = P.string(*n, "material");
  if (auto n = t.get("translate")) o.translate = P.vector<3>(*n, "translate", -big, big);
  if (auto n = t.get("rotate")) o.rotate = P.vector<3>(*n, "rotate", -1e6, 1e6);
  if (auto n = t.get("scale")) {
    if (n->is_array()) o.scale = P.vector<3>(*n, "scale", -1e30, 1e30);
    else o.scale = dvec3(P.number(*n, "scale", -1e30, 1e30));
    if (o.scale.x == 0 || o.scale.y == 0 || o.scale.z == 0) P.fail(n->source(), "'scale' must not be zero");
  }
  const bool needsFile = o.type == ObjectType::kMesh || o.type == ObjectType::kHeightmap || o.type == ObjectType::kLsystem;
  if (needsFile) {
    const toml::node* fn = t.get("file");
    if (!fn) P.fail(t.source(), section, " (type ", type, ") needs a 'file'");
    o.file = P.string(*fn, "file");
    if (o.file.empty()) P.fail(fn->source(), "'file' is empty");
    o.fileWhere = P.where(fn->source());
    o.path = (std::filesystem::path(o.file).is_absolute() || s.dir.empty())
                 ? o.file
                 : (std::filesystem::path(s.dir) / o.file).lexically_normal().string();
    if (o.type == ObjectType::kMesh && !io::meshFormatFromPath(o.file))
      P.fail(fn->source(), "'", o.file, "' is not a mesh file (", io::meshExtensions(), ")");
    if (o.type == ObjectType::kHeightmap && !io::imageFormatFromPath(o.file))
      P.fail(fn->source(), "'", o.file, "' is not an image (", io::imageExtensions(), ")");
  }
  o.as = o.type == ObjectType::kLsystem ? "mesh" : "grid";
  if (auto n = t.get("as")) {
    o.as = P.string(*n, "as");
    const bool ok = o.type == ObjectType::kLsystem ? (o.as == "mesh" || o.as == "curves") : (o.as == "grid" || o.as == "mesh");
    if (!ok)
      P.fail(n->source(), "'as' must be ", o.type == ObjectType::kLsystem ? "\"mesh\" or \"curves\"" : "\"grid\" or \"mesh\"");
  }
  if (auto n = t.get("height_scale")) o.heightScale = P.number(*n, "height_scale", -1e30, 1e30);
  if (auto n = t.get("cell")) o.cell = P.number(*n, "cell", 1e-30, 1e30);
  if (o.type == ObjectType::kTerrain) {
    if (auto n = t.get("size")) o.size = P.integer(*n, "size", 2, 32769);
    if (auto n = t.get("method")) {
      o.method = P.string(*n, "method");
      if (!terrain::parseMethod(o.method)) P.fail(n->source(), "'method' must be \"diamond-square\" or \"square-square\"");
      o.method = std::string(terrain::methodName(*terrain::parseMethod(o.method)));
    }
    if (auto n = t.get("hurst")) o.hurst = P.number(*n, "hurst", 0, 1);
    if (auto n = t.get("amplitude")) {
      o.amplitude = P.number(*n, "amplitude", 0, 1e30);
      if (o.amplitude != 0 && o.amplitude < 1e-30) P.fail(n->source(), "'amplitude' must be 0 or in 1e-30 … 1e30");
    }
    if (auto n = t.get("seed")) o.seed = P.seed(*n, "seed");
  }
  if (o.type == ObjectType::kLsystem) {
    if (auto n = t.get("iterations")) o.iterations = int(P.integer(*n, "iterations", 0, 1000));
    if (auto n = t.get("seed")) o.seed = P.seed(*n, "seed"), o.seedSet = true;
    if (auto n = t.get("sides")) o.sides = int(P.integer(*n, "sides", 3, 256));
  }
  if (o.type == ObjectType::kSphere) {
    if (auto n = t.get("center")) o.center = P.vector<3>(*n, "center", -big, big);
    if (auto n = t.get("radius")) o.radius = P.number(*n, "radius", 1e-30, 1e30);
  }
  if (o.type == ObjectType::kPlane) {
    if (auto n = t.get("size")) o.extent = P.vector<2>(*n, "size", 1e-30, 1e30);
  }
  s.objects.push_back(std::move(o));
}

// toml++ 3.3 reaches __builtin_unreachable on some non-ASCII code points
// (found by fuzz_scene), so toml++ only ever sees ASCII: non-ASCII characters
// in basic strings become \u escapes, in comments '?'; elsewhere (TOML allows
// them nowhere else) and in literal strings they are refused with their
// position. `columns` maps each changed line's columns back to the original.
struct AsciiText {
  std::string text;
  std::map<int, std::vector<int>> columns;  // line → original column of each new column
};

AsciiText toAscii(std::string_view t, const std::string& path) {
  AsciiText out;
  out.text.reserve(t.size());
  int line = 1, col = 1;
  std::vector<int> map;  // for the current line
  bool changed = false;
  enum { kCode, kComment, kBasic, kLiteral, kMultiBasic, kMultiLiteral } state = kCode;
  auto emit = [&](std::string_view s, int origCol) {
    out.text += s;
    for (std::size_t k = 0; k < s.size(); ++k) map.push_back(origCol);
  };
  for (std::size_t i = 0; i < t.size();) {
    const unsigned char c = static_cast<unsigned char>(t[i]);
    const auto starts = [&](std::string_view s) { return t.substr(i, s.size()) == s; };
    if (c == '\n') {
      if (changed) out.columns[line] = map;
      map.clear(), changed = false;
      out.text += '\n';
      ++line, col = 1, ++i;
      if (state == kComment || state == kBasic || state == kLiteral) state = kCode;
      continue;
    }
    if (c >= 0x80) {
      // Decode one UTF-8 sequence.
      const int len = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC0 ? 2 : 0;
      std::uint32_t cp = len == 4 ? c & 7u : len == 3 ? c & 15u : c & 31u;
      bool ok = len > 0 && i + std::size_t(len) <= t.size();
      for (int k = 1; ok && k < len; ++k) {
        const unsigned char d = static_cast<unsigned char>(t[i + std::size_t(k)]);
        ok = (d & 0xC0) == 0x80;
        cp = (cp << 6) | (d & 63u);
      }
      ok = ok && cp <= 0x10FFFF && !(cp >= 0xD800 && cp <= 0xDFFF) &&
           cp >= (len == 2 ? 0x80u : len == 3 ? 0x800u : 0x10000u);
      if (!ok) throwInput(path, ":", line, ":", col, ": invalid UTF-8");
      if (state == kBasic || state == kMultiBasic) {
        char buf[16];
        std::snprintf(buf, sizeof buf, cp > 0xFFFF ? "\\U%08X" : "\\u%04X", unsigned(cp));
        emit(buf, col);
      } else if (state == kComment) {
        emit("?", col);
      } else if (state == kCode) {
        throwInput(path, ":", line, ":", col,
                   ": unexpected non-ASCII character (allowed only in strings and comments; quote the key)");
      } else {
        throwInput(path, ":", line, ":", col, ": non-ASCII characters are not supported in 'literal' strings: use a \"basic\" string");
      }
      changed = true;
      i += std::size_t(len), ++col;
      continue;
    }
    std::size_t take = 1;
    switch (state) {
      case kCode:
        if (c == '#') state = kComment;
        else if (starts("\"\"\"")) state = kMultiBasic, take = 3;
        else if (starts("'''")) state = kMultiLiteral, take = 3;
        else if (c == '"') state = kBasic;
        else if (c == '\'') state = kLiteral;
        break;
      case kComment: break;
      case kBasic:
      case kMultiBasic:
        if (c == '\\' && i + 1 < t.size() && static_cast<unsigned char>(t[i + 1]) >= 0x80)
          throwInput(path, ":", line, ":", col, ": invalid escape sequence in a string");
        if (c == '\\' && i + 1 < t.size() && t[i + 1] != '\n') take = 2;
        else if (state == kBasic && c == '"') state = kCode;
        else if (state == kMultiBasic && starts("\"\"\"")) state = kCode, take = 3;
        break;
      case kLiteral:
        if (c == '\'') state = kCode;
        break;
      case kMultiLiteral:
        if (starts("'''")) state = kCode, take = 3;
        break;
    }
    for (std::size_t k = 0; k < take && i < t.size() && t[i] != '\n'; ++k, ++i, ++col) emit(t.substr(i, 1), col);
  }
  if (changed) out.columns[line] = map;
  return out;
}

}  // namespace

SceneDesc parseScene(std::string_view text, const std::string& path) {
  SceneDesc s;
  s.path = path;
  s.dir = std::filesystem::path(path).parent_path().string();
  Parser P(path);
  const AsciiText ascii = toAscii(text, path);
  P.setColumns(&ascii.columns);
  toml::table root;
  try {
    root = toml::parse(ascii.text, path);
  } catch (const toml::parse_error& e) {
    throwInput(P.where(e.source()), ": ", e.description());
  }
  P.keys(root, {"render", "camera", "light", "material", "object", "objects", "environment"}, "the scene");
  if (auto n = root.get("render")) parseRender(P, P.table(*n, "render"), s);
  if (auto n = root.get("camera")) parseCamera(P, P.table(*n, "camera"), s);
  if (auto n = root.get("environment")) parseEnvironment(P, P.table(*n, "environment"), s);
  if (auto n = root.get("light")) {
    auto a = n->as_array();
    if (!a) P.fail(n->source(), "lights are an array of tables: write [[light]]");
    for (auto& l : *a) parseLight(P, P.table(l, "light"), s);
    s.defaultLight = false;
  }
  if (auto n = root.get("material")) {
    for (auto&& [k, v] : P.table(*n, "material")) parseMaterial(P, std::string(k.str()), P.table(v, k.str()), s);
  }
  if (auto n = root.get("object")) {
    for (auto&& [k, v] : P.table(*n, "object")) parseObject(P, std::string(k.str()), P.table(v, k.str()), s);
  }
  for (const ObjectDesc& o : s.objects) {
    if (o.material.empty()) continue;
    const bool found = std::any_of(s.materials.begin(), s.materials.end(),
                                   [&](const MaterialDesc& m) { return m.name == o.material; });
    if (!found) {
      std::vector<std::string_view> names;
      for (const MaterialDesc& m : s.materials) names.push_back(m.name);
      throwInput(o.where, ": object '", o.name, "' uses material '", o.material, "', which no [material.",
                 o.material, "] defines", didYouMean(o.material, names));
    }
  }
  if (auto n = root.get("objects")) {
    auto a = n->as_array();
    if (!a) P.fail(n->source(), "'objects' must be an array of object names");
    std::vector<std::string_view> names;
    for (const ObjectDesc& o : s.objects) names.push_back(o.name);
    for (auto& e : *a) {
      const std::string name = P.string(e, "objects");
      if (std::find(names.begin(), names.end(), name) == names.end())
        P.fail(e.source(), "'objects' names '", name, "', which no [object.", name, "] defines", didYouMean(name, names));
      if (std::find(s.rendered.begin(), s.rendered.end(), name) != s.rendered.end())
        P.fail(e.source(), "'objects' names '", name, "' twice");
      s.rendered.push_back(name);
    }
  } else {
    for (const ObjectDesc& o : s.objects) s.rendered.push_back(o.name);
  }
  return s;
}

SceneDesc loadScene(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throwInput(path, ": cannot open the scene file");
  std::ostringstream text;
  text << in.rdbuf();
  SceneDesc s = parseScene(text.str(), path);
  for (const ObjectDesc& o : s.objects) {
    if (o.path.empty()) continue;
    if (std::find(s.rendered.begin(), s.rendered.end(), o.name) == s.rendered.end()) continue;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(o.path, ec))
      throwInput(o.fileWhere, ": file '", o.file, "' not found", o.path != o.file ? cat(" (looked for ", o.path, ")") : "");
  }
  auto check = [](const TextureDesc& t) {
    std::error_code ec;
    if (!t.path.empty() && !std::filesystem::is_regular_file(t.path, ec))
      throwInput(t.where, ": file '", t.spec, "' not found", t.path != t.spec ? cat(" (looked for ", t.path, ")") : "");
  };
  for (const MaterialDesc& m : s.materials) {
    const bool used = std::any_of(s.objects.begin(), s.objects.end(), [&](const ObjectDesc& o) {
      return o.material == m.name && std::find(s.rendered.begin(), s.rendered.end(), o.name) != s.rendered.end();
    });
    if (!used) continue;
    check(m.texture);
    check(m.bump);
  }
  if (s.settings.environment.type == render::Environment::Type::kImage) check(s.environmentImage);
  return s;
}

void applyOverrides(SceneDesc& s, const Overrides& o) {
  if (o.spp) s.settings.spp = *o.spp;
  if (o.size) s.settings.width = o.size->first, s.settings.height = o.size->second;
  if (o.shading) s.settings.shading = *o.shading, s.settings.forceShading = true;
  if (o.noShadows) s.settings.shadows = false;
  if (o.noTextures) s.settings.textures = false;
  if (o.fast) s.quality = render::BuildQuality::kLow;
  render::validate(s.settings);
}

// ---------------------------------------------------------------------------
// Saving

namespace {

std::string num(double v) { return shortest(v); }
std::string arr(const dvec3& v) { return cat("[", num(v.x), ", ", num(v.y), ", ", num(v.z), "]"); }
std::string arr(const vec3& v) { return arr(dvec3(v)); }
std::string str(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\', out += c;
    else if (static_cast<unsigned char>(c) < 0x20) out += cat("\\u00", "0123456789abcdef"[(c >> 4) & 15], "0123456789abcdef"[c & 15]);
    else out += c;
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
  return seed > std::uint64_t(std::numeric_limits<std::int64_t>::max()) ? str(std::to_string(seed)) : std::to_string(seed);
}
const char* b(bool v) { return v ? "true" : "false"; }

}  // namespace

std::string saveScene(const SceneDesc& s, const render::Bounds* bounds) {
  std::ostringstream o;
  o << "# Resolved scene: every value explicit (written by proc render --save-scene).\n";
  o << "objects = [";
  for (std::size_t i = 0; i < s.rendered.size(); ++i) o << (i ? ", " : "") << str(s.rendered[i]);
  o << "]\n\n[render]\n";
  const render::Settings& st = s.settings;
  o << "size = [" << st.width << ", " << st.height << "]\nspp = " << st.spp << "\nshading = "
    << str(render::shadingName(st.shading)) << "\nforce_shading = " << b(st.forceShading)
    << "\nhighlight = " << str(render::highlightName(st.highlight)) << "\nshadows = " << b(st.shadows)
    << "\nquality = " << str(render::buildQualityName(s.quality)) << "\nambient = " << arr(st.globalAmbient)
    << "\nbackground = " << arr(st.background) << "\nterminator_fix = " << b(st.terminatorFix)
    << "\npackets = " << b(st.packets) << "\nmax_depth = " << st.maxDepth << "\nmin_weight = " << num(st.minWeight)
    << "\ntextures = " << b(st.textures) << "\n";
  {
    const render::Environment& e = st.environment;
    using T = render::Environment::Type;
    o << "\n[environment]\ntype = " << str(e.type == T::kBackground ? "background" : e.type == T::kSky ? "sky" : "image")
      << "\n";
    if (e.type == T::kImage) o << "file = " << str(s.environmentImage.spec) << "\n";
    o << "zenith = " << arr(e.zenith) << "\nhorizon = " << arr(e.horizon) << "\nground = " << arr(e.ground)
      << "\nsun_direction = " << arr(e.sunDirection) << "\nsun_color = " << arr(e.sunColor)
      << "\nsun_angle = " << num(e.sunAngle) << "\nintensity = " << num(e.intensity) << "\nrotate = " << num(e.rotate)
      << "\n";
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
    << "\nfov = " << num(c.fov) << "\nheight = " << num(c.height) << "\n";
  for (const render::Light& l : resolveLights(s)) {
    o << "\n[[light]]\ntype = " << str(render::lightTypeName(l.type)) << "\n";
    if (l.type == render::LightType::kDirectional || l.type == render::LightType::kSpot)
      o << "direction = " << arr(l.direction) << "\n";
    if (l.type != render::LightType::kDirectional)
      o << "position = " << arr(l.position) << "\nattenuation = [" << num(l.constant) << ", " << num(l.linear) << ", "
        << num(l.quadratic) << "]\n";
    if (l.type == render::LightType::kSpot) o << "cutoff = " << num(l.cutoff) << "\nexponent = " << num(l.exponent) << "\n";
    if (l.type == render::LightType::kSphere) o << "radius = " << num(l.radius) << "\n";
    if (l.type == render::LightType::kRect) o << "edge_u = " << arr(l.edgeU) << "\nedge_v = " << arr(l.edgeV) << "\n";
    if (l.type == render::LightType::kSphere || l.type == render::LightType::kRect) o << "samples = " << l.samples << "\n";
    o << "ambient = " << arr(l.ambient) << "\ndiffuse = " << arr(l.diffuse) << "\nspecular = " << arr(l.specular)
      << "\nshadows = " << b(l.shadows) << "\n";
  }
  for (const MaterialDesc& md : s.materials) {
    const render::Material& m = md.material;
    o << "\n[material." << key(md.name) << "]\nambient = " << arr(m.ambient) << "\ndiffuse = " << arr(m.diffuse)
      << "\nspecular = " << arr(m.specular) << "\nemission = " << arr(m.emission) << "\nshininess = "
      << num(m.shininess) << "\ntwo_sided = " << b(m.twoSided) << "\nshading = "
      << str(m.shading ? render::shadingName(*m.shading) : "default") << "\nvertex_colors = " << b(m.vertexColors)
      << "\nreflective = " << arr(m.reflective) << "\ntransmissive = " << arr(m.transmissive) << "\nior = " << num(m.ior)
      << "\n";
    if (!md.texture.empty()) o << "texture = " << str(md.texture.spec) << "\n";
    if (!md.bump.empty()) o << "bump = " << str(md.bump.spec) << "\n";
    o << "texture_filter = " << str(render::filterName(m.filter)) << "\ntexture_scale = [" << num(m.uvScale.x) << ", "
      << num(m.uvScale.y) << "]\ntexture_seed = " << seedValue(md.textureSeed) << "\nmapping = "
      << str(render::mappingName(m.mapping)) << "\nbump_scale = " << num(m.bumpScale) << "\n";
  }
  for (const ObjectDesc& ob : s.objects) {
    o << "\n[object." << key(ob.name) << "]\ntype = " << str(objectTypeName(ob.type)) << "\n";
    if (!ob.material.empty()) o << "material = " << str(ob.material) << "\n";
    o << "translate = " << arr(ob.translate) << "\nrotate = " << arr(ob.rotate) << "\nscale = " << arr(ob.scale) << "\n";
    switch (ob.type) {
      case ObjectType::kMesh: o << "file = " << str(ob.file) << "\n"; break;
      case ObjectType::kHeightmap:
        o << "file = " << str(ob.file) << "\nheight_scale = " << num(ob.heightScale) << "\ncell = " << num(ob.cell)
          << "\nas = " << str(ob.as) << "\n";
        break;
      case ObjectType::kTerrain:
        o << "size = " << ob.size << "\nmethod = " << str(ob.method) << "\nhurst = " << num(ob.hurst)
          << "\namplitude = " << num(ob.amplitude) << "\ncell = " << num(ob.cell) << "\nseed = " << seedValue(ob.seed)
          << "\nas = " << str(ob.as) << "\n";
        break;
      case ObjectType::kLsystem:
        o << "file = " << str(ob.file) << "\n";
        if (ob.iterations) o << "iterations = " << *ob.iterations << "\n";
        if (ob.seedSet) o << "seed = " << seedValue(ob.seed) << "\n";
        o << "sides = " << ob.sides << "\nas = " << str(ob.as) << "\n";
        break;
      case ObjectType::kSphere: o << "center = " << arr(ob.center) << "\nradius = " << num(ob.radius) << "\n"; break;
      case ObjectType::kPlane: o << "size = [" << num(ob.extent.x) << ", " << num(ob.extent.y) << "]\n"; break;
    }
  }
  return o.str();
}

SceneDesc sceneForFile(const std::string& path) {
  SceneDesc s;
  s.path = path;
  ObjectDesc o;
  o.name = "preview";
  o.where = path;
  o.file = o.path = path;
  o.fileWhere = path;
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".lsys") {
    o.type = ObjectType::kLsystem;
    o.as = "mesh";
  } else if (io::meshFormatFromPath(path)) {
    o.type = ObjectType::kMesh;
  } else if (io::imageFormatFromPath(path)) {
    o.type = ObjectType::kHeightmap;
    o.as = "grid";
    const io::Image img = io::readImage(path);
    const std::string cell = img.get("proc:cell_size");
    if (!cell.empty()) o.cell = std::stod(cell);
  } else {
    throwInput(path, ": cannot preview this file: expected a mesh (", io::meshExtensions(), "), a height map (",
               io::imageExtensions(), ") or a grammar (.lsys)");
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throwInput(path, ": file not found");
  s.objects.push_back(o);
  s.rendered.push_back(o.name);
  s.settings.width = 960;
  s.settings.height = 720;
  s.settings.background = vec3(0.30f, 0.36f, 0.45f);
  s.settings.globalAmbient = vec3(0.25f);
  s.settings.spp = 4;
  return s;
}

// ---------------------------------------------------------------------------
// Building

render::Camera resolveCamera(const SceneDesc& s, const render::Bounds& bounds) {
  if (!s.cameraAuto) return s.camera;
  render::Camera c = render::frameBounds(bounds, double(s.settings.width) / double(s.settings.height), s.camera.fov);
  c.up = s.camera.up;
  c.orthographic = s.camera.orthographic;
  if (c.orthographic) c.height = bounds.empty ? 2.0 : glm::length(bounds.hi - bounds.lo) * 1.05;
  return c;
}

std::vector<render::Light> resolveLights(const SceneDesc& s) {
  if (s.defaultLight) return {render::defaultSun()};
  return s.lights;
}

namespace {

render::Material fromMesh(const mesh::Material& m) {
  render::Material r;
  r.diffuse = m.diffuse;
  r.ambient = m.diffuse;
  r.specular = m.specular;
  r.shininess = std::clamp(m.shininess, 0.0f, 10000.0f);
  return r;
}

std::vector<render::Material> meshMaterials(const mesh::TriMesh& m) {
  std::vector<render::Material> out;
  for (const mesh::Material& mm : m.materials) out.push_back(fromMesh(mm));
  return out;
}

mesh::TriMesh planeMesh(dvec2 size) {
  mesh::TriMesh m;
  const float hx = float(size.x / 2), hz = float(size.y / 2);
  m.positions = {{-hx, 0, -hz}, {hx, 0, -hz}, {hx, 0, hz}, {-hx, 0, hz}};
  m.normals.assign(4, vec3(0, 1, 0));
  m.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  m.indices = {0, 2, 1, 0, 3, 2};
  return m;
}

}  // namespace

namespace {

// Loads or builds a texture (once per spec and use).
class TextureCache {
 public:
  std::shared_ptr<const render::Texture> get(const TextureDesc& d, std::uint64_t seed, bool height) {
    if (d.empty()) return nullptr;
    const std::string key = cat(d.spec, "|", seed, "|", height);
    auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    std::shared_ptr<const render::Texture> t;
    try {
      t = make(d, seed, height);
    } catch (const Error& e) {
      throw Error(e.kind(), cat(d.where, ": ", e.what()));
    }
    cache_[key] = t;
    return t;
  }

 private:
  static std::shared_ptr<const render::Texture> make(const TextureDesc& d, std::uint64_t seed, bool height) {
    if (d.spec == "checker") return render::checkerTexture(512, 8, 0.15f, 0.85f);
    if (auto preset = noise::parsePreset(d.spec)) {
      auto tex = std::make_shared<noise::Texture>(*preset, noise::presetFractal(*preset, seed));
      const noise::Ramp ramp = noise::presetRamp(*preset);
      // Evaluated in texture space: (u, v, 0).
      return std::make_shared<render::ProceduralTexture>([tex, ramp, height](const render::TexCoord& c) {
        const double t = tex->pattern(c.uv.x, c.uv.y, 0.0).value;
        return height ? vec3(float(t)) : ramp.at(t);
      });
    }
    io::Image img = io::readImage(d.path);
    const int c = img.channels >= 3 ? 3 : 1;
    std::vector<float> texels(std::size_t(img.width) * std::size_t(img.height) * std::size_t(c));
    const bool srgb = img.colorSpace == "sRGB" && !height;
    for (std::size_t i = 0; i < std::size_t(img.width * img.height); ++i)
      for (int k = 0; k < c; ++k) {
        const float v = img.pixels[i * std::size_t(img.channels) + std::size_t(k)];
        texels[i * std::size_t(c) + std::size_t(k)] = srgb ? srgbToLinear(v) : v;
      }
    return std::make_shared<render::ImageTexture>(img.width, img.height, c, std::move(texels));
  }
  std::map<std::string, std::shared_ptr<const render::Texture>> cache_;
};

}  // namespace

render::Settings resolveSettings(const SceneDesc& s) {
  render::Settings st = s.settings;
  if (st.environment.type == render::Environment::Type::kImage) {
    TextureCache cache;
    st.environment.image = cache.get(s.environmentImage, 0, false);
  }
  return st;
}

void buildScene(const SceneDesc& s, render::Scene& out, Stats* stats, ProgressSink* progress) {
  StageTimer timer(stats, "generate");
  TextureCache textures;
  // Textures are made only for the materials of rendered objects, and only
  // when the render uses textures at all.
  auto materialOf = [&](const ObjectDesc& o) -> std::optional<render::Material> {
    if (o.material.empty()) return std::nullopt;
    for (const MaterialDesc& m : s.materials)
      if (m.name == o.material) {
        render::Material r = m.material;
        if (s.settings.textures) {
          r.texture = textures.get(m.texture, m.textureSeed, false);
          r.bump = textures.get(m.bump, m.textureSeed, true);
        }
        return r;
      }
    return std::nullopt;
  };
  for (const std::string& name : s.rendered) {
    const ObjectDesc& o = *std::find_if(s.objects.begin(), s.objects.end(), [&](const ObjectDesc& d) { return d.name == name; });
    const render::dmat4 T = render::makeTransform(o.translate, o.rotate, o.scale);
    const std::optional<render::Material> mat = materialOf(o);
    auto addMesh = [&](mesh::TriMesh m) {
      std::vector<render::Material> mats;
      if (mat) {
        mats = {*mat};
        m.materialIds.clear();
      } else {
        mats = meshMaterials(m);
      }
      out.addMesh(std::move(m), T, std::move(mats));
    };
    auto addGrid = [&](Grid<float> g, double heightScale) {
      if (o.as == "mesh") {
        mesh::HeightfieldMeshOptions mo;
        mo.heightScale = heightScale;
        mo.uvs = false;
        addMesh(mesh::heightfieldToMesh(g, mo, stats));
      } else {
        out.addHeightfield(std::move(g), heightScale, T, mat.value_or(render::Material{}));
      }
    };
    try {
      switch (o.type) {
        case ObjectType::kMesh: addMesh(io::readMesh(o.path)); break;
        case ObjectType::kHeightmap: {
          io::Image img = io::readImage(o.path);
          Grid<float> g(img.width, img.height, o.cell);
          // Integer height maps written by `proc terrain` carry their world
          // range; map the stored 0 … 1 back onto it.
          double lo = 0.0, range = 1.0;
          const std::string hmin = img.get("proc:height_min"), hmax = img.get("proc:height_max");
          const bool integer = img.storedType == io::PixelType::kUInt8 || img.storedType == io::PixelType::kUInt16;
          if (integer && !hmin.empty() && !hmax.empty()) {
            lo = std::stod(hmin);
            range = std::stod(hmax) - lo;
          }
          for (std::int64_t i = 0; i < g.size(); ++i)
            g.data()[i] = float(lo + range * double(img.pixels[std::size_t(i) * std::size_t(img.channels)]));
          addGrid(std::move(g), o.heightScale);
          break;
        }
        case ObjectType::kTerrain: {
          terrain::TerrainParams p;
          p.method = *terrain::parseMethod(o.method);
          p.hurst = o.hurst;
          p.amplitude = o.amplitude;
          p.seed = o.seed;
          p.cellSpacing = o.cell;
          p.latticeLog2 = terrain::coveringLatticeLog2(o.size, false);
          terrain::Window w{0, 0, o.size, o.size};
          addGrid(terrain::generate(p, w, stats, progress), 1.0);
          break;
        }
        case ObjectType::kLsystem: {
          const lsystem::Grammar g = lsystem::loadGrammar(o.path);
          lsystem::DeriveOptions d;
          d.iterations = o.iterations;
          if (o.seedSet) d.seed = o.seed;
          const lsystem::Derivation der = lsystem::derive(g, d, stats, progress);
          const lsystem::TurtleSettings settings = lsystem::TurtleSettings::from(g);
          std::vector<std::string> warnings;
          lsystem::TurtleResult turtle =
              lsystem::drawDerivation(g, der.string, settings, d.seed.value_or(g.seed), d.maxModules, &warnings, stats);
          if (o.as == "curves") {
            std::vector<render::Material> mats;
            if (mat) {
              mats = {*mat};
              turtle.skeleton.materialIds.clear();
            } else {
              std::uint32_t top = 0;
              for (std::uint32_t id : turtle.skeleton.materialIds) top = std::max(top, id);
              for (std::uint32_t i = 0; i <= top; ++i) {
                render::Material m;
                const vec3 c = lsystem::paletteColor(settings, int(i));
                m.diffuse = m.ambient = vec3(srgbToLinear(c.x), srgbToLinear(c.y), srgbToLinear(c.z));
                mats.push_back(m);
              }
            }
            out.addCurves(std::move(turtle.skeleton), T, std::move(mats));
          } else {
            lsystem::PlantMeshOptions po;
            po.sides = o.sides;
            lsystem::PlantMesh plant = lsystem::plantMesh(turtle, settings, po, stats);
            addMesh(std::move(plant.mesh));
          }
          break;
        }
        case ObjectType::kSphere:
          out.addSpheres({glm::dvec4(o.center, o.radius)}, T, mat.value_or(render::Material{}));
          break;
        case ObjectType::kPlane: addMesh(planeMesh(o.extent)); break;
      }
    } catch (const Error& e) {
      throw Error(e.kind(), cat(o.where, ": object '", o.name, "': ", e.what()));
    }
    if (stats) stats->addCount(cat("objects.", objectTypeName(o.type)), 1);
  }
}

}  // namespace proc::scene
