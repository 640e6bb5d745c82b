// proc terrain: fractal terrain → height map, normal/bump/slope/curvature
// maps and a mesh (full resolution, or adaptive to a vertical tolerance or a triangle count).
#include <algorithm>
#include <cmath>
#include <optional>

#include "proc/core/error.hpp"
#include "proc/core/memory.hpp"
#include "proc/core/parallel.hpp"
#include "proc/io/height_map.hpp"
#include "proc/io/image.hpp"
#include "proc/io/mesh_io.hpp"
#include "proc/maps/height_maps.hpp"
#include "proc/mesh/decimate.hpp"  // measureVerticalError
#include "proc/mesh/heightfield_mesh.hpp"
#include "proc/mesh/terrain_mesh.hpp"
#include "proc/terrain/analysis.hpp"
#include "proc/terrain/diamond_square.hpp"
#include "structure_function_report.hpp"
#include "terrain_options.hpp"
#include "verbs.hpp"

namespace proc::cli {

namespace {

constexpr std::int64_t kMaxSide = (std::int64_t{1} << 30) + 1;

mesh::TerrainMeshOptions terrainMeshOptions(const TerrainOptions& o) {
  mesh::TerrainMeshOptions m;
  m.heightScale = o.heightScale;
  m.tolerance = o.decimate.value_or(0.0);
  m.triangles = o.triangles.value_or(0);
  return m;
}

io::PixelType integerType(int bits) {
  return bits == 8 ? io::PixelType::kUInt8 : bits == 32 ? io::PixelType::kFloat : io::PixelType::kUInt16;
}

// --bits 16 given with an EXR output: half floats (float unless asked).
bool exrHalf(const TerrainOptions& o) { return o.bitsOption && o.bitsOption->count() > 0 && o.bits == 16; }

io::HeightMapWriteOptions mapOptions(const TerrainOptions& o, std::optional<std::pair<float, float>> range,
                                     bool normaliseFloat = false) {
  io::HeightMapWriteOptions w;
  w.bits = o.bits;
  w.exrHalf = exrHalf(o);
  w.rawFlip = o.rawFlip;
  if (range) w.range = std::pair<double, double>(range->first, range->second);
  w.normaliseFloat = normaliseFloat;
  return w;
}

int run(TerrainOptions& o) {
  Timer total;
  applyCommonOptions(o.common);
  Report report("terrain", o.common);

  // ---- plan: everything is checked before any work ----
  const auto [sizeW, sizeH] = parseSize(o.size, "--size", 3, kMaxSide);
  terrain::TerrainParams p;
  p.method = *terrain::parseMethod(o.method);
  p.hurst = o.roughness;
  p.amplitude = o.amplitude;
  p.cellSpacing = o.cellSize;
  p.seed = parseSeed(o.seed);
  p.wrap = o.wrap;
  const std::int64_t side = std::max(sizeW, sizeH);
  // A periodic world of period 2^n is written as 2^n samples (tiles by
  // repetition) or 2^n + 1 (first row/column repeated at the end).
  p.latticeLog2 = terrain::coveringLatticeLog2(side, o.wrap && (side & (side - 1)) == 0);
  const std::int64_t lattice = std::int64_t{1} << p.latticeLog2;
  if (o.wrap && (sizeW != sizeH || (sizeW != lattice && sizeW != lattice + 1)))
    throw Error(ErrorKind::kUsage,
                cat("--wrap: the size must be square, 2^n or 2^n+1 (the period is 2^n); got ", sizeW, "x",
                    sizeH, ", try ", lattice, " or ", lattice + 1));
  if (!o.corners.empty()) {
    const auto c = parseNumbers(o.corners, "--corners", 4);
    p.corners = std::array<double, 4>{c[0], c[1], c[2], c[3]};
  }
  terrain::Window window{0, 0, sizeW, sizeH};
  if (!o.window.empty()) {
    const auto w = parseIntegers(o.window, "--window", 4);
    if (w[2] < 1 || w[3] < 1 || w[2] > kMaxSide || w[3] > kMaxSide)
      throw Error(ErrorKind::kUsage, cat("--window: width and height must be 1 … ", kMaxSide));
    window = {w[0], w[1], w[2], w[3]};
  }
  terrain::validate(p, window);
  for (const std::string& path : {o.height, o.normal, o.bump, o.slope, o.curvature}) {
    if (path.empty()) continue;
    if (o.bits == 32 && io::imageFormatFromPath(path) == io::ImageFormat::kPng)
      throw Error(ErrorKind::kUsage, cat(path, ": PNG holds 8 or 16 bits; --bits 32 needs .tif or .exr"));
    if (o.bits == 8 && o.bitsOption && o.bitsOption->count() > 0 &&
        io::imageFormatFromPath(path) == io::ImageFormat::kExr)
      throw Error(ErrorKind::kUsage,
                  cat(path, ": EXR holds half (--bits 16) or float (--bits 32), not 8 bits"));
  }
  if (!(o.heightScale > 0 && std::isfinite(o.heightScale)))
    throw Error(ErrorKind::kUsage, "--height-scale must be a positive finite number");
  if (o.decimate && o.mesh.empty()) throw Error(ErrorKind::kUsage, "--decimate needs --mesh");
  if (o.decimate && !(*o.decimate >= 0 && std::isfinite(*o.decimate)))
    throw Error(ErrorKind::kUsage, "--decimate: the tolerance must be a finite number >= 0");
  if (o.triangles && o.mesh.empty()) throw Error(ErrorKind::kUsage, "--triangles needs --mesh");
  if (o.triangles && o.decimate)
    throw Error(ErrorKind::kUsage, "--triangles and --decimate both set the mesh's size: give one");
  if (o.triangles && *o.triangles < 2)
    throw Error(ErrorKind::kUsage, "--triangles: the count must be at least 2");
  const bool adaptive = o.decimate || o.triangles;
  std::optional<std::pair<float, float>> fixedRange;
  if (!o.heightRange.empty()) {
    const auto r = parseNumbers(o.heightRange, "--height-range", 2);
    if (!(r[1] > r[0])) throw Error(ErrorKind::kUsage, "--height-range: HI must be greater than LO");
    fixedRange = std::pair<float, float>(float(r[0]), float(r[1]));
  }
  const std::vector<OutputPlan> outputs = {{"height", o.height},       {"normal", o.normal},
                                           {"bump", o.bump},           {"slope", o.slope},
                                           {"curvature", o.curvature}, {"mesh", o.mesh}};
  checkOutputs(outputs, {}, &o.common);
  const bool anyOutput =
      std::any_of(outputs.begin(), outputs.end(), [](const OutputPlan& x) { return !x.path.empty(); });
  if (!anyOutput && !o.analyze && !o.common.json)
    report.note("no output requested (use -o/--height, --normal, --bump, --slope, --curvature or --mesh)");

  // Peak memory: the height grid stays; each output stage comes and goes.
  // A stage that writes an image holds what it computed, writeHeightMap's
  // copy and the encoder's buffers (OpenEXR's grow with the width).
  const std::uint64_t samples = mulSat(std::uint64_t(window.width), std::uint64_t(window.height));
  const std::uint64_t heightBytes = mulSat(samples, sizeof(float));
  auto writerBytes = [&](const std::string& path, int channels) -> std::uint64_t {
    const auto format = io::imageFormatFromPath(path);
    if (!format) return 0;
    const io::PixelType type = *format == io::ImageFormat::kExr
                                   ? (exrHalf(o) ? io::PixelType::kHalf : io::PixelType::kFloat)
                               : o.bits == 32 ? io::PixelType::kFloat
                                              : integerType(o.bits);
    return io::imageWriteBytes(*format, window.width, window.height, channels, type);
  };
  std::uint64_t stage = terrain::estimateMemory(p, window);
  if (!o.normal.empty()) {
    stage = std::max(stage, addSat(heightBytes, mulSat(samples, 12 + 12 + 6)));
    stage = std::max(stage, addSat(addSat(heightBytes, mulSat(samples, 12)), writerBytes(o.normal, 3)));
  }
  for (const std::string& path : {o.height, o.bump, o.slope, o.curvature})
    if (!path.empty())
      stage = std::max(stage, addSat(addSat(heightBytes, mulSat(samples, 4 + 4)), writerBytes(path, 1)));
  if (!o.mesh.empty()) {
    mesh::HeightfieldMeshOptions mo;
    mo.heightScale = o.heightScale;
    const std::uint64_t tris = 2 * std::uint64_t(std::max<std::int64_t>(window.width - 1, 0)) *
                               std::uint64_t(std::max<std::int64_t>(window.height - 1, 0));
    const auto meshFormat = io::meshFormatFromPath(o.mesh);
    std::uint64_t meshStage = 0;
    if (adaptive) {
      meshStage = mesh::terrainMeshBytes(window.width, window.height, terrainMeshOptions(o));
    } else {
      meshStage = mesh::heightfieldMeshBytes(window.width, window.height, mo);
      if (meshFormat == io::MeshFormat::kGlb) io::checkGlbSize(samples, tris, true, true, false);
    }
    // The writer's buffers (a GLB's binary chunk twice): at most those of
    // the undecimated mesh.
    if (meshFormat)
      meshStage = addSat(meshStage, io::meshWriteBytes(*meshFormat, samples, tris, true, true, false));
    stage = std::max(stage, addSat(heightBytes, meshStage));
  }
  checkMemory(stage, cat("terrain ", window.width, "x", window.height, " with the requested outputs"));

  const bool cropped = o.window.empty() && (sizeW != lattice + (o.wrap ? 0 : 1) || sizeH != sizeW);
  if (cropped && !o.wrap)
    report.note(cat(sizeW, "x", sizeH, " is not 2^n+1: generated on the ", lattice + 1,
                    "-sample lattice and cropped"));

  auto& params = report.parameters();
  params["method"] = std::string(terrain::methodName(p.method));
  params["size"] = {sizeW, sizeH};
  params["lattice"] = lattice;
  params["window"] = {window.x0, window.y0, window.width, window.height};
  params["roughness"] = p.hurst;
  params["amplitude"] = p.amplitude;
  params["cell_size"] = p.cellSpacing;
  params["seed"] = std::to_string(p.seed);
  params["wrap"] = p.wrap;
  params["height_scale"] = o.heightScale;
  if (o.decimate) params["decimate"] = *o.decimate;
  if (o.triangles) params["triangles"] = *o.triangles;

  io::Metadata meta = baseMetadata("terrain");
  meta.emplace_back("proc:method", std::string(terrain::methodName(p.method)));
  meta.emplace_back("proc:seed", std::to_string(p.seed));
  meta.emplace_back("proc:roughness", shortest(p.hurst));
  meta.emplace_back("proc:amplitude", shortest(p.amplitude));
  meta.emplace_back("proc:cell_size", shortest(p.cellSpacing));
  meta.emplace_back("proc:lattice", std::to_string(lattice));
  meta.emplace_back("proc:window", cat(window.x0, ",", window.y0, ",", window.width, ",", window.height));
  meta.emplace_back("proc:wrap", p.wrap ? "true" : "false");
  meta.emplace_back("proc:height_scale", shortest(o.heightScale));

  // ---- run ----
  auto progress = makeProgressSink(o.common);
  Stats& stats = report.stats();
  withThreads(o.common.threads, [&] {
    Grid<float> height = terrain::generate(p, window, &stats, progress.get());
    const auto [lo, hi] = maps::heightRange(height);
    stats.setMetric("height_min", lo, "world units");
    stats.setMetric("height_max", hi, "world units");
    // Both methods are fBm by construction (σ(d) ∝ d^H per level).
    reportStructureFunction(report, o.common, height, p.hurst);
    const std::pair<float, float> range = fixedRange.value_or(std::pair<float, float>(lo, hi));
    if (fixedRange) {
      stats.setCount("height_clipped", maps::countOutside(height, range.first, range.second));
    }
    maps::DerivativeOptions deriv;
    deriv.heightScale = o.heightScale;
    deriv.border = p.wrap ? maps::Border::kWrap : maps::Border::kClamp;

    if (!o.height.empty()) {
      StageTimer t(&stats, "write height");
      auto m = meta;
      m.emplace_back("proc:kind", "height");
      report.addOutput(
          "height", o.height,
          io::writeHeightMap(o.height, height, m, mapOptions(o, range), progress.get(), report.outputs()),
          height.width(), height.height());
    }
    if (!o.bump.empty()) {
      StageTimer t(&stats, "write bump");
      auto m = meta;
      m.emplace_back("proc:kind", "bump");
      report.addOutput(
          "bump", o.bump,
          io::writeHeightMap(o.bump, height, m, mapOptions(o, range, true), progress.get(), report.outputs()),
          height.width(), height.height());
    }
    if (!o.normal.empty()) {
      StageTimer t(&stats, "normal map");
      maps::NormalMapOptions no;
      static_cast<maps::DerivativeOptions&>(no) = deriv;
      no.convention =
          o.convention == "directx" ? maps::NormalConvention::kDirectX : maps::NormalConvention::kOpenGL;
      io::Image image;
      image.width = height.width();
      image.height = height.height();
      image.channels = 3;
      image.pixels = maps::encodeNormals(maps::normalMap(height, no));
      image.metadata = meta;
      image.metadata.emplace_back("proc:kind", "normal");
      image.metadata.emplace_back("proc:normal_convention", std::string(maps::conventionName(no.convention)));
      image.metadata.emplace_back("proc:normal_encoding", "(n+1)/2 linear");
      const auto format = *io::imageFormatFromPath(o.normal);
      if (format == io::ImageFormat::kRaw16)
        throw Error(ErrorKind::kUsage, "--normal: RAW holds one channel; use .png, .exr or .tif");
      const bool exr = format == io::ImageFormat::kExr;
      const io::PixelType type =
          exr ? (exrHalf(o) ? io::PixelType::kHalf : io::PixelType::kFloat) : integerType(o.bits);
      io::writeImage(o.normal, image, type, progress.get(), report.outputs());
      report.addOutput("normal", o.normal,
                       cat(maps::conventionName(no.convention), ", ",
                           exr ? (exrHalf(o) ? "half" : "float") : cat(o.bits, "-bit")),
                       image.width, image.height);
    }
    if (!o.slope.empty()) {
      StageTimer t(&stats, "slope map");
      Grid<float> slope = maps::slopeMap(height, deriv);
      auto m = meta;
      m.emplace_back("proc:kind", "slope");
      const auto slopeFormat = *io::imageFormatFromPath(o.slope);
      const bool floating =
          slopeFormat == io::ImageFormat::kExr || (slopeFormat == io::ImageFormat::kTiff && o.bits == 32);
      m.emplace_back("proc:unit", floating ? "degrees" : "degrees/90");
      report.addOutput(
          "slope", o.slope,
          io::writeHeightMap(o.slope, slope, m,
                             mapOptions(o, floating ? std::nullopt : std::optional(std::pair(0.0f, 90.0f))),
                             progress.get(), report.outputs()),
          slope.width(), slope.height());
    }
    if (!o.curvature.empty()) {
      StageTimer t(&stats, "curvature map");
      Grid<float> curvature = maps::curvatureMap(height, deriv);
      const auto [clo, chi] = maps::heightRange(curvature);
      const float bound = std::max(std::fabs(clo), std::fabs(chi));
      auto m = meta;
      m.emplace_back("proc:kind", "curvature");
      m.emplace_back("proc:unit", "1/world units");
      report.addOutput(
          "curvature", o.curvature,
          io::writeHeightMap(o.curvature, curvature, m,
                             mapOptions(o, std::pair(-std::max(bound, 1e-30f), std::max(bound, 1e-30f))),
                             progress.get(), report.outputs()),
          curvature.width(), curvature.height());
    }
    if (!o.mesh.empty()) {
      mesh::TriMesh tri;
      if (adaptive) {
        tri = mesh::meshTerrain(height, terrainMeshOptions(o), &stats, progress.get()).mesh;
        // Measured again, independently of the mesher, over every grid point.
        StageTimer t(&stats, "measure error");
        const mesh::VerticalError err = mesh::measureVerticalError(height, o.heightScale, tri);
        stats.setMetric("decimate.max_vertical_error", err.max, "world units");
        stats.setMetric("decimate.rms_vertical_error", err.rms, "world units");
        stats.setCount("decimate.uncovered_points", err.uncovered);
        if (io::meshFormatFromPath(o.mesh) == io::MeshFormat::kGlb)
          io::checkGlbSize(tri.vertexCount(), tri.triangleCount(), true, true, false);
      } else {
        mesh::HeightfieldMeshOptions mo;
        mo.heightScale = o.heightScale;
        tri = mesh::heightfieldToMesh(height, mo, &stats);
      }
      StageTimer t(&stats, "write mesh");
      io::Metadata m = meta;
      if (o.decimate) m.emplace_back("proc:decimate", shortest(*o.decimate));
      if (o.triangles) m.emplace_back("proc:triangles", cat(*o.triangles));
      io::MeshWriteResult written;
      io::writeMesh(o.mesh, tri, m, progress.get(), report.outputs(), {o.precision}, &written);
      reportMeshWrite(stats, written, o.precision);
      report.addOutput("mesh", o.mesh,
                       cat(tri.vertexCount(), " vertices, ", tri.triangleCount(), " triangles"));
    }
    if (o.analyze) {
      StageTimer t(&stats, "analyze");
      const std::int64_t n = std::min(height.width(), height.height());
      if (n < 64) {
        report.note("--analyze needs at least 64x64 samples");
      } else {
        stats.setMetric("hurst.requested", p.hurst);
        stats.setMetric("hurst.structure_function", terrain::hurstFromStructureFunction(height, 2, n / 16));
        std::int64_t m = 1;
        while (m * 2 <= n) m *= 2;
        stats.setMetric("hurst.spectrum", terrain::hurstFromSpectrum(height, 8, double(m) / 8));
        stats.setMetric("crease_score", terrain::creaseScore(height, window.x0, window.y0));
      }
    }
  });
  report.finish(total.seconds());
  return 0;
}

}  // namespace

Verb registerTerrain(CLI::App& app) {
  auto options = std::make_shared<TerrainOptions>();
  CLI::App* cmd = app.add_subcommand("terrain", "Fractal terrain: height, normal, bump maps and meshes");
  addTerrainOptions(*cmd, *options);
  cmd->footer(kTerrainFooter);
  return {cmd, [options] { return run(*options); }};
}

}  // namespace proc::cli
