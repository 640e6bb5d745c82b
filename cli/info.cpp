// proc info FILE…: what a file is and what made it — images, meshes,
// grammars, scenes and IFS files, read by the same checked readers the
// other verbs use (so a hostile file gets the same one-line error).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common.hpp"
#include "proc/core/error.hpp"
#include "proc/core/format.hpp"
#include "proc/core/input_file.hpp"
#include "proc/core/memory.hpp"
#include "proc/fractal/ifs.hpp"
#include "proc/fractal/stochastic.hpp"
#include "proc/io/image.hpp"
#include "proc/io/mesh_io.hpp"
#include "proc/lsystem/grammar.hpp"
#include "proc/lsystem/lint.hpp"
#include "proc/mesh/tri_mesh.hpp"
#include "proc/scene/scene.hpp"
#include "verbs.hpp"

namespace proc::cli {
namespace {

using Json = nlohmann::ordered_json;

struct InfoOptions {
  std::vector<std::string> files;
  CommonOptions common;
};

const char* const kFooter = R"(Kinds, by extension: images (.png .exr .tif .tiff .r16 .raw, and what
OpenImageIO reads), meshes (.obj .ply .stl .off .glb), grammars (.lsys),
scenes (.toml), IFS and flame files (.ifs), SVG drawings. For each: size, channels or
counts, bounds, and the metadata proc wrote (version, command line, seed,
parameters). --json prints one object (docs/JSON.md) with "results.files".

Examples:
  proc info out/h.png
  proc info tree.glb grammars/abop-2.6a.lsys gallery/plants.toml
  proc info render.png --json | jq '.results.files[0].metadata["proc:command_line"]')";

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

Json metadataJson(const io::Metadata& m) {
  Json j = Json::object();
  for (const auto& [k, v] : m) j[k] = v;
  return j;
}

std::string_view pixelTypeName(io::PixelType t) {
  switch (t) {
    case io::PixelType::kUInt8: return "uint8";
    case io::PixelType::kUInt16: return "uint16";
    case io::PixelType::kHalf: return "half";
    case io::PixelType::kFloat: return "float";
    case io::PixelType::kAuto: break;
  }
  return "unknown";
}

Json imageInfo(const std::string& path) {
  const io::Image img = io::readImage(path);
  Json j;
  j["kind"] = "image";
  const auto format = io::imageFormatFromPath(path);
  j["format"] = format ? std::string(io::imageFormatName(*format))
                       : lower(std::filesystem::path(path).extension().string().substr(1));
  j["width"] = img.width;
  j["height"] = img.height;
  j["channels"] = img.channels;
  j["pixel_type"] = std::string(pixelTypeName(img.storedType));
  j["color_space"] = img.colorSpace;
  // Per channel: the range of the finite values and how many are not finite.
  Json channels = Json::array();
  const std::size_t n = img.channels > 0 ? img.pixels.size() / std::size_t(img.channels) : 0;
  for (int c = 0; c < img.channels; ++c) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    std::int64_t nonFinite = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const float v = img.pixels[i * std::size_t(img.channels) + std::size_t(c)];
      if (!std::isfinite(v)) {
        ++nonFinite;
        continue;
      }
      lo = std::min(lo, double(v)), hi = std::max(hi, double(v));
    }
    Json ch;
    ch["min"] = std::isfinite(lo) ? Json(lo) : Json(nullptr);
    ch["max"] = std::isfinite(hi) ? Json(hi) : Json(nullptr);
    ch["non_finite"] = nonFinite;
    channels.push_back(ch);
  }
  j["values"] = channels;
  j["metadata"] = metadataJson(img.metadata);
  return j;
}

