// proc lsystem: derive an L-system grammar (and, with the turtle, draw it);
// `proc lsystem check` lints a grammar.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "common.hpp"
#include "picture.hpp"
#include "proc/core/error.hpp"
#include "proc/core/parallel.hpp"
#include "proc/io/mesh_io.hpp"
#include "proc/io/svg.hpp"
#include "proc/lsystem/derivation.hpp"
#include "proc/lsystem/lint.hpp"
#include "proc/lsystem/plant.hpp"
#include "proc/lsystem/turtle.hpp"
#include "verbs.hpp"
#include "watch.hpp"

namespace proc::cli {

namespace {

struct LsystemOptions {
  std::string file;
  std::optional<int> iterations;
  std::optional<std::string> seed;
  std::string emit = "none";
  int trace = 0;
  std::uint64_t maxModules = 2000000000;
  std::string mesh, svg;
  std::optional<int> sides;
  int precision = -1;
  std::string parts = "tubes,polygons,surfaces";
  std::string preview;  ///< a rendered picture of the plant
  std::string previewSize = "960x720";
  std::string traceImages;  ///< a folder: one picture per derivation step
  bool watch = false;
  int watchRuns = 0;  ///< hidden: stop --watch after N runs (tests)
  CommonOptions common;
};

struct CheckOptions {
  std::string file;
  bool strict = false;
  CommonOptions common;
};

const char* kFooter = R"FOOTER(Grammar files: docs/FORMATS.md (axiom:, iterations:, angle:, define:, module:,
ignore:, rules "lc < pred > rc : condition -> successor", stochastic "->(0.33)",
interpret: and decomposition: sections). Errors are file:line:col: message.

Examples:
  proc lsystem grammars/abop-1.24a.lsys --emit string
  proc lsystem grammars/abop-1.24a.lsys -n 8 --json
  proc lsystem grammars/abop-2.6a.lsys --trace 2
  proc lsystem grammars/abop-2.6a.lsys --mesh tree.glb --sides 12
  proc lsystem grammars/abop-1.6.lsys --svg island.svg
  proc lsystem check grammars/abop-1.31a.lsys)FOOTER";

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::size_t b = 0;
  while (b <= text.size()) {
    const std::size_t e = std::min(text.find(',', b), text.size());
    if (e > b) out.push_back(text.substr(b, e - b));
    b = e + 1;
  }
  return out;
}

nlohmann::ordered_json vec(const dvec3& v) { return {v.x, v.y, v.z}; }

