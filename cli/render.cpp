// proc render: renders a scene file; proc preview: renders any mesh, height
// map or grammar with an automatic camera and a sun.
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string_view>
#include <unordered_set>

#include "common.hpp"
#include "picture.hpp"
#include "proc/core/error.hpp"
#include "proc/core/format.hpp"
#include "proc/core/input_file.hpp"
#include "proc/core/parallel.hpp"
#include "proc/io/fd_stream.hpp"
#include "proc/io/image.hpp"
#include "proc/io/srgb.hpp"
#include "proc/render/renderer.hpp"
#include "proc/scene/scene.hpp"
#include "verbs.hpp"
#include "watch.hpp"

namespace proc::cli {

namespace {

struct RenderOptions {
  std::string input;
  std::string output;
  std::optional<int> spp;
  std::string size;
  std::string shading;
  bool noShadows = false;
  bool noTextures = false;
  bool fast = false;
  std::string aov;
  std::string saveScene;
  bool watch = false;
  int watchRuns = 0;  ///< hidden: stop --watch after N runs (tests)
  CommonOptions common;
};

void addRenderFlags(CLI::App& cmd, RenderOptions& o) {
  cmd.add_option("-o,--output", o.output,
                 "Image to write: .png (sRGB 8-bit), .exr (linear float), .tif (sRGB 16-bit)")
      ->required();
  cmd.add_option("--spp", o.spp,
                 "Samples per pixel, a square (1, 4, 9, 16, …): n×n stratified supersampling");
  cmd.add_option("--size", o.size, "Image size WIDTHxHEIGHT (e.g. 1920x1080)");
  cmd.add_option("--shading", o.shading, "Force one shading mode on every material: phong, gouraud or flat");
  cmd.add_flag("--no-shadows", o.noShadows, "Cast no shadow rays");
  cmd.add_flag("--no-textures", o.noTextures, "Turn every texture and bump map off (none is loaded)");
  cmd.add_flag("--fast", o.fast, "LOW BVH build quality: faster build, slower rays (large one-off previews)");
  cmd.add_option(
      "--aov", o.aov,
      "Also write debugging images, comma-separated: depth, normal, id — as OUTPUT-stem.depth.exr etc.");
  cmd.add_flag("--watch", o.watch,
               "Render again whenever the input or a file it reads changes (inotify); a bad edit prints its "
               "error and keeps the last good picture; Ctrl-C ends");
  cmd.add_option("--watch-runs", o.watchRuns, "Stop --watch after N runs")->group("");
  addCommonOptions(cmd, o.common);
  addOutputOptions(cmd, o.common);
}

std::string aovPath(const std::string& output, const std::string& aov) {
  const std::filesystem::path p(output);
  return (p.parent_path() / (p.stem().string() + "." + aov + ".exr")).string();
}

// Linear → sRGB for display files; 8-bit files get the exact 8-bit codes.
io::Image colorImage(render::Frame& f, bool linear, bool eightBit) {
  io::Image img;
  img.width = f.width, img.height = f.height, img.channels = 3;
  img.pixels = std::move(f.color);
  if (!linear) io::encodeSrgb(img, eightBit ? io::SrgbPrecision::kCode8 : io::SrgbPrecision::kFloat);
  return img;
}

// FNV-1a, 64 bits: a fingerprint of what a picture was made from (not a
// guard against forgery).
struct Fnv1a {
  std::uint64_t h = 0xcbf29ce484222325ull;
  void add(std::string_view bytes) {
    for (const char c : bytes) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ull;
  }
};

// The scene's hash: its resolved form (every value explicit, as
// --save-scene writes it) and the bytes of every file it reads, so a saved
// scene and the one it came from hash alike and an edited mesh does not.
std::string sceneHash(const std::string& resolved, const std::vector<std::string>& files) {
  Fnv1a f;
  f.add(resolved);
  std::vector<char> buffer(1 << 16);
  const std::string_view nul("\0", 1);
  for (const std::string& path : files) {
    f.add(nul), f.add(std::filesystem::path(path).filename().string()), f.add(nul);
    // The files the build read, through the same checks (a regular file).
    const InputFile in(path);
    for (std::uint64_t left = in.size(); left > 0;) {
      const ssize_t got =
          ::read(in.fd(), buffer.data(), std::size_t(std::min<std::uint64_t>(left, buffer.size())));
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) throwIo(path, ": cannot read: ", got < 0 ? std::strerror(errno) : "the file shrank");
      f.add(std::string_view(buffer.data(), std::size_t(got)));
      left -= std::uint64_t(got);
    }
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(f.h));
  return hex;
}

// The files rendering reads: those of the rendered objects and of the
// materials they use, and the environment image (each once; the scene file
// itself aside). What is defined but not rendered is not read.
std::vector<std::string> renderedInputs(const scene::SceneDesc& desc) {
  const std::vector<std::string> used = scene::usedObjects(desc);
  const std::unordered_set<std::string> rendered(used.begin(), used.end());
  std::unordered_set<std::string> seen, materials;
  std::vector<std::string> out;
  auto add = [&](const std::string& p) {
    if (!p.empty() && p != desc.path && seen.insert(p).second) out.push_back(p);
  };
  for (const std::string& p : desc.included) add(p);
  for (const auto& o : desc.objects) {
    if (!rendered.count(o.name)) continue;
    add(o.path);
    if (io::imageFormatFromPath(o.path) == io::ImageFormat::kRaw16) add(o.path + ".json");
    add(o.densityMap.path);
    materials.insert(o.material);
  }
  for (const auto& m : desc.materials) {
    if (!materials.count(m.name)) continue;
    add(m.texture.path), add(m.bump.path);
    for (const auto& l : m.layers) add(l.texture.path);
  }
  add(desc.environmentImage.path);
  return out;
}

// Every file the scene reads: the scene itself, meshes, height maps,
// grammars, textures, the environment image.
std::vector<std::string> sceneInputs(const scene::SceneDesc& desc) {
  std::vector<std::string> in = {desc.path, desc.environmentImage.path};
  in.insert(in.end(), desc.included.begin(), desc.included.end());
  for (const auto& obj : desc.objects) in.push_back(obj.path), in.push_back(obj.densityMap.path);
  for (const auto& m : desc.materials) {
    in.push_back(m.texture.path);
    in.push_back(m.bump.path);
    for (const auto& l : m.layers) in.push_back(l.texture.path);
  }
  for (const auto& obj : desc.objects)
    if (io::imageFormatFromPath(obj.path) == io::ImageFormat::kRaw16) in.push_back(obj.path + ".json");
  return in;
}

io::Image aovImage(const render::Frame& f, const std::vector<float>& data, int channels) {
  io::Image img;
  img.width = f.width, img.height = f.height, img.channels = channels;
  img.pixels = data;
  return img;
}

int run(scene::SceneDesc desc, RenderOptions& o, const std::string& command) {
  Timer total;
  applyCommonOptions(o.common);
  scene::Overrides ov;
  ov.spp = o.spp;
  if (!o.size.empty()) {
    const auto [w, h] = parseSize(o.size, "--size", 1, 65536);
    ov.size = std::pair<int, int>(int(w), int(h));
  }
  if (!o.shading.empty()) {
    ov.shading = render::parseShading(o.shading);
    if (!ov.shading)
      throw Error(ErrorKind::kUsage, cat("--shading ", o.shading, ": use phong, gouraud or flat"));
  }
  ov.noShadows = o.noShadows;
  ov.noTextures = o.noTextures;
  ov.fast = o.fast;
  try {
    scene::applyOverrides(desc, ov);
  } catch (const Error& e) {
    throw Error(ErrorKind::kUsage, e.what());
  }
  std::vector<std::string> aovs;
  {
    std::stringstream in(o.aov);
    std::string a;
    while (std::getline(in, a, ',')) {
      if (a.empty()) continue;
      if (a != "depth" && a != "normal" && a != "id")
        throw Error(ErrorKind::kUsage, cat("--aov ", a, ": use depth, normal or id"));
      if (std::find(aovs.begin(), aovs.end(), a) == aovs.end()) aovs.push_back(a);
    }
  }
  desc.settings.aovDepth = std::find(aovs.begin(), aovs.end(), "depth") != aovs.end();
  desc.settings.aovNormal = std::find(aovs.begin(), aovs.end(), "normal") != aovs.end();
  desc.settings.aovId = std::find(aovs.begin(), aovs.end(), "id") != aovs.end();

  const auto format = io::imageFormatFromPath(o.output);
  if (format == io::ImageFormat::kRaw16)
    throw Error(ErrorKind::kUsage,
                cat(o.output, ": a rendered image has three channels; use .png, .exr or .tif"));
  std::vector<OutputPlan> plan = {{"image", o.output}};
  for (const std::string& a : aovs) plan.push_back({a, aovPath(o.output, a)});
  if (!o.saveScene.empty()) {
    const std::string ext = std::filesystem::path(o.saveScene).extension().string();
    if (ext != ".toml")
      throw Error(ErrorKind::kUsage, cat(o.saveScene, ": --save-scene writes TOML: use a .toml name"));
    plan.push_back({"scene", o.saveScene});
  }
  std::vector<std::string> inputs = sceneInputs(desc);
  inputs.push_back(o.input);
  checkOutputs(plan, inputs, &o.common);

  Report report(command, o.common);
  auto& p = report.parameters();
  p["input"] = o.input;
  p["size"] = {desc.settings.width, desc.settings.height};
  p["spp"] = desc.settings.spp;
  p["shadows"] = desc.settings.shadows;
  p["quality"] = render::buildQualityName(desc.quality);
  auto progress = makeProgressSink(o.common);
  Stats& stats = report.stats();
  render::Scene rs;
  render::Frame frame;
  io::Metadata meta;
  withThreads(o.common.threads, [&] {
    scene::buildScene(desc, rs, &stats, progress.get());
    rs.commit(desc.quality, &stats, progress.get());
    for (const std::string& w : rs.warnings()) report.warn(w);
    const render::Bounds b = rs.bounds();
    const std::string resolved = scene::saveScene(desc, &b);
    if (!o.saveScene.empty())
      io::writeAll(report.outputs()->add(o.saveScene).fd(), resolved.data(), resolved.size(), o.saveScene);
    meta = baseMetadata(command);
    meta.emplace_back("proc:input", o.input);
    meta.emplace_back("proc:scene_hash", sceneHash(resolved, renderedInputs(desc)));
    std::string seeds;
    for (const auto& obj : desc.objects)
      if (obj.seedSet || obj.seed != 0) seeds += cat(seeds.empty() ? "" : ",", obj.name, "=", obj.seed);
    if (!seeds.empty()) meta.emplace_back("proc:seeds", seeds);
    meta.emplace_back("proc:size", cat(desc.settings.width, "x", desc.settings.height));
    meta.emplace_back("proc:spp", cat(desc.settings.spp));
    const render::Camera camera = scene::resolveCamera(desc, rs.bounds());
    frame =
        rs.render(camera, scene::resolveLights(desc), scene::resolveSettings(desc), &stats, progress.get());
  });
  if (stats.count("nan_samples") > 0)
    report.note(cat(stats.count("nan_samples"), " samples were not finite and were written as black"));
  {
    StageTimer t(&stats, "write image");
    const bool linear = format == io::ImageFormat::kExr;
    io::Image color = colorImage(frame, linear, format == io::ImageFormat::kPng);
    color.metadata = meta;
    io::writeImage(o.output, color,
                   linear
                       ? io::PixelType::kFloat
                       : (format == io::ImageFormat::kPng ? io::PixelType::kUInt8 : io::PixelType::kUInt16),
                   nullptr, report.outputs());
    for (const std::string& a : aovs) {
      const std::string path = aovPath(o.output, a);
      const std::vector<float>& data = a == "depth" ? frame.depth : a == "normal" ? frame.normal : frame.id;
      io::Image aov = aovImage(frame, data, a == "normal" ? 3 : 1);
      aov.metadata = meta;
      aov.metadata.emplace_back("proc:aov", a);
      io::writeImage(path, aov, io::PixelType::kFloat, nullptr, report.outputs());
    }
  }
  report.addOutput("image", o.output, cat(frame.width, "x", frame.height, ", ", desc.settings.spp, " spp"),
                   frame.width, frame.height);
  for (const std::string& a : aovs)
    report.addOutput(a, aovPath(o.output, a), "linear float AOV", frame.width, frame.height);
  if (!o.saveScene.empty()) report.addOutput("scene", o.saveScene, "resolved scene");
  auto& r = report.results();
  r["rays_primary"] = stats.count("rays.primary");
  r["rays_shadow"] = stats.count("rays.shadow");
  r["mrays_per_s"] = stats.metric("mrays_per_s");
  r["bvh_seconds"] = stats.time("bvh");
  r["render_seconds"] = stats.time("render");
  report.finish(total.seconds());
  return 0;
}

}  // namespace