Json meshInfo(const std::string& path) {
  io::Metadata meta;
  const mesh::TriMesh m = io::readMesh(path, &meta);
  Json j;
  j["kind"] = "mesh";
  j["format"] = lower(std::filesystem::path(path).extension().string().substr(1));
  j["vertices"] = m.vertexCount();
  j["triangles"] = m.triangleCount();
  j["attributes"] = {{"normals", !m.normals.empty()},
                     {"uvs", !m.uvs.empty()},
                     {"colors", !m.colors.empty()},
                     {"materials", m.materials.size()}};
  // Bounds in world units; area, degenerate triangles and open edges (an
  // edge not shared by exactly two triangles, by vertex index).
  const auto [lo, hi] = mesh::localBounds(m);
  j["bounds"] = {{"min", {m.origin.x + lo.x, m.origin.y + lo.y, m.origin.z + lo.z}},
                 {"max", {m.origin.x + hi.x, m.origin.y + hi.y, m.origin.z + hi.z}}};
  double area = 0;
  std::int64_t degenerate = 0;
  // Edges as sorted (min, max) index pairs: 8 bytes each, checked first.
  checkMemory(mulSat(std::uint64_t(m.indices.size()), sizeof(std::uint64_t)), cat("the edges of ", path));
  std::vector<std::uint64_t> edges;
  edges.reserve(m.indices.size());
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const std::uint32_t i[3] = {m.indices[t], m.indices[t + 1], m.indices[t + 2]};
    const dvec3 a(m.positions[i[0]]), b(m.positions[i[1]]), c(m.positions[i[2]]);
    const double twice = glm::length(glm::cross(b - a, c - a));
    if (!(twice > 0)) ++degenerate;
    area += 0.5 * twice;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t u = std::min(i[k], i[(k + 1) % 3]), v = std::max(i[k], i[(k + 1) % 3]);
      edges.push_back((std::uint64_t(u) << 32) | v);
    }
  }
  std::sort(edges.begin(), edges.end());
  std::int64_t open = 0;
  for (std::size_t a = 0; a < edges.size();) {
    std::size_t b = a;
    while (b < edges.size() && edges[b] == edges[a]) ++b;
    if (b - a != 2) ++open;
    a = b;
  }
  j["surface_area"] = area;
  j["degenerate_triangles"] = degenerate;
  j["open_edges"] = open;
  j["closed"] = open == 0 && m.triangleCount() > 0;
  j["metadata"] = metadataJson(meta);
  return j;
}

Json grammarInfo(const std::string& path) {
  const lsystem::Grammar g = lsystem::loadGrammar(path);
  Json j;
  j["kind"] = "grammar";
  j["format"] = "lsys";
  j["axiom_modules"] = g.axiom.size();
  j["iterations"] = g.iterations;
  j["angle"] = g.angle;
  j["seed"] = std::to_string(g.seed);
  std::int64_t rules[3] = {0, 0, 0}, stochastic = 0, contextual = 0, conditional = 0;
  for (const auto& r : g.rules) {
    ++rules[int(r.section)];
    stochastic += r.weight > 0;
    contextual += r.contextual();
    conditional += r.condition.has_value();
  }
  j["rules"] = {{"productions", rules[int(lsystem::Section::kProductions)]},
                {"decomposition", rules[int(lsystem::Section::kDecomposition)]},
                {"interpretation", rules[int(lsystem::Section::kInterpretation)]},
                {"stochastic", stochastic},
                {"contextual", contextual},
                {"conditional", conditional}};
  j["symbols"] = g.symbols.size();
  j["parametric"] = g.hasParameters();
  Json defines = Json::object();
  for (const auto& [name, value] : g.defines) defines[name] = value;
  j["defines"] = defines;
  Json settings = Json::object();
  for (const auto& [key, value] : g.settings) settings[key] = value.first;
  j["settings"] = settings;
  j["lint_findings"] = lsystem::lint(g).size();
  return j;
}

Json sceneInfo(const std::string& path) {
  const scene::SceneDesc d = scene::loadScene(path);
  Json j;
  j["kind"] = "scene";
  j["format"] = "toml";
  j["size"] = {d.settings.width, d.settings.height};
  j["spp"] = d.settings.spp;
  j["shadows"] = d.settings.shadows;
  j["camera"] = d.cameraAuto ? "auto" : "explicit";
  j["lights"] = d.defaultLight ? 0 : d.lights.size();
  j["default_light"] = d.defaultLight;
  j["materials"] = d.materials.size();
  Json objects = Json::array(), files = Json::array();
  for (const auto& o : d.objects) {
    Json oj;
    oj["name"] = o.name;
    oj["type"] = std::string(scene::objectTypeName(o.type));
    if (!o.file.empty()) {
      oj["file"] = o.file;
      files.push_back(o.path);
    }
    if (o.seedSet || o.seed != 0) oj["seed"] = std::to_string(o.seed);
    objects.push_back(oj);
  }
  for (const auto& m : d.materials)
    for (const auto* t : {&m.texture, &m.bump})
      if (!t->path.empty()) files.push_back(t->path);
  if (!d.environmentImage.path.empty()) files.push_back(d.environmentImage.path);
  j["objects"] = objects;
  j["files"] = files;  // what the scene reads (each exists: loadScene checked)
  return j;
}

