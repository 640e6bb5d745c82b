// Scene files (TOML): parsing and validation with file:line:col errors and
// did-you-mean, path resolution, overrides from the command line.
#include "proc/scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include <toml++/toml.h>

#include "proc/core/enum_names.hpp"
#include "proc/core/error.hpp"
#include "proc/core/format.hpp"
#include "proc/core/input_file.hpp"
#include "proc/io/image.hpp"
#include "proc/io/mesh_io.hpp"
#include "proc/noise/texture.hpp"
#include "proc/render/texture.hpp"
#include "proc/scene/scatter.hpp"
#include "proc/terrain/diamond_square.hpp"
#include "toml_ascii.hpp"

namespace proc::scene {

using detail::AsciiText;
using detail::toAscii;

namespace {
constexpr auto kObjectTypeNames = enumNames<ObjectType>({{ObjectType::kMesh, "mesh"},
                                                         {ObjectType::kHeightmap, "heightmap"},
                                                         {ObjectType::kTerrain, "terrain"},
                                                         {ObjectType::kLsystem, "lsystem"},
                                                         {ObjectType::kSphere, "sphere"},
                                                         {ObjectType::kPlane, "plane"},
                                                         {ObjectType::kFractal, "fractal"},
                                                         {ObjectType::kInstance, "instance"},
                                                         {ObjectType::kScatter, "scatter"}});
constexpr std::string_view kTypeList =
    "mesh, heightmap, terrain, lsystem, sphere, plane, fractal, instance, scatter";
}  // namespace

std::string_view objectTypeName(ObjectType t) { return kObjectTypeNames.name(t); }

namespace {

std::optional<ObjectType> parseObjectType(std::string_view n) { return kObjectTypeNames.parse(n); }

class Parser {
 public:
  explicit Parser(std::string path) : path_(std::move(path)) {}

  std::string where(const toml::source_region& s) const {
    int column = int(s.begin.column);
    const std::string& file = s.path && !s.path->empty() ? *s.path : path_;
    const auto f = columns_.find(file);
    if (f != columns_.end()) {
      const auto it = f->second.find(int(s.begin.line));
      if (it != f->second.end() && column >= 1 && std::size_t(column) <= it->second.size())
        column = it->second[std::size_t(column) - 1];
    }
    return cat(file, ":", s.begin.line, ":", column);
  }
  /// Columns of a file's lines as written (the text was made ASCII for toml++).
  void setColumns(const std::string& file, std::map<int, std::vector<int>> columns) {
    columns_[file] = std::move(columns);
  }
  /// `name` relative to the folder of the file the node was read from.
  std::string resolve(const toml::node& n, const std::string& name) const {
    const std::string& file = n.source().path && !n.source().path->empty() ? *n.source().path : path_;
    const std::string dir = std::filesystem::path(file).parent_path().string();
    return (std::filesystem::path(name).is_absolute() || dir.empty())
               ? name
               : (std::filesystem::path(dir) / name).lexically_normal().string();
  }
  template <class... A>
  [[noreturn]] void fail(const toml::source_region& s, const A&... a) const {
    throwInput(where(s), ": ", a...);
  }

  void keys(const toml::table& t, const std::vector<std::string_view>& allowed,
            std::string_view section) const {
    for (auto&& [k, v] : t) {
      (void)v;
      if (std::find(allowed.begin(), allowed.end(), k.str()) == allowed.end())
        fail(k.source(), "unknown key '", k.str(), "' in ", section, didYouMean(k.str(), allowed));
    }
  }