void renderPlantPicture(mesh::TriMesh mesh, const std::string& grammar, const PictureOptions& options,
                        const std::string& out, io::Metadata metadata, io::OutputSet* outputs, Stats* stats,
                        ProgressSink* progress) {
  scene::SceneDesc desc = scene::sceneForFile(grammar);
  desc.settings.width = options.width;
  desc.settings.height = options.height;
  desc.settings.spp = options.spp;
  render::Scene rs;
  std::vector<render::Material> materials = scene::meshMaterials(mesh);
  rs.addMesh(std::move(mesh), glm::dmat4(1.0), std::move(materials));
  rs.commit(desc.quality, stats, progress);
  render::Frame frame = rs.render(scene::resolveCamera(desc, rs.bounds()), scene::resolveLights(desc),
                                  scene::resolveSettings(desc), stats, progress);
  const auto format = io::imageFormatFromPath(out);
  const bool linear = format == io::ImageFormat::kExr, png = format == io::ImageFormat::kPng;
  io::Image image = colorImage(frame, linear, png);
  image.metadata = std::move(metadata);
  image.metadata.emplace_back("proc:size", cat(options.width, "x", options.height));
  image.metadata.emplace_back("proc:spp", cat(options.spp));
  io::writeImage(out, image,
                 linear ? io::PixelType::kFloat : (png ? io::PixelType::kUInt8 : io::PixelType::kUInt16),
                 nullptr, outputs);
}