// Singular values of [[a b] [c d]]: the most and least a map stretches.
std::pair<double, double> singularValues(const fractal::AffineMap& m) {
  const double s1 = m.a * m.a + m.b * m.b + m.c * m.c + m.d * m.d;
  const double det = std::abs(m.det());
  const double root = std::sqrt(std::max(0.0, s1 * s1 - 4 * det * det));
  return {std::sqrt((s1 + root) / 2), std::sqrt(std::max(0.0, (s1 - root) / 2))};
}

// The Moran equation Σ r_i^D = 1 for ratios r_i in (0, 1), by bisection:
// the similarity dimension when every map is a similarity.
double moranDimension(const std::vector<double>& r) {
  double lo = 0, hi = 64;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    double sum = 0;
    for (double x : r) sum += std::pow(x, mid);
    (sum > 1 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Json ifsInfo(const std::string& path) {
  const std::string text = InputFile(path).readAll();
  // A flame file is an IFS with `var` lines.
  const bool flame = text.find("\nvar ") != std::string::npos || text.rfind("var ", 0) == 0;
  Json j;
  j["kind"] = flame ? "flame" : "ifs";
  j["format"] = "ifs";
  std::vector<fractal::AffineMap> maps;
  if (flame) {
    const fractal::Flame f = fractal::parseFlame(text, path);
    for (const auto& m : f.maps) maps.push_back(m.affine);
    std::int64_t variations = 0;
    for (const auto& m : f.maps) variations += std::int64_t(m.variations.size());
    j["variations"] = variations;
  } else {
    const fractal::Ifs ifs = fractal::parseIfs(text, path);
    maps = ifs.maps;
    j["name"] = ifs.name;
    if (!ifs.warnings.empty()) j["warnings"] = ifs.warnings;
  }
  Json list = Json::array();
  bool contractive = true, similarities = true;
  std::vector<double> ratios;
  for (const auto& m : maps) {
    const auto [big, small] = singularValues(m);
    contractive = contractive && big < 1;
    similarities = similarities && std::abs(big - small) <= 1e-9 * std::max(1.0, big);
    ratios.push_back(std::sqrt(std::abs(m.det())));
    list.push_back(
        {{"probability", m.p}, {"determinant", m.det()}, {"stretch_max", big}, {"stretch_min", small}});
  }
  j["maps"] = list;
  j["contractive"] = contractive;  // every map shrinks: the attractor exists
  j["similarities"] = similarities;
  if (contractive && !flame) {
    bool positive = true;
    for (double r : ratios) positive = positive && r > 0 && r < 1;
    // Σ r_i^D = 1 with r_i = √|det|: the dimension if the pieces do not
    // overlap and the maps are similarities; an estimate otherwise.
    if (positive) j["moran_dimension"] = moranDimension(ratios);
  }
  return j;
}

// The value of attribute `name` in the tag text, or "".
std::string attribute(std::string_view tag, std::string_view name) {
  for (std::size_t at = tag.find(name); at != std::string_view::npos; at = tag.find(name, at + 1)) {
    const bool start = at > 0 && std::isspace(static_cast<unsigned char>(tag[at - 1]));
    if (!start || tag.substr(at + name.size(), 2) != "=\"") continue;
    const std::size_t open = at + name.size() + 2, close = tag.find('"', open);
    if (close == std::string_view::npos) return "";
    return std::string(tag.substr(open, close - open));
  }
  return "";
}

std::string unescapeXml(std::string_view v) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i] != '&') {
      out += v[i];
      continue;
    }
    static const std::pair<std::string_view, char> kEntities[] = {
        {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
    bool done = false;
    for (const auto& [entity, c] : kEntities)
      if (v.substr(i, entity.size()) == entity) {
        out += c, i += entity.size() - 1, done = true;
        break;
      }
    if (!done) out += '&';
  }
  return out;
}