  double number(const toml::node& n, std::string_view key, double lo, double hi) const {
    double v;
    if (auto i = n.as_integer())
      v = double(i->get());
    else if (auto f = n.as_floating_point())
      v = f->get();
    else
      fail(n.source(), "'", key, "' must be a number");
    if (!std::isfinite(v) || v < lo || v > hi)
      fail(n.source(), "'", key, "' = ", shortest(v), " is out of range (", shortest(lo), " … ", shortest(hi),
           ")");
    return v;
  }
  std::int64_t integer(const toml::node& n, std::string_view key, std::int64_t lo, std::int64_t hi) const {
    auto i = n.as_integer();
    if (!i) fail(n.source(), "'", key, "' must be an integer");
    if (i->get() < lo || i->get() > hi)
      fail(n.source(), "'", key, "' = ", i->get(), " is out of range (", lo, " … ", hi, ")");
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
      if (t.empty() || t.size() > 20 ||
          !std::all_of(t.begin(), t.end(), [](char c) { return c >= '0' && c <= '9'; }))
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
  std::map<std::string, std::map<int, std::vector<int>>> columns_;
};

void parseRender(const Parser& P, const toml::table& t, SceneDesc& s) {
  P.keys(t,
         {"size", "spp", "shading", "force_shading", "highlight", "shadows", "quality", "ambient",
          "background", "terminator_fix", "packets", "max_depth", "min_weight", "textures"},
         "[render]");
  render::Settings& st = s.settings;
  if (auto n = t.get("size")) {
    if (auto str = n->as_string()) {
      const std::string& v = str->get();
      int w = 0, h = 0;
      char x = 0, extra = 0;
      std::istringstream in(v);
      if (!(in >> w >> x >> h) || x != 'x' || (in >> extra))
        P.fail(n->source(), "'size' must be \"WIDTHxHEIGHT\" or [W, H]");
      st.width = w, st.height = h;
    } else {
      const auto v = P.vector<2>(*n, "size", 1, 65536);
      if (v.x != std::floor(v.x) || v.y != std::floor(v.y))
        P.fail(n->source(), "'size' must be whole pixels");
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

const std::vector<std::string_view> kPresets = {"marble",  "wood",       "clouds", "granite",
                                                "checker", "mandelbrot", "julia"};

TextureDesc parseTexture(const Parser& P, const toml::node& n, std::string_view key, const SceneDesc& s) {
  TextureDesc d;
  d.spec = P.string(n, key);
  d.where = P.where(n.source());
  if (d.spec.empty()) P.fail(n.source(), "'", key, "' is empty");
  if (std::find(kPresets.begin(), kPresets.end(), d.spec) != kPresets.end()) return d;
  if (d.spec.rfind("julia:", 0) == 0) {
    // "julia:RE,IM": the Julia set of that constant.
    double re = 0, im = 0;
    char comma = 0, extra = 0;
    std::istringstream in(d.spec.substr(6));
    if (!(in >> re >> comma >> im) || comma != ',' || (in >> extra) || !std::isfinite(re) ||
        !std::isfinite(im) || std::abs(re) > 4 || std::abs(im) > 4)
      P.fail(n.source(), "'", key, "' = \"", d.spec,
             "\": a Julia texture is \"julia:RE,IM\" with |RE|, |IM| ≤ 4");
    return d;
  }
  if (!io::imageFormatFromPath(d.spec))
    P.fail(n.source(), "'", key, "' = \"", d.spec,
           "\" is neither a procedural texture (marble, wood, clouds, granite, checker, mandelbrot, julia, "
           "julia:RE,IM)",
           didYouMean(d.spec, kPresets), " nor an image (", io::imageExtensions(), ")");
  d.path = P.resolve(n, d.spec);
  (void)s;
  return d;
}

void parseEnvironment(const Parser& P, const toml::table& t, SceneDesc& s) {
  P.keys(t,
         {"type", "file", "zenith", "horizon", "ground", "sun_direction", "sun_color", "sun_angle",
          "intensity", "rotate"},
         "[environment]");
  render::Environment& e = s.settings.environment;
  e.type = render::Environment::Type::kSky;
  if (auto n = t.get("type")) {
    const std::string v = P.string(*n, "type");
    if (v == "background")
      e.type = render::Environment::Type::kBackground;
    else if (v == "sky")
      e.type = render::Environment::Type::kSky;
    else if (v == "image")
      e.type = render::Environment::Type::kImage;
    else
      P.fail(n->source(), "environment 'type' must be \"background\", \"sky\" or \"image\"");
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
  P.keys(t,
         {"auto", "type", "position", "look_at", "up", "fov", "height", "aperture", "focus_distance", "far"},
         "[camera]");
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
  if (auto n = t.get("aperture")) c.aperture = P.number(*n, "aperture", 0, 1e9);
  if (auto n = t.get("far")) c.far = P.number(*n, "far", 0, 1e300);
  if (auto n = t.get("focus_distance")) {
    c.focusDistance = P.number(*n, "focus_distance", 1e-30, 1e30);
    if (!t.get("aperture")) P.fail(n->source(), "'focus_distance' needs an 'aperture' (0 = pinhole)");
  }
  s.cameraAuto = !t.get("position") && !t.get("look_at");
  if (auto n = t.get("auto")) s.cameraAuto = P.boolean(*n, "auto");
  if (!s.cameraAuto) P.rethrowAt(t.source(), [&] { render::validate(c); });
}

void parseLight(const Parser& P, const toml::table& t, SceneDesc& s) {
  P.keys(t,
         {"type", "direction", "position", "ambient", "diffuse", "specular", "attenuation", "cutoff",
          "exponent", "shadows", "radius", "edge_u", "edge_v", "samples"},
         "[[light]]");
  render::Light l;
  if (auto n = t.get("type")) {
    auto ty = render::parseLightType(P.string(*n, "type"));
    if (!ty)
      P.fail(n->source(),
             "light 'type' must be \"directional\", \"point\", \"spot\", \"sphere\" or \"rect\"");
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
    if (a.x + a.y + a.z <= 0)
      P.fail(n->source(), "'attenuation' [constant, linear, quadratic] must not be all zero");
    l.constant = a.x, l.linear = a.y, l.quadratic = a.z;
  }
  if (auto n = t.get("cutoff")) {
    l.cutoff = P.number(*n, "cutoff", 0, 180);
    if (l.cutoff > 90 && l.cutoff != 180)
      P.fail(n->source(), "'cutoff' must be in 0 … 90 degrees, or 180 (no cone)");
  }
  if (auto n = t.get("exponent")) l.exponent = P.number(*n, "exponent", 0, 128);
  if (auto n = t.get("shadows")) l.shadows = P.boolean(*n, "shadows");
  const bool area = l.type == render::LightType::kSphere || l.type == render::LightType::kRect;
  for (const char* key : {"radius", "edge_u", "edge_v", "samples"})
    if (auto n = t.get(key); n && !area)
      P.fail(n->source(), "'", key, "' is for area lights (type sphere or rect)");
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
  P.keys(t, {"ambient",        "diffuse",       "specular",     "emission",     "shininess", "two_sided",
             "shading",        "vertex_colors", "reflective",   "transmissive", "ior",       "texture",
             "texture_filter", "texture_scale", "texture_seed", "mapping",      "bump",      "bump_scale",
             "layers",         "alpha",         "blend"},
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
    if (!f)
      P.fail(n->source(), "'texture_filter' must be nearest, bilinear, bicubic, trilinear or anisotropic");
    m.filter = *f;
  }
  if (auto n = t.get("texture_scale")) {
    if (n->is_array())
      m.uvScale = vec2(P.vector<2>(*n, "texture_scale", -1e30, 1e30));
    else
      m.uvScale = vec2(float(P.number(*n, "texture_scale", -1e30, 1e30)));
  }
  if (auto n = t.get("texture_seed")) md.textureSeed = P.seed(*n, "texture_seed");
  if (auto n = t.get("mapping")) {
    auto mp = render::parseMapping(P.string(*n, "mapping"));
    if (!mp) P.fail(n->source(), "'mapping' must be uv, planar, spherical or cylindrical");
    m.mapping = *mp;
  }
  if (auto n = t.get("bump_scale")) m.bumpScale = float(P.number(*n, "bump_scale", -1e30, 1e30));
  if (auto n = t.get("layers")) {
    const toml::array* a = n->as_array();
    if (!a)
      P.fail(n->source(), "'layers' must be an array of tables: [{ texture = \"x.png\", mode = \"decal\" }]");
    if (a->size() > 16) P.fail(n->source(), "at most 16 texture layers (got ", a->size(), ")");
    for (const toml::node& e : *a) {
      const toml::table& lt = P.table(e, "layers");
      P.keys(lt, {"texture", "mode", "color", "scale"}, "a texture layer");
      LayerDesc l;
      const toml::node* tn = lt.get("texture");
      if (!tn) P.fail(e.source(), "a texture layer needs a 'texture'");
      l.texture = parseTexture(P, *tn, "texture", s);
      if (auto mn = lt.get("mode")) {
        const std::string v = P.string(*mn, "mode");
        const auto c = render::parseCombine(v);
        if (!c)
          P.fail(mn->source(), "'mode' must be replace, modulate, decal, blend or add",
                 didYouMean(v, {"replace", "modulate", "decal", "blend", "add"}));
        l.mode = *c;
      }
      if (auto cn = lt.get("color")) l.color = P.color(*cn, "color");
      if (auto sn = lt.get("scale")) {
        if (sn->is_array())
          l.scale = vec2(P.vector<2>(*sn, "scale", -1e30, 1e30));
        else
          l.scale = vec2(float(P.number(*sn, "scale", -1e30, 1e30)));
      }
      md.layers.push_back(std::move(l));
    }
  }
  if (auto n = t.get("alpha")) m.alpha = float(P.number(*n, "alpha", 0, 1));
  if (auto n = t.get("blend")) {
    const toml::array* a = n->as_array();
    if (!a || a->size() != 2)
      P.fail(n->source(),
             "'blend' must be [source factor, destination factor], e.g. [\"src_alpha\", "
             "\"one_minus_src_alpha\"]");
    render::BlendFactor f[2];
    for (std::size_t i = 0; i < 2; ++i) {
      const std::string v = P.string(*a->get(i), "blend");
      const auto b = render::parseBlendFactor(v);
      if (!b)
        P.fail(a->get(i)->source(), "unknown blend factor '", v, "'",
               didYouMean(
                   v, {"zero", "one", "src_color", "one_minus_src_color", "dst_color", "one_minus_dst_color",
                       "src_alpha", "one_minus_src_alpha", "dst_alpha", "one_minus_dst_alpha"}),
               " (zero, one, src_color, one_minus_src_color, dst_color, one_minus_dst_color, src_alpha, "
               "one_minus_src_alpha, dst_alpha, one_minus_dst_alpha)");
      f[i] = *b;
    }
    m.blend = true;
    m.blendSrc = f[0], m.blendDst = f[1];
    if (m.transmissive != vec3(0.0f))
      P.fail(n->source(), "a material blends (glBlendFunc) or refracts (transmissive), not both");
  }
  s.materials.push_back(std::move(md));
}

const std::vector<std::string_view> kFractalKinds = {"menger", "sierpinski-tetrahedron", "snowflake", "ifs"};

void parseFractal(const Parser& P, const toml::table& t, const std::string& section, ObjectDesc& o) {
  const toml::node* kn = t.get("kind");
  if (!kn)
    P.fail(t.source(), section, " (type fractal) needs a 'kind' (menger, sierpinski-tetrahedron, snowflake)");
  o.kind = P.string(*kn, "kind");
  if (std::find(kFractalKinds.begin(), kFractalKinds.end(), o.kind) == kFractalKinds.end())
    P.fail(kn->source(), "unknown fractal kind '", o.kind, "'", didYouMean(o.kind, kFractalKinds),
           " (menger, sierpinski-tetrahedron, snowflake, ifs)");
  // Faces grow as 20^L (Menger), 4^L (tetrahedron), 4^L (the snowflake's
  // outline, triangulated by ear clipping in quadratic time).
  const int maxLevel = o.kind == "menger" ? 6 : o.kind == "snowflake" ? 6 : 10;
  if (auto n = t.get("level")) o.level = int(P.integer(*n, "level", 0, maxLevel));
  if (auto n = t.get("height")) {
    if (o.kind != "snowflake") P.fail(n->source(), "'height' is for kind = \"snowflake\" (its extrusion)");
    o.height = P.number(*n, "height", 1e-30, 1e30);
  }
  for (const char* key : {"file", "points", "radius", "seed"})
    if (auto n = t.get(key); n && o.kind != "ifs") P.fail(n->source(), "'", key, "' is for kind = \"ifs\"");
  if (o.kind == "ifs") {
    if (t.get("level")) P.fail(t.get("level")->source(), "'level' is not for kind = \"ifs\" (give 'points')");
    const toml::node* fn = t.get("file");
    if (!fn) P.fail(t.source(), section, " (kind ifs) needs a 'file' (an .ifs)");
    o.file = P.string(*fn, "file");
    if (o.file.empty()) P.fail(fn->source(), "'file' is empty");
    o.fileWhere = P.where(fn->source());
    o.path = P.resolve(*fn, o.file);
    if (auto n = t.get("points")) o.points = P.integer(*n, "points", 1, 10000000);
    if (auto n = t.get("radius")) o.pointRadius = P.number(*n, "radius", 1e-30, 1e30);
    if (auto n = t.get("seed")) o.seed = P.seed(*n, "seed");
  }
}

const std::vector<std::string_view> kDisplacements = {"marble", "wood", "clouds", "granite"};

void parseDisplacement(const Parser& P, const toml::table& t, ObjectDesc& o) {
  if (auto n = t.get("displace")) {
    o.displace = P.string(*n, "displace");
    if (std::find(kDisplacements.begin(), kDisplacements.end(), o.displace) == kDisplacements.end())
      P.fail(n->source(), "'displace' must be a noise preset (marble, wood, clouds, granite)",
             didYouMean(o.displace, kDisplacements));
  }
  for (const char* key : {"displace_scale", "displace_frequency", "resolution", "seed"})
    if (auto n = t.get(key); n && o.displace.empty()) P.fail(n->source(), "'", key, "' needs 'displace'");
  if (auto n = t.get("displace_scale")) o.displaceScale = P.number(*n, "displace_scale", -1e30, 1e30);
  if (auto n = t.get("displace_frequency"))
    o.displaceFrequency = P.number(*n, "displace_frequency", 1e-30, 1e30);
  if (o.type == ObjectType::kSphere) o.resolution = 129;
  if (auto n = t.get("resolution")) o.resolution = P.integer(*n, "resolution", 3, 16385);
  if (auto n = t.get("seed")) o.seed = P.seed(*n, "seed");
}

void parsePlacing(const Parser& P, const toml::table& t, const std::string& section, ObjectDesc& o,
                  const SceneDesc& s) {
  const bool scatter = o.type == ObjectType::kScatter;
  const toml::node* sn = t.get("source");
  if (!sn) P.fail(t.source(), section, " needs a 'source' (the object it places)");
  if (auto a = sn->as_array(); a && scatter) {
    if (a->empty()) P.fail(sn->source(), "'source' lists no objects");
    for (auto& e : *a) o.sources.push_back(P.string(e, "source"));
  } else {
    o.sources.push_back(P.string(*sn, scatter ? "source (a name or an array of names)" : "source"));
  }
  o.fileWhere = P.where(sn->source());
  if (!scatter) {
    if (auto n = t.get("tint")) o.tint = P.color(*n, "tint");
    return;
  }
  const toml::node* on = t.get("on");
  if (!on) P.fail(t.source(), section, " needs 'on' (the surface object to scatter on)");
  o.on = P.string(*on, "on");
  o.onWhere = P.where(on->source());
  const toml::node* cn = t.get("count");
  const toml::node* dn = t.get("density");
  if (cn && dn) P.fail(dn->source(), "give 'count' or 'density', not both");
  if (!cn && !dn) P.fail(t.source(), section, " needs a 'count' or a 'density' (per square unit)");
  if (cn) o.count = P.integer(*cn, "count", 1, std::int64_t(1) << 30);
  if (dn) o.density = P.number(*dn, "density", 1e-300, 1e300);
  if (auto n = t.get("seed")) o.seed = P.seed(*n, "seed"), o.seedSet = true;
  if (auto n = t.get("min_distance")) o.minDistance = P.number(*n, "min_distance", 0, 1e30);
  if (dn && o.density > maxScatterDensity(o.minDistance))
    P.fail(dn->source(), "'density' = ", shortest(o.density), " is more than min_distance ",
           shortest(o.minDistance), " allows (at most ", shortest(maxScatterDensity(o.minDistance)),
           " per square unit)");
  if (auto n = t.get("slope_max")) o.slopeMax = P.number(*n, "slope_max", 0, 90);
  if (auto n = t.get("height_range")) {
    o.heightRange = P.vector<2>(*n, "height_range", -1e300, 1e300);
    if (o.heightRange.x > o.heightRange.y)
      P.fail(n->source(), "'height_range' must be [lo, hi] with lo ≤ hi");
  }
  if (auto n = t.get("scale_range")) {
    o.scaleRange = P.vector<2>(*n, "scale_range", 1e-30, 1e30);
    if (o.scaleRange.x > o.scaleRange.y) P.fail(n->source(), "'scale_range' must be [lo, hi] with lo ≤ hi");
  }
  if (auto n = t.get("align")) {
    o.align = P.string(*n, "align");
    if (o.align != "up" && o.align != "normal")
      P.fail(n->source(), "'align' must be \"up\" or \"normal\"", didYouMean(o.align, {"up", "normal"}));
  }
  if (auto n = t.get("variants")) o.variants = int(P.integer(*n, "variants", 1, 256));
  if (auto n = t.get("density_map")) o.densityMap = parseTexture(P, *n, "density_map", s);
  if (auto n = t.get("density_scale")) {
    if (!t.get("density_map")) P.fail(n->source(), "'density_scale' needs a 'density_map'");
    o.densityScale = P.number(*n, "density_scale", 1e-30, 1e30);
  }
}

void parseObject(const Parser& P, const std::string& name, const toml::table& t, SceneDesc& s) {
  ObjectDesc o;
  o.name = name;
  o.where = P.where(t.source());
  const std::string section = cat("[object.", name, "]");
  const toml::node* tn = t.get("type");
  if (!tn) P.fail(t.source(), section, " needs a 'type' (", kTypeList, ")");
  const std::string type = P.string(*tn, "type");
  auto ty = parseObjectType(type);
  if (!ty) {
    std::vector<std::string_view> names;
    for (int i = 0; i <= int(ObjectType::kScatter); ++i) names.push_back(objectTypeName(ObjectType(i)));
    P.fail(tn->source(), "unknown object type '", type, "'", didYouMean(type, names), " (", kTypeList, ")");
  }
  o.type = *ty;
  std::vector<std::string_view> allowed = {"type", "material", "translate", "rotate", "scale"};
  switch (o.type) {
    case ObjectType::kMesh: allowed.insert(allowed.end(), {"file"}); break;
    case ObjectType::kHeightmap: allowed.insert(allowed.end(), {"file", "height_scale", "cell", "as"}); break;
    case ObjectType::kTerrain:
      allowed.insert(allowed.end(), {"size", "method", "hurst", "amplitude", "cell", "seed", "as"});
      break;
    case ObjectType::kLsystem:
      allowed.insert(allowed.end(), {"file", "iterations", "seed", "sides", "as"});
      break;
    case ObjectType::kSphere:
      allowed.insert(allowed.end(), {"center", "radius", "displace", "displace_scale", "displace_frequency",
                                     "resolution", "seed"});
      break;
    case ObjectType::kPlane:
      allowed.insert(allowed.end(),
                     {"size", "displace", "displace_scale", "displace_frequency", "resolution", "seed"});
      break;
    case ObjectType::kFractal:
      allowed.insert(allowed.end(), {"kind", "level", "height", "file", "points", "radius", "seed"});
      break;
    case ObjectType::kInstance:
      // The source's materials, tinted: no material of its own.
      allowed = {"type", "source", "tint", "translate", "rotate", "scale"};
      break;
    case ObjectType::kScatter:
      // Placements come from the surface: no transform of its own.
      allowed = {"type",  "source",       "on",          "count",        "density",
                 "seed",  "min_distance", "slope_max",   "height_range", "scale_range",
                 "align", "variants",     "density_map", "density_scale"};
      break;
  }
  P.keys(t, allowed, cat(section, " (type ", type, ")"));
  const double big = 1e300;
  if (auto n = t.get("material")) o.material = P.string(*n, "material");
  if (auto n = t.get("translate")) o.translate = P.vector<3>(*n, "translate", -big, big);
  if (auto n = t.get("rotate")) o.rotate = P.vector<3>(*n, "rotate", -1e6, 1e6);
  if (auto n = t.get("scale")) {
    if (n->is_array())
      o.scale = P.vector<3>(*n, "scale", -1e30, 1e30);
    else
      o.scale = dvec3(P.number(*n, "scale", -1e30, 1e30));
    if (o.scale.x == 0 || o.scale.y == 0 || o.scale.z == 0) P.fail(n->source(), "'scale' must not be zero");
  }
  const bool needsFile =
      o.type == ObjectType::kMesh || o.type == ObjectType::kHeightmap || o.type == ObjectType::kLsystem;
  if (needsFile) {
    const toml::node* fn = t.get("file");
    if (!fn) P.fail(t.source(), section, " (type ", type, ") needs a 'file'");
    o.file = P.string(*fn, "file");
    if (o.file.empty()) P.fail(fn->source(), "'file' is empty");
    o.fileWhere = P.where(fn->source());
    o.path = P.resolve(*fn, o.file);
    if (o.type == ObjectType::kMesh && !io::meshFormatFromPath(o.file))
      P.fail(fn->source(), "'", o.file, "' is not a mesh file (", io::meshExtensions(), ")");
    if (o.type == ObjectType::kHeightmap && !io::imageFormatFromPath(o.file))
      P.fail(fn->source(), "'", o.file, "' is not an image (", io::imageExtensions(), ")");
  }
  o.as = o.type == ObjectType::kLsystem ? "mesh" : "grid";
  if (auto n = t.get("as")) {
    o.as = P.string(*n, "as");
    const bool ok = o.type == ObjectType::kLsystem ? (o.as == "mesh" || o.as == "curves")
                                                   : (o.as == "grid" || o.as == "mesh");
    if (!ok)
      P.fail(n->source(), "'as' must be ",
             o.type == ObjectType::kLsystem ? "\"mesh\" or \"curves\"" : "\"grid\" or \"mesh\"");
  }
  if (auto n = t.get("height_scale")) o.heightScale = P.number(*n, "height_scale", -1e30, 1e30);
  if (auto n = t.get("cell")) o.cell = P.number(*n, "cell", 1e-30, 1e30);
  if (o.type == ObjectType::kTerrain) {
    if (auto n = t.get("size")) o.size = P.integer(*n, "size", 2, 32769);
    if (auto n = t.get("method")) {
      o.method = P.string(*n, "method");
      if (!terrain::parseMethod(o.method))
        P.fail(n->source(), "'method' must be \"diamond-square\" or \"square-square\"");
      o.method = std::string(terrain::methodName(*terrain::parseMethod(o.method)));
    }
    if (auto n = t.get("hurst")) o.hurst = P.number(*n, "hurst", 0, 1);
    if (auto n = t.get("amplitude")) {
      o.amplitude = P.number(*n, "amplitude", 0, 1e30);
      if (o.amplitude != 0 && o.amplitude < 1e-30)
        P.fail(n->source(), "'amplitude' must be 0 or in 1e-30 … 1e30");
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
  if (o.type == ObjectType::kFractal) parseFractal(P, t, section, o);
  if (o.type == ObjectType::kPlane || o.type == ObjectType::kSphere) parseDisplacement(P, t, o);
  if (o.type == ObjectType::kInstance || o.type == ObjectType::kScatter) parsePlacing(P, t, section, o, s);
  s.objects.push_back(std::move(o));
}

}  // namespace

namespace {

constexpr int kMaxIncludeDepth = 16;
constexpr std::size_t kMaxIncludes = 1024;

// Merges `src` over `dst`: objects and materials by name (a later
// definition replaces an earlier one whole), [render], [camera] and
// [environment] key by key, lights appended, anything else replaced. Nodes
// are moved, so they keep where they were read (messages point into the
// included file).
void mergeOver(toml::table& dst, toml::table&& src) {
  for (auto&& [k, v] : src) {
    const std::string_view name = k.str();
    toml::node* d = dst.get(name);
    const bool byName = name == "object" || name == "material";
    const bool byKey = name == "render" || name == "camera" || name == "environment";
    if (d && (byName || byKey) && d->is_table() && v.is_table()) {
      for (auto&& [k2, v2] : *v.as_table()) d->as_table()->insert_or_assign(toml::key(k2), std::move(v2));
    } else if (d && name == "light" && d->is_array() && v.is_array()) {
      for (auto& e : *v.as_array()) d->as_array()->push_back(std::move(e));
    } else {
      dst.insert_or_assign(toml::key(k), std::move(v));
    }
  }
}

// The file's table with its includes merged under it. `chain`: the files
// being read, outermost first (a cycle names them).
toml::table readMerged(Parser& P, std::string_view text, const std::string& path,
                       std::vector<std::string>& chain, std::vector<std::string>& included) {
  const AsciiText ascii = toAscii(text, path);
  P.setColumns(path, ascii.columns);
  toml::table root;
  try {
    root = toml::parse(ascii.text, path);
  } catch (const toml::parse_error& e) {
    throwInput(P.where(e.source()), ": ", e.description());
  }
  const toml::node* inc = root.get("include");
  if (!inc) return root;
  const toml::array* list = inc->as_array();
  if (!list) P.fail(inc->source(), "'include' must be an array of file names: include = [\"other.toml\"]");
  toml::table merged;
  for (const toml::node& e : *list) {
    const std::string name = P.string(e, "include");
    if (name.empty()) P.fail(e.source(), "'include' names an empty file name");
    const std::string file = P.resolve(e, name);
    std::error_code ec;
    const std::string canon = std::filesystem::weakly_canonical(file, ec).string();
    std::vector<std::string> canonChain;
    for (const std::string& c : chain)
      canonChain.push_back(std::filesystem::weakly_canonical(c, ec).string());
    if (std::find(canonChain.begin(), canonChain.end(), canon) != canonChain.end()) {
      std::string cycle;
      for (const std::string& c : chain) cycle += c + " → ";
      P.fail(e.source(), "include cycle: ", cycle, file);
    }
    if (int(chain.size()) >= kMaxIncludeDepth)
      P.fail(e.source(), "includes nest deeper than ", kMaxIncludeDepth, " files");
    // A file may be included from several places (a library of materials),
    // but not so often that reading them grows exponentially.
    if (included.size() >= kMaxIncludes)
      P.fail(e.source(), "more than ", kMaxIncludes,
             " includes in all (files including each other repeatedly?)");
    std::string inner;
    P.rethrowAt(e.source(), [&] {
      const std::string problem = inputProblem(file);
      if (!problem.empty())
        throwInput("included file '", name, "': ", problem,
                   file != name ? cat(" (looked for ", file, ")") : "");
    });
    inner = readInputFile(file);
    included.push_back(file);
    chain.push_back(file);
    mergeOver(merged, readMerged(P, inner, file, chain, included));
    chain.pop_back();
  }
  root.erase("include");
  mergeOver(merged, std::move(root));
  return merged;
}

}  // namespace

SceneDesc parseScene(std::string_view text, const std::string& path) {
  SceneDesc s;
  s.path = path;
  s.dir = std::filesystem::path(path).parent_path().string();
  Parser P(path);
  std::vector<std::string> chain = {path};
  toml::table root = readMerged(P, text, path, chain, s.included);
  P.keys(root, {"render", "camera", "light", "material", "object", "objects", "environment", "include"},
         "the scene");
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
    for (auto&& [k, v] : P.table(*n, "material"))
      parseMaterial(P, std::string(k.str()), P.table(v, k.str()), s);
  }
  if (auto n = root.get("object")) {
    for (auto&& [k, v] : P.table(*n, "object")) parseObject(P, std::string(k.str()), P.table(v, k.str()), s);
  }
  // Names checked through hash sets: linear in the number of objects.
  std::unordered_set<std::string_view> materialNames, objectNames;
  for (const MaterialDesc& m : s.materials) materialNames.insert(m.name);
  for (const ObjectDesc& o : s.objects) objectNames.insert(o.name);
  for (const ObjectDesc& o : s.objects) {
    if (o.material.empty()) continue;
    if (!materialNames.count(o.material)) {
      std::vector<std::string_view> names;
      for (const MaterialDesc& m : s.materials) names.push_back(m.name);
      throwInput(o.where, ": object '", o.name, "' uses material '", o.material, "', which no [material.",
                 o.material, "] defines", didYouMean(o.material, names));
    }
  }
  // Instances and scatters name their sources and surfaces.
  std::unordered_map<std::string_view, const ObjectDesc*> byName;
  for (const ObjectDesc& o : s.objects) byName.emplace(o.name, &o);
  std::unordered_set<std::string_view> sources;
  auto placing = [](ObjectType t) { return t == ObjectType::kInstance || t == ObjectType::kScatter; };
  auto refer = [&](const ObjectDesc& o, const std::string& name, const char* what,
                   const std::string& where) -> const ObjectDesc& {
    const auto it = byName.find(name);
    if (it == byName.end()) {
      std::vector<std::string_view> names;
      for (const ObjectDesc& x : s.objects) names.push_back(x.name);
      throwInput(where, ": object '", o.name, "' ", what, " '", name, "', which no [object.", name,
                 "] defines", didYouMean(name, names));
    }
    if (it->second == &o) throwInput(where, ": object '", o.name, "' ", what, " itself");
    if (placing(it->second->type))
      throwInput(where, ": object '", o.name, "' ", what, " '", name, "', a ",
                 objectTypeName(it->second->type), ": place the object it places instead");
    return *it->second;
  };
  for (const ObjectDesc& o : s.objects) {
    if (!placing(o.type)) continue;
    for (const std::string& src : o.sources) {
      const ObjectDesc& so = refer(o, src, "places", o.fileWhere);
      sources.insert(so.name);
      if (o.variants > 1 && so.type != ObjectType::kLsystem)
        throwInput(o.fileWhere, ": 'variants' = ", o.variants, " needs L-system sources ('", src, "' is a ",
                   objectTypeName(so.type), ", the same every time)");
    }
    if (o.type == ObjectType::kScatter) {
      const ObjectDesc& surf = refer(o, o.on, "scatters on", o.onWhere);
      const bool points = (surf.type == ObjectType::kSphere && surf.displace.empty()) ||
                          (surf.type == ObjectType::kLsystem && surf.as == "curves") ||
                          (surf.type == ObjectType::kFractal && surf.kind == "ifs");
      if (points)
        throwInput(o.onWhere, ": object '", o.name, "' scatters on '", o.on, "', a ",
                   surf.type == ObjectType::kSphere    ? "sphere"
                   : surf.type == ObjectType::kFractal ? "point set"
                                                       : "curve set",
                   ": scatter surfaces are height fields and meshes, seen from above");
    }
  }
  if (auto n = root.get("objects")) {
    auto a = n->as_array();
    if (!a) P.fail(n->source(), "'objects' must be an array of object names");
    std::unordered_set<std::string> rendered;
    for (auto& e : *a) {
      const std::string name = P.string(e, "objects");
      if (!objectNames.count(name)) {
        std::vector<std::string_view> names;
        for (const ObjectDesc& o : s.objects) names.push_back(o.name);
        P.fail(e.source(), "'objects' names '", name, "', which no [object.", name, "] defines",
               didYouMean(name, names));
      }
      if (!rendered.insert(name).second) P.fail(e.source(), "'objects' names '", name, "' twice");
      s.rendered.push_back(name);
    }
  } else {
    // A source is not rendered by itself unless listed.
    for (const ObjectDesc& o : s.objects)
      if (!sources.count(o.name)) s.rendered.push_back(o.name);
  }
  return s;
}

std::vector<std::string> usedObjects(const SceneDesc& s) {
  std::unordered_map<std::string_view, const ObjectDesc*> byName;
  for (const ObjectDesc& o : s.objects) byName.emplace(o.name, &o);
  std::vector<std::string> out;
  std::unordered_set<std::string_view> seen;
  auto use = [&](const std::string& name) {
    if (seen.insert(name).second) out.push_back(name);
  };
  for (const std::string& name : s.rendered) {
    use(name);
    const auto it = byName.find(name);
    if (it == byName.end()) continue;
    for (const std::string& src : it->second->sources) use(src);
    if (!it->second->on.empty()) use(it->second->on);
  }
  return out;
}

SceneDesc loadScene(const std::string& path) {
  SceneDesc s = parseScene(readInputFile(path), path);
  const std::vector<std::string> used = usedObjects(s);
  const std::unordered_set<std::string_view> rendered(used.begin(), used.end());
  // Every file the scene names is an input like the scene itself (a regular
  // file, proc::InputFile): refused here, at its key, before anything is built.
  auto refuse = [](const std::string& where, const std::string& name, const std::string& resolved) {
    const std::string problem = inputProblem(resolved);
    if (problem.empty()) return;
    const std::string looked = resolved != name ? cat(" (looked for ", resolved, ")") : "";
    if (problem == "file not found") throwInput(where, ": file '", name, "' not found", looked);
    throwInput(where, ": file '", name, "': ", problem, looked);
  };
  for (const ObjectDesc& o : s.objects) {
    if (o.path.empty()) continue;
    if (!rendered.count(o.name)) continue;
    refuse(o.fileWhere, o.file, o.path);
  }
  auto check = [&](const TextureDesc& t) {
    if (!t.path.empty()) refuse(t.where, t.spec, t.path);
  };
  std::unordered_set<std::string_view> usedMaterials;
  for (const ObjectDesc& o : s.objects)
    if (rendered.count(o.name)) usedMaterials.insert(o.material);
  for (const MaterialDesc& m : s.materials) {
    if (!usedMaterials.count(m.name)) continue;
    check(m.texture);
    check(m.bump);
    for (const LayerDesc& l : m.layers) check(l.texture);
  }
  for (const ObjectDesc& o : s.objects)
    if (rendered.count(o.name)) check(o.densityMap);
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

}  // namespace proc::scene