Verb registerRender(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand("render", "Render a scene file (TOML) with the Embree ray caster");
  cmd->add_option("scene", o->input, "Scene file (.toml); see docs/FORMATS.md")->required();
  addRenderFlags(*cmd, *o);
  cmd->add_option("--save-scene", o->saveScene,
                  "Also write the scene with every default explicit (rendering it gives the same image)");
  cmd->footer(
      "Lighting follows OpenGL's fixed-function model (global ambient; per-light ambient, diffuse, "
      "specular;\n"
      "directional, point and spot lights; Phong or Blinn highlights). Stats at the end: BVH build time,\n"
      "rays by kind, Mrays/s, time per stage; --json for all of it.\n\n"
      "Examples:\n"
      "  proc render gallery/terrain.toml -o terrain.png --spp 4\n"
      "  proc render scene.toml -o s.exr --aov depth,normal,id --size 1920x1080\n"
      "  proc render scene.toml -o s.png --save-scene resolved.toml");
  return {cmd, [o] {
            auto once = [o] { return run(scene::loadScene(o->input), *o, "render"); };
            if (!o->watch) return once();
            // The scene and every file it names; while it does not parse, the scene alone.
            auto inputs = [o] {
              try {
                std::vector<std::string> files = renderedInputs(scene::loadScene(o->input));
                files.insert(files.begin(), o->input);
                return files;
              } catch (const Error&) {
                return std::vector<std::string>{o->input};
              }
            };
            return watchLoop("proc render", once, inputs, o->watchRuns);
          }};
}

Verb registerPreview(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* cmd =
      app.add_subcommand("preview", "Render any mesh, height map or grammar with an automatic camera");
  cmd->add_option("file", o->input,
                  "A mesh (.obj .ply .stl .off .glb), height map (.png .exr .tif .r16) or grammar (.lsys)")
      ->required();
  addRenderFlags(*cmd, *o);
  cmd->footer(
      "Frames the object's bounding sphere from a three-quarter view under a sun, 960x720, 4 spp.\n\n"
      "Examples:\n"
      "  proc preview out/terrain/height.png -o terrain.png\n"
      "  proc preview grammars/tree.lsys -o tree.png --size 1280x960");
  return {cmd, [o] {
            auto once = [o] { return run(scene::sceneForFile(o->input), *o, "preview"); };
            if (!o->watch) return once();
            return watchLoop(
                "proc preview", once, [o] { return std::vector<std::string>{o->input}; }, o->watchRuns);
          }};
}

}  // namespace proc::cli