// An SVG drawing: its size and view box, the shapes, and the metadata proc
// writes as attributes of <metadata><proc …/></metadata>. A linear scan, not
// an XML parser: enough for what we and most tools write.
Json svgInfo(const std::string& path) {
  const std::string text = InputFile(path).readAll();
  const std::size_t open = text.find("<svg");
  if (open == std::string::npos) throwInput(path, ": no <svg> element: not an SVG drawing");
  const std::size_t close = text.find('>', open);
  if (close == std::string::npos) throwInput(path, ": the <svg> tag is not closed");
  const std::string_view tag(text.data() + open, close - open);
  Json j;
  j["kind"] = "drawing";
  j["format"] = "svg";
  j["width"] = attribute(tag, "width");
  j["height"] = attribute(tag, "height");
  j["view_box"] = attribute(tag, "viewBox");
  Json shapes = Json::object();
  for (const char* shape : {"polyline", "polygon", "path", "line", "circle", "rect"}) {
    std::int64_t n = 0;
    const std::string needle = cat("<", shape);
    for (std::size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) {
      const char next = at + needle.size() < text.size() ? text[at + needle.size()] : '>';
      n += std::isspace(static_cast<unsigned char>(next)) || next == '/' || next == '>';
    }
    shapes[shape] = n;
  }
  j["shapes"] = shapes;
  Json meta = Json::object();
  const std::size_t m = text.find("<metadata><proc");
  if (m != std::string::npos) {
    const std::size_t end = text.find("/>", m);
    const std::string_view proc(text.data() + m + 15,
                                (end == std::string::npos ? text.size() : end) - m - 15);
    for (std::size_t at = 0; at < proc.size();) {
      while (at < proc.size() && std::isspace(static_cast<unsigned char>(proc[at]))) ++at;
      const std::size_t eq = proc.find("=\"", at);
      if (eq == std::string_view::npos) break;
      const std::size_t q = proc.find('"', eq + 2);
      if (q == std::string_view::npos) break;
      // Our keys are written proc_NAME (':' is XML's namespace mark): shown as proc:NAME.
      std::string key(proc.substr(at, eq - at));
      if (key.starts_with("proc_")) key[4] = ':';
      meta[key] = unescapeXml(proc.substr(eq + 2, q - eq - 2));
      at = q + 1;
    }
  }
  j["metadata"] = meta;
  return j;
}

enum class Kind { kImage, kMesh, kGrammar, kScene, kIfs, kSvg };

std::optional<Kind> kindOf(const std::string& path) {
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  if (io::meshFormatFromPath(path)) return Kind::kMesh;
  if (io::imageFormatFromPath(path)) return Kind::kImage;
  if (ext == ".lsys") return Kind::kGrammar;
  if (ext == ".toml") return Kind::kScene;
  if (ext == ".ifs") return Kind::kIfs;
  if (ext == ".svg") return Kind::kSvg;
  for (const char* e : {".jpg", ".jpeg", ".hdr", ".bmp", ".tga", ".tx", ".webp", ".gif", ".pnm", ".ppm"})
    if (ext == e) return Kind::kImage;
  return std::nullopt;
}

std::string number(const Json& v) { return v.is_null() ? "-" : shortest(v.get<double>()); }