int runDerive(LsystemOptions& o) {
  Timer total;
  applyCommonOptions(o.common);
  checkOutputs({{"mesh", o.mesh}, {"svg", o.svg}, {"image", o.preview}}, {o.file}, &o.common);
  PictureOptions picture;
  {
    const auto [w, h] = parseSize(o.previewSize, "--preview-size", 1, 16384);
    picture.width = int(w), picture.height = int(h);
  }
  if (!o.traceImages.empty()) {
    std::error_code ec;
    if (std::filesystem::exists(o.traceImages, ec) && !std::filesystem::is_directory(o.traceImages, ec))
      throw Error(ErrorKind::kUsage, cat("--trace-images ", o.traceImages, ": not a folder"));
    std::filesystem::create_directories(o.traceImages, ec);
    if (ec) throwIo("--trace-images ", o.traceImages, ": cannot create the folder: ", ec.message());
  }
  lsystem::PlantMeshOptions parts;
  parts.tubes = parts.polygons = parts.surfaces = false;
  for (const std::string& part : splitList(o.parts)) {
    if (part == "tubes")
      parts.tubes = true;
    else if (part == "polygons")
      parts.polygons = true;
    else if (part == "surfaces")
      parts.surfaces = true;
    else
      throw Error(ErrorKind::kUsage, cat("--parts: unknown part '", part, "' (tubes, polygons, surfaces)"));
  }
  if (o.sides && (*o.sides < 3 || *o.sides > 256)) throw Error(ErrorKind::kUsage, "--sides must be 3 … 256");
  if (o.emit != "none" && o.common.json && o.common.jsonFile.empty())
    throw Error(ErrorKind::kUsage,
                "--emit writes the string to stdout: give the statistics a file with --json=FILE");
  Report report("lsystem", o.common);
  const lsystem::Grammar g = lsystem::loadGrammar(o.file);
  lsystem::DeriveOptions d;
  d.iterations = o.iterations;
  if (o.seed) d.seed = parseSeed(*o.seed);
  d.maxModules = o.maxModules;
  const int iterations = o.iterations.value_or(g.iterations);
  const std::uint64_t seed = d.seed.value_or(g.seed);
  io::Metadata meta = baseMetadata("lsystem");
  meta.emplace_back("proc:grammar", o.file);
  meta.emplace_back("proc:iterations", std::to_string(iterations));
  meta.emplace_back("proc:seed", std::to_string(seed));
  lsystem::PlantMeshOptions stepParts = parts;
  stepParts.sides = o.sides.value_or(lsystem::TurtleSettings::from(g).sides);
  if (!o.traceImages.empty() && iterations > 255)
    throw Error(ErrorKind::kUsage, cat("--trace-images: ", iterations, " steps would be ", iterations + 1,
                                       " pictures; at most 256 (lower -n)"));
  d.traceSteps = o.traceImages.empty() ? o.trace : std::max(o.trace, iterations);
  int traceImages = 0;
  if (d.traceSteps > 0 || !o.traceImages.empty())
    d.trace = [&](int step, const lsystem::ModuleString& s) {
      if (o.trace > 0 && step <= o.trace) {
        std::cerr << "step " << step << " (" << s.size() << " modules): ";
        lsystem::writeString(std::cerr, g, s);
        std::cerr << "\n";
      }
      if (o.traceImages.empty()) return;
      // Step k's string drawn and rendered, each picture framed on its own.
      StageTimer t(&report.stats(), "trace images");
      const lsystem::TurtleSettings settings = lsystem::TurtleSettings::from(g);
      lsystem::TurtleResult turtle =
          lsystem::drawDerivation(g, s, settings, seed, o.maxModules, nullptr, nullptr);
      lsystem::PlantMesh plant = lsystem::plantMesh(turtle, settings, stepParts, nullptr);
      io::Metadata m = meta;
      m.emplace_back("proc:step", std::to_string(step));
      char name[32];
      std::snprintf(name, sizeof name, "step-%03d.png", step);
      const std::string path = (std::filesystem::path(o.traceImages) / name).string();
      renderPlantPicture(std::move(plant.mesh), o.file, picture, path, std::move(m), nullptr, nullptr);
      ++traceImages;
    };
  auto progress = makeProgressSink(o.common);
  lsystem::Derivation result;
  withThreads(o.common.threads, [&] { result = lsystem::derive(g, d, &report.stats(), progress.get()); });
  for (const std::string& w : result.warnings) std::cerr << w << "\n";
  if (traceImages > 0) report.note(cat(traceImages, " step pictures in ", o.traceImages));
  auto& p = report.parameters();
  p["grammar"] = o.file;
  p["iterations"] = iterations;
  p["seed"] = std::to_string(seed);
  p["max_modules"] = o.maxModules;
  report.results()["modules_per_step"] = result.modulesPerStep;
  const double seconds = report.stats().time("derive");
  if (seconds > 0)
    report.stats().setMetric("modules_per_second", double(result.string.size()) / seconds, "1/s");
  if (o.emit == "string") {
    lsystem::writeString(std::cout, g, result.string);
    std::cout << "\n";
    checkStdout();
  } else if (o.emit == "interpreted") {
    std::vector<std::string> warnings;
    const lsystem::ModuleString drawn =
        lsystem::interpret(g, result.string, d.seed.value_or(g.seed), &warnings, o.maxModules);
    for (const std::string& w : warnings) std::cerr << w << "\n";
    lsystem::writeString(std::cout, g, drawn);
    std::cout << "\n";
    checkStdout();
  }
  if (!o.mesh.empty() || !o.svg.empty() || !o.preview.empty()) {
    const lsystem::TurtleSettings settings = lsystem::TurtleSettings::from(g);
    std::vector<std::string> warnings;
    lsystem::TurtleResult turtle = lsystem::drawDerivation(
        g, result.string, settings, d.seed.value_or(g.seed), o.maxModules, &warnings, &report.stats());
    for (const std::string& w : warnings)
      std::cerr << (w.rfind(o.file, 0) == 0 ? "" : o.file + ": ") << w << "\n";
    const double turtleSeconds = report.stats().time("turtle");
    if (turtleSeconds > 0)
      report.stats().setMetric("turtle_modules_per_second", double(result.string.size()) / turtleSeconds,
                               "1/s");
    auto& r = report.results()["turtle"];
    r["segments"] = turtle.segments;
    r["polygons"] = turtle.polygons.size();
    r["instances"] = turtle.instances.size();
    r["skipped_zero_length"] = turtle.skippedZeroLength;
    r["skipped_zero_width"] = turtle.skippedZeroWidth;
    r["end"] = vec(turtle.final.position);
    r["bounds_min"] = vec(turtle.boundsMin);
    r["bounds_max"] = vec(turtle.boundsMax);
    r["max_depth"] = turtle.maxDepth;
    r["frame_error"] = lsystem::orthonormalityError(turtle.final);
    if (!o.svg.empty()) {
      if (turtle.boundsMax.z - turtle.boundsMin.z >
          1e-9 * std::max(1.0, turtle.boundsMax.y - turtle.boundsMin.y))
        report.note(cat(o.svg, ": the drawing is 3D; the SVG shows its projection onto the XY plane"));
      StageTimer t(&report.stats(), "write svg");
      io::writeSvg(o.svg, lsystem::turtleDrawing(turtle, settings), {}, meta, report.outputs());
      t.stop();
      report.addOutput("svg", o.svg,
                       cat(turtle.segments, " segments, ", turtle.polygons.size(), " polygons"));
    }
    if (!o.mesh.empty() || !o.preview.empty()) {
      parts.sides = o.sides.value_or(settings.sides);
      lsystem::PlantMesh plant = lsystem::plantMesh(turtle, settings, parts, &report.stats());
      if (plant.unknownSurfaces)
        std::cerr << o.file << ": " << plant.unknownSurfaces << " '~' instance(s) name no built-in surface ("
                  << lsystem::builtinSurfaceNames()
                  << "; declare multi-letter names with 'module:'): skipped\n";
      r["triangles"] = plant.mesh.triangleCount();
      r["tube_triangles"] = plant.tubeTriangles;
      r["polygon_triangles"] = plant.polygonTriangles;
      r["surface_triangles"] = plant.surfaceTriangles;
      r["sides"] = parts.sides;
      if (plant.tubeTriangles) r["cylinder_error"] = plant.cylinderError;
      auto progress2 = makeProgressSink(o.common);
      const mesh::TriMesh& m = plant.mesh;
      if (!o.mesh.empty()) {
        if (io::meshFormatFromPath(o.mesh) == io::MeshFormat::kGlb)
          io::checkGlbSize(m.vertexCount(), m.triangleCount(), true, true, true);
        StageTimer t(&report.stats(), "write mesh");
        io::MeshWriteResult written;
        io::writeMesh(o.mesh, m, meta, progress2.get(), report.outputs(), {o.precision}, &written);
        reportMeshWrite(report.stats(), written, o.precision);
        t.stop();
        report.addOutput("mesh", o.mesh,
                         cat(m.vertexCount(), " vertices, ", m.triangleCount(), " triangles, ",
                             m.materials.size(), " materials"));
      }
      if (!o.preview.empty()) {
        StageTimer t(&report.stats(), "preview");
        renderPlantPicture(std::move(plant.mesh), o.file, picture, o.preview, meta, report.outputs(),
                           &report.stats(), progress2.get());
        t.stop();
        report.addOutput("image", o.preview,
                         cat(picture.width, "x", picture.height, ", ", picture.spp, " spp"), picture.width,
                         picture.height);
      }
    }
  }
  report.finish(total.seconds());
  return 0;
}