// The human form: a headline per file, then what matters most.
void printText(const Json& f) {
  const std::string kind = f["kind"];
  std::cout << f["path"].get<std::string>() << ": ";
  if (kind == "image") {
    std::cout << "image, " << f["format"].get<std::string>() << " " << f["pixel_type"].get<std::string>()
              << ", " << f["width"] << " x " << f["height"] << ", " << f["channels"] << " channel"
              << (f["channels"] == 1 ? "" : "s") << ", " << f["color_space"].get<std::string>() << "\n";
    int c = 0;
    for (const auto& ch : f["values"]) {
      std::cout << "  channel " << c++ << ": " << number(ch["min"]) << " … " << number(ch["max"]);
      if (ch["non_finite"] > 0) std::cout << " (" << ch["non_finite"] << " not finite)";
      std::cout << "\n";
    }
  } else if (kind == "mesh") {
    std::cout << "mesh, " << f["format"].get<std::string>() << ", " << f["vertices"] << " vertices, "
              << f["triangles"] << " triangles" << (f["closed"].get<bool>() ? ", closed" : "") << "\n";
    const auto& b = f["bounds"];
    std::cout << "  bounds: (" << number(b["min"][0]) << ", " << number(b["min"][1]) << ", "
              << number(b["min"][2]) << ") … (" << number(b["max"][0]) << ", " << number(b["max"][1]) << ", "
              << number(b["max"][2]) << ")\n";
    std::cout << "  surface area " << number(f["surface_area"]) << ", " << f["open_edges"] << " open edges, "
              << f["degenerate_triangles"] << " degenerate triangles\n";
    const auto& a = f["attributes"];
    std::cout << "  normals " << (a["normals"].get<bool>() ? "yes" : "no") << ", uvs "
              << (a["uvs"].get<bool>() ? "yes" : "no") << ", colours "
              << (a["colors"].get<bool>() ? "yes" : "no") << ", " << a["materials"] << " materials\n";
  } else if (kind == "grammar") {
    const auto& r = f["rules"];
    std::cout << "L-system grammar, " << r["productions"] << " productions, " << r["decomposition"]
              << " decomposition and " << r["interpretation"] << " interpretation rules\n";
    std::cout << "  iterations " << f["iterations"] << ", angle " << number(f["angle"]) << ", seed "
              << f["seed"].get<std::string>() << ", axiom " << f["axiom_modules"] << " modules, "
              << f["symbols"] << " symbols" << (f["parametric"].get<bool>() ? ", parametric" : "") << "\n";
    std::cout << "  " << r["stochastic"] << " stochastic, " << r["contextual"] << " contextual, "
              << r["conditional"] << " conditional; " << f["lint_findings"] << " lint findings"
              << (f["lint_findings"] > 0 ? " (proc lsystem check)" : "") << "\n";
  } else if (kind == "scene") {
    std::cout << "scene, " << f["size"][0] << " x " << f["size"][1] << ", " << f["spp"] << " spp, camera "
              << f["camera"].get<std::string>() << ", " << f["objects"].size() << " objects, "
              << f["materials"] << " materials\n";
    for (const auto& o : f["objects"]) {
      std::cout << "  " << o["name"].get<std::string>() << ": " << o["type"].get<std::string>();
      if (o.contains("file")) std::cout << " " << o["file"].get<std::string>();
      if (o.contains("seed")) std::cout << " (seed " << o["seed"].get<std::string>() << ")";
      std::cout << "\n";
    }
  } else if (kind == "drawing") {
    std::cout << "SVG drawing, " << f["width"].get<std::string>() << " x " << f["height"].get<std::string>()
              << " (view box " << f["view_box"].get<std::string>() << ")";
    for (const auto& [shape, n] : f["shapes"].items())
      if (n > 0) std::cout << ", " << n << " " << shape << (n == 1 ? "" : "s");
    std::cout << "\n";
  } else {
    std::cout << (kind == "flame" ? "fractal flame, " : "IFS, ") << f["maps"].size() << " maps"
              << (f["contractive"].get<bool>() ? ", contractive" : ", NOT contractive (no attractor)")
              << (f["similarities"].get<bool>() ? ", similarities" : "") << "\n";
    if (f.contains("moran_dimension"))
      std::cout << "  Moran dimension " << number(f["moran_dimension"])
                << (f["similarities"].get<bool>() ? "" : " (an estimate: the maps are not similarities)")
                << "\n";
  }
  if (f.contains("metadata") && !f["metadata"].empty()) {
    const auto& m = f["metadata"];
    if (m.contains("proc:command_line"))
      std::cout << "  made by: " << m["proc:command_line"].get<std::string>() << "\n";
    for (const auto& [k, v] : m.items())
      if (k != "proc:command_line") std::cout << "  " << k << " = " << v.get<std::string>() << "\n";
  }
}

int runInfo(InfoOptions& o) {
  applyCommonOptions(o.common);
  Timer total;
  CommonOptions quiet = o.common;
  quiet.quiet = true;  // the information is the output
  Report report("info", quiet);
  report.parameters()["files"] = o.files;
  Json& files = report.results()["files"] = Json::array();
  for (const std::string& path : o.files) {
    const auto kind = kindOf(path);
    if (!kind)
      throw Error(ErrorKind::kUsage, cat(path, ": unknown kind of file (images: ", io::imageExtensions(),
                                         "; meshes: ", io::meshExtensions(),
                                         "; grammars .lsys, scenes .toml, IFS .ifs, drawings .svg)"));
    Json f;
    switch (*kind) {
      case Kind::kImage: f = imageInfo(path); break;
      case Kind::kMesh: f = meshInfo(path); break;
      case Kind::kGrammar: f = grammarInfo(path); break;
      case Kind::kScene: f = sceneInfo(path); break;
      case Kind::kIfs: f = ifsInfo(path); break;
      case Kind::kSvg: f = svgInfo(path); break;
    }
    Json entry;
    entry["path"] = path;
    entry["bytes"] = std::filesystem::file_size(path);
    entry.update(f);
    if (!(o.common.json && o.common.jsonFile.empty())) printText(entry);
    files.push_back(std::move(entry));
  }
  checkStdout();
  report.stats().addCount("files", std::int64_t(o.files.size()));
  report.finish(total.seconds());
  return 0;
}

}  // namespace

Verb registerInfo(CLI::App& app) {
  auto o = std::make_shared<InfoOptions>();
  CLI::App* cmd =
      app.add_subcommand("info", "What a file is and what made it: images, meshes, grammars, scenes, IFS");
  cmd->add_option("files", o->files, "Files to describe")->required();
  addCommonOptions(*cmd, o->common);
  cmd->footer(kFooter);
  return {cmd, [o] { return runInfo(*o); }};
}

}  // namespace proc::cli