// "file:line:col: warning: message" as {file, line, column, message}.
nlohmann::ordered_json finding(const std::string& w) {
  nlohmann::ordered_json f;
  const std::size_t at = w.find(": warning: ");
  std::string where = at == std::string::npos ? "" : w.substr(0, at);
  int numbers[2] = {0, 0};
  for (int k = 1; k >= 0; --k) {
    const std::size_t colon = where.rfind(':');
    if (colon == std::string::npos) break;
    const std::string n = where.substr(colon + 1);
    if (n.empty() || n.find_first_not_of("0123456789") != std::string::npos || n.size() > 9) break;
    numbers[k] = std::stoi(n);
    where.resize(colon);
  }
  f["file"] = where;
  f["line"] = numbers[0];
  f["column"] = numbers[1];
  f["message"] = at == std::string::npos ? w : w.substr(at + 11);
  return f;
}

int runCheck(CheckOptions& o) {
  applyCommonOptions(o.common);
  Timer total;
  const lsystem::Grammar g = lsystem::loadGrammar(o.file);
  const auto warnings = lsystem::lint(g);
  // The findings are the data: on stdout as text, or in the JSON object.
  const bool jsonOnStdout = o.common.json && o.common.jsonFile.empty();
  if (!jsonOnStdout)
    for (const std::string& w : warnings) std::cout << w << "\n";
  checkStdout();
  CommonOptions quiet = o.common;
  quiet.quiet = true;  // the summary is the findings themselves
  Report report("lsystem check", quiet);
  report.parameters()["grammar"] = o.file;
  report.parameters()["strict"] = o.strict;
  auto& findings = report.results()["findings"] = nlohmann::ordered_json::array();
  for (const std::string& w : warnings) findings.push_back(finding(w));
  report.stats().addCount("findings", std::int64_t(warnings.size()));
  report.finish(total.seconds());
  if (warnings.empty() && !o.common.quiet) std::cerr << o.file << ": no problems found\n";
  return o.strict && !warnings.empty() ? 1 : 0;
}

}  // namespace

Verb registerLsystem(CLI::App& app) {
  auto options = std::make_shared<LsystemOptions>();
  auto checkOptions = std::make_shared<CheckOptions>();
  CLI::App* cmd = app.add_subcommand("lsystem", "L-system grammars: derive, emit, lint");
  LsystemOptions& o = *options;
  cmd->add_option("file", o.file, "Grammar file (.lsys)")->required();
  cmd->add_option("-n,--iterations", o.iterations, "Derivation steps (overrides 'iterations:')");
  cmd->add_option("--seed", o.seed, "Seed for stochastic rules and rand()/nrand() (overrides 'seed:')");
  cmd->add_option("--emit", o.emit,
                  "Write the derived string to stdout: string, interpreted (after interpret: rules), none")
      ->capture_default_str()
      ->check(CLI::IsMember({"string", "interpreted", "none"}));
  cmd->add_option("--trace", o.trace, "Print the axiom and the first N steps on stderr")
      ->capture_default_str();
  cmd->add_option("--max-modules", o.maxModules,
                  "Refuse a step that would produce more modules (checked before allocating)")
      ->capture_default_str();
  cmd->add_option("--mesh", o.mesh,
                  "Write the plant mesh: .obj (+ .mtl), .ply (vertex colours), .stl, .off, .glb (materials)");
  addMeshPrecisionOption(*cmd, o.precision);
  cmd->add_option("--svg", o.svg, "Write the 2D drawing (the XY plane) as SVG");
  cmd->add_option("--sides", o.sides, "Sides of the branch tubes, 3 … 256 (default: 'sides:' or 8)");
  cmd->add_option("--parts", o.parts, "What the mesh contains: tubes, polygons, surfaces (comma-separated)")
      ->capture_default_str();
  cmd->add_option("--preview", o.preview,
                  "Render the plant as 'proc preview' frames it: .png, .exr or .tif (no second derivation)");
  cmd->add_option("--preview-size", o.previewSize, "Size of --preview and --trace-images pictures, WxH")
      ->capture_default_str();
  cmd->add_option("--trace-images", o.traceImages,
                  "Folder for one picture per derivation step: step-000.png (the axiom) … step-N.png");
  cmd->add_flag("--watch", o.watch,
                "Derive and write again whenever the grammar changes (inotify); a bad edit prints its error "
                "and keeps the last good outputs; Ctrl-C ends");
  cmd->add_option("--watch-runs", o.watchRuns, "Stop --watch after N runs")->group("");
  addCommonOptions(*cmd, o.common);
  addOutputOptions(*cmd, o.common);
  cmd->footer(kFooter);
  // `proc lsystem check FILE` (a subcommand, so `check` is not read as a file name).
  CLI::App* check = cmd->add_subcommand(
      "check", "Lint a grammar: rules that never apply, weights, contexts, unused symbols");
  check->add_option("file", checkOptions->file, "Grammar file")->required();
  check->add_flag("--strict", checkOptions->strict, "Exit 1 when there are warnings");
  addCommonOptions(*check, checkOptions->common);
  cmd->require_subcommand(0, 1);
  // The positional FILE of `lsystem` is required only without `check`.
  cmd->get_option("file")->required(false);
  return {cmd, [options, checkOptions, check] {
            if (check->parsed()) return runCheck(*checkOptions);
            if (options->file.empty()) throw Error(ErrorKind::kUsage, "lsystem: a grammar FILE is required");
            if (options->watch)
              return watchLoop(
                  "proc lsystem", [options] { return runDerive(*options); },
                  [options] { return std::vector<std::string>{options->file}; }, options->watchRuns);
            return runDerive(*options);
          }};
}

}  // namespace proc::cli
