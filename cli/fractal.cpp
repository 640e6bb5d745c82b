// proc fractal: escape-time fractals (Mandelbrot, Julia, Multibrot, Burning
// Ship, Newton basins) as colour images and raw iteration counts.
#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <sstream>
#include <tuple>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "common.hpp"
#include "proc/core/color.hpp"
#include "proc/core/error.hpp"
#include "proc/core/format.hpp"
#include "proc/core/parallel.hpp"
#include "proc/fractal/escape.hpp"
#include "proc/fractal/geometric.hpp"
#include "proc/fractal/ifs.hpp"
#include "proc/fractal/stochastic.hpp"
#include "proc/terrain/fractal_terrain.hpp"
#include "proc/io/mesh_io.hpp"
#include "proc/mesh/polygon.hpp"
#include "proc/io/svg.hpp"
#include "proc/io/image.hpp"
#include "proc/noise/texture.hpp"
#include "verbs.hpp"

namespace proc::cli {

namespace {

struct FractalOptions {
  std::string kind;
  std::string center = "-0.5,0";
  std::string radius = "1.25";
  int iterations = 1000;
  std::string size = "1280x720";
  std::string out, iterationsOut;
  std::string julia = "-0.8,0.156";
  int power = 3;
  std::string poly = "1,0,0,-1";
  std::string ramp = "fire";
  std::string colouring = "smooth";
  int spp = 1;
  int level = 4;
  std::string file;
  std::int64_t points = 2000000;
  int burnIn = 100;
  int depth = 0;
  std::string seed = "1";
  double hurst = 0.8;
  std::string mesh, svg;
  bool noInterior = false;
  bool guess = false;
  CommonOptions common;
};

std::pair<std::string, std::string> splitComplex(const std::string& text, const char* flag) {
  const auto comma = text.find(',');
  if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos)
    throw Error(ErrorKind::kUsage, cat(flag, " ", text, ": expected RE,IM"));
  return {text.substr(0, comma), text.substr(comma + 1)};
}

// Colour of one sample: linear RGB.
enum class Colouring { kSmooth, kHistogram, kDistance };

vec3 shadeSample(const fractal::EscapeImage& img, std::int64_t i, std::int64_t j, const noise::Ramp& ramp,
                 Colouring colouring, const std::vector<float>& cdf, int maxIterations) {
  const float n = img.count(i, j);
  if (!img.root.empty()) {
    const std::uint8_t r = img.root(i, j);
    if (r == 255) return vec3(0.0f);
    const double t = (double(r) + 0.5) / double(std::max<std::size_t>(img.roots.size(), 1));
    const float shade = float(std::exp(-0.08 * double(n)));
    return ramp.at(t) * (0.25f + 0.75f * shade);
  }
  if (n < 0) return vec3(0.0f);
  if (colouring == Colouring::kHistogram) return ramp.at(cdf[std::size_t(std::clamp<int>(int(n), 0, maxIterations))]);
  if (colouring == Colouring::kDistance) {
    const float d = img.distance(i, j);
    return ramp.at(std::clamp(std::pow(double(std::max(d, 0.0f)) / 4.0, 0.35), 0.0, 1.0));
  }
  const double nu = img.smooth.empty() ? double(n) : double(img.smooth(i, j));
  double t = std::log1p(std::max(nu, 0.0)) * 0.45;
  t -= std::floor(t);
  return ramp.at(1.0 - std::abs(2.0 * t - 1.0));
}

const std::vector<std::string> kGeometric = {"koch", "snowflake", "dragon", "levy", "sierpinski", "carpet",
                                             "cantor", "menger", "sierpinski-tetrahedron"};

// Geometric fractals: SVG drawings, PNG rasters, meshes.
int runGeometric(FractalOptions& o) {
  Timer total;
  applyCommonOptions(o.common);
  const bool solid = o.kind == "menger" || o.kind == "sierpinski-tetrahedron";
  std::vector<OutputPlan> plan;
  if (!o.svg.empty()) plan.push_back({"svg", o.svg});
  if (!o.out.empty()) plan.push_back({"image", o.out});
  if (!o.mesh.empty()) plan.push_back({"mesh", o.mesh});
  if (plan.empty())
    throw Error(ErrorKind::kUsage, solid ? "nothing to write: give --mesh FILE" : "nothing to write: give --svg FILE and/or -o IMAGE");
  if (solid && (!o.svg.empty() || !o.out.empty()))
    throw Error(ErrorKind::kUsage, cat(o.kind, " is a solid: write it with --mesh (render it with proc preview)"));
  if (!solid && !o.mesh.empty() && o.kind != "snowflake")
    throw Error(ErrorKind::kUsage, cat(o.kind, " is drawn, not meshed: use --svg or -o (snowflake extrudes with --mesh)"));
  checkOutputs(plan);
  Report report("fractal", o.common);
  report.parameters()["kind"] = o.kind;
  report.parameters()["level"] = o.level;
  Stats& stats = report.stats();
  io::Metadata meta = baseMetadata("fractal");
  meta.emplace_back("proc:fractal", o.kind);
  meta.emplace_back("proc:level", std::to_string(o.level));
  if (solid) {
    mesh::TriMesh m = o.kind == "menger" ? fractal::mengerSponge(o.level, &stats) : fractal::sierpinskiTetrahedron(o.level, &stats);
    StageTimer t(&stats, "write mesh");
    io::writeMesh(o.mesh, m, meta);
    t.stop();
    report.addOutput("mesh", o.mesh, cat(m.triangleCount(), " triangles, ", m.vertexCount(), " vertices"));
    report.results()["triangles"] = m.triangleCount();
    report.results()["vertices"] = m.vertexCount();
    report.finish(total.seconds());
    return 0;
  }
  if (!o.mesh.empty()) {
    // The snowflake's outline extruded into a solid tile (height 0.1 of its side).
    mesh::TriMesh m = mesh::extrudePolygon(fractal::kochSnowflake(o.level), 0.1);
    StageTimer t(&stats, "write mesh");
    io::writeMesh(o.mesh, m, meta);
    t.stop();
    report.addOutput("mesh", o.mesh, cat(m.triangleCount(), " triangles"));
    report.results()["triangles"] = m.triangleCount();
    if (o.svg.empty() && o.out.empty()) {
      report.finish(total.seconds());
      return 0;
    }
  }
  std::vector<io::SvgPath> paths;
  std::vector<dvec2> points;  // for box counting
  auto polyline = [&](std::vector<dvec2> line) {
    points = fractal::samplePolyline(line, 2);
    io::SvgPath p;
    p.points = std::move(line);
    paths.push_back(std::move(p));
  };
  auto polygons = [&](const auto& shapes) {
    for (const auto& sh : shapes) {
      io::SvgPath p;
      p.filled = true;
      if constexpr (std::tuple_size_v<std::decay_t<decltype(sh)>> == 3) {
        p.points = {sh[0], sh[1], sh[2]};
      } else {
        p.points = {sh[0], {sh[1].x, sh[0].y}, sh[1], {sh[0].x, sh[1].y}};
      }
      for (const dvec2& q : p.points) points.push_back(q);
      paths.push_back(std::move(p));
    }
  };
  if (o.kind == "koch") polyline(fractal::kochCurve(o.level));
  else if (o.kind == "snowflake") polyline(fractal::kochSnowflake(o.level));
  else if (o.kind == "dragon") polyline(fractal::heighwayDragon(o.level));
  else if (o.kind == "levy") polyline(fractal::levyCurve(o.level));
  else if (o.kind == "sierpinski") polygons(fractal::sierpinskiTriangle(o.level));
  else if (o.kind == "carpet") polygons(fractal::sierpinskiCarpet(o.level));
  else polygons(fractal::cantorDust(o.level));
  if (!o.svg.empty()) {
    StageTimer t(&stats, "write svg");
    io::writeSvg(o.svg, paths, {}, meta);
    report.addOutput("svg", o.svg, cat(paths.size(), " paths"));
  }
  if (!o.out.empty()) {
    // A raster of the shapes' sample points (curves) or corners (tiles).
    const auto wh = parseSize(o.size, "--size", 1, 16384);
    const std::int64_t w = wh.first, h = wh.second;
    dvec2 lo = points[0], hi = points[0];
    for (const dvec2& q : points) lo = glm::min(lo, q), hi = glm::max(hi, q);
    const double scale = 0.96 * std::min(double(w) / std::max(hi.x - lo.x, 1e-300), double(h) / std::max(hi.y - lo.y, 1e-300));
    io::Image img;
    img.width = w, img.height = h, img.channels = 1, img.colorSpace = "sRGB";
    img.pixels.assign(std::size_t(w * h), 1.0f);
    const dvec2 mid = (lo + hi) / 2.0;
    auto plot = [&](dvec2 q) {
      const auto x = std::int64_t(std::floor(double(w) / 2 + (q.x - mid.x) * scale));
      const auto y = std::int64_t(std::floor(double(h) / 2 - (q.y - mid.y) * scale));
      if (x >= 0 && y >= 0 && x < w && y < h) img.pixels[std::size_t(y * w + x)] = 0.0f;
    };
    for (const io::SvgPath& p : paths) {
      if (p.filled) {
        // Fill by sampling the shape's bounding box in pixel steps.
        dvec2 a = p.points[0], b = p.points[0];
        for (const dvec2& q : p.points) a = glm::min(a, q), b = glm::max(b, q);
        const double step = 0.5 / scale;
        for (double yy = a.y; yy <= b.y; yy += step)
          for (double xx = a.x; xx <= b.x; xx += step) {
            bool inside = true;
            for (std::size_t k = 0; k < p.points.size(); ++k) {
              const dvec2 e = p.points[(k + 1) % p.points.size()] - p.points[k], r = dvec2(xx, yy) - p.points[k];
              inside &= e.x * r.y - e.y * r.x >= -1e-12;
            }
            if (inside) plot({xx, yy});
          }
      } else {
        for (std::size_t k = 0; k + 1 < p.points.size(); ++k) {
          const dvec2 a = p.points[k], b = p.points[k + 1];
          const int n = std::max(1, int(glm::length(b - a) * scale * 2));
          for (int s = 0; s <= n; ++s) plot(a + (b - a) * (double(s) / n));
        }
      }
    }
    StageTimer t(&stats, "write image");
    img.metadata = meta;
    io::writeImage(o.out, img, io::PixelType::kUInt8);
    report.addOutput("image", o.out, cat(w, "x", h), w, h);
  }
  // Box-counting dimension at the finest scales the level resolves, beside
  // the similarity dimension it estimates: the drawing's own accuracy check.
  {
    const bool binary = o.kind == "sierpinski" || o.kind == "dragon" || o.kind == "levy";
    const int base = binary ? 2 : 3;
    const int kMax = (o.kind == "dragon" || o.kind == "levy") ? o.level / 2 : o.level;
    const double reference = o.kind == "sierpinski" ? std::log(3.0) / std::log(2.0)
                             : o.kind == "carpet"   ? std::log(8.0) / std::log(3.0)
                             : (o.kind == "dragon" || o.kind == "levy") ? 2.0
                                                                         : std::log(4.0) / std::log(3.0);
    if (kMax >= 2) {
      const double d = fractal::boxCountingDimension(points, base, std::max(1, kMax - 3), kMax).dimension;
      report.results()["box_counting_dimension"] = d;
      report.results()["similarity_dimension"] = reference;
      stats.setMetric("dimension_error", d - reference, "box counting minus similarity dimension");
    }
  }
  report.results()["paths"] = paths.size();
  report.finish(total.seconds());
  return 0;
}

// IFS: the chaos game's log-density image, or the deterministic iteration.
int runIfs(FractalOptions& o) {
  Timer total;
  applyCommonOptions(o.common);
  if (o.file.empty()) throw Error(ErrorKind::kUsage, "ifs needs --file FILE.ifs (see grammars/ifs/)");
  if (o.out.empty()) throw Error(ErrorKind::kUsage, "nothing to write: give -o IMAGE");
  checkOutputs({{"image", o.out}});
  const fractal::Ifs ifs = fractal::loadIfs(o.file);
  for (const std::string& w : ifs.warnings) std::cerr << w << "\n";
  const auto wh = parseSize(o.size, "--size", 1, 65536);
    const std::int64_t w = wh.first, h = wh.second;
  Report report("fractal", o.common);
  report.parameters()["kind"] = "ifs";
  report.parameters()["file"] = o.file;
  Stats& stats = report.stats();
  std::optional<noise::Ramp> ramp = noise::Ramp::named(o.ramp);
  if (!ramp) ramp = noise::Ramp::parse(o.ramp);
  Grid<float> density;
  if (o.depth > 0) {
    StageTimer t(&stats, "iterate");
    const auto pts = fractal::iterateSeedSet(ifs, o.depth);
    dvec2 lo = pts[0], hi = pts[0];
    for (const dvec2& q : pts) lo = glm::min(lo, q), hi = glm::max(hi, q);
    const double scale = std::min(double(w) / std::max(hi.x - lo.x, 1e-300), double(h) / std::max(hi.y - lo.y, 1e-300)) / 1.04;
    const dvec2 mid = (lo + hi) / 2.0;
    density = Grid<float>(w, h, 0.0f, 1.0);
    for (const dvec2& q : pts) {
      const auto x = std::int64_t(double(w) / 2 + (q.x - mid.x) * scale), y = std::int64_t(double(h) / 2 - (q.y - mid.y) * scale);
      if (x >= 0 && y >= 0 && x < w && y < h) density(x, y) = 1.0f;
    }
    report.results()["points"] = pts.size();
    report.results()["box_counting_dimension"] =
        fractal::boxCountingDimension(pts, 2, 2, std::max(3, int(std::log2(double(pts.size())) / 2))).dimension;
  } else {
    fractal::ChaosOptions co;
    co.points = o.points;
    co.burnIn = o.burnIn;
    co.seed = parseSeed(o.seed);
    co.width = w, co.height = h;
    auto progress = makeProgressSink(o.common);
    fractal::Density d;
    withThreads(o.common.threads, [&] { d = fractal::chaosGame(ifs, co, &stats, progress.get()); });
    density = std::move(d.density);
    report.results()["bounds"] = {d.orbitLo.x, d.orbitLo.y, d.orbitHi.x, d.orbitHi.y};
    report.results()["max_density"] = d.maxCount;
  }
  io::Image img;
  img.width = w, img.height = h, img.channels = 3, img.colorSpace = "sRGB";
  img.pixels.resize(std::size_t(w * h * 3));
  for (std::int64_t i = 0; i < w * h; ++i) {
    const vec3 c = ramp->at(double(density.data()[i]));
    for (int k = 0; k < 3; ++k) img.pixels[std::size_t(i * 3 + k)] = linearToSrgb(c[k]);
  }
  img.metadata = baseMetadata("fractal");
  img.metadata.emplace_back("proc:ifs", o.file);
  StageTimer t(&stats, "write image");
  io::writeImage(o.out, img, io::PixelType::kUInt8);
  t.stop();
  report.addOutput("image", o.out, cat(w, "x", h, o.depth > 0 ? ", deterministic" : ", chaos game log density"), w, h);
  report.finish(total.seconds());
  return 0;
}

// Stochastic fractals: plasma (diamond-square through a ramp), fBm clouds,
// coastlines (SVG), flames, diffusion-limited aggregation.
int runStochastic(FractalOptions& o) {
  Timer total;
  applyCommonOptions(o.common);
  const auto wh = parseSize(o.size, "--size", 1, 16384);
  const std::int64_t w = wh.first, h = wh.second;
  std::vector<OutputPlan> plan;
  if (!o.out.empty()) plan.push_back({"image", o.out});
  if (!o.svg.empty()) plan.push_back({"svg", o.svg});
  if (plan.empty()) throw Error(ErrorKind::kUsage, o.kind == "coastline" ? "nothing to write: give --svg FILE" : "nothing to write: give -o IMAGE");
  checkOutputs(plan);
  Report report("fractal", o.common);
  report.parameters()["kind"] = o.kind;
  Stats& stats = report.stats();
  const std::uint64_t seed = parseSeed(o.seed);
  std::optional<noise::Ramp> ramp = noise::Ramp::named(o.ramp);
  if (!ramp) ramp = noise::Ramp::parse(o.ramp);
  io::Image img;
  img.width = w, img.height = h, img.channels = 3, img.colorSpace = "sRGB";
  img.pixels.assign(std::size_t(w * h * 3), 0.0f);
  img.metadata = baseMetadata("fractal");
  img.metadata.emplace_back("proc:fractal", o.kind);
  auto fromScalar = [&](const Grid<float>& g, float lo, float hi) {
    for (std::int64_t i = 0; i < w * h; ++i) {
      const vec3 c = ramp->at(double((g.data()[i] - lo) / std::max(hi - lo, 1e-30f)));
      for (int k = 0; k < 3; ++k) img.pixels[std::size_t(i * 3 + k)] = linearToSrgb(c[k]);
    }
  };
  if (o.kind == "coastline") {
    const auto line = fractal::coastline(o.level, o.hurst, 0.15, seed);
    io::SvgPath p;
    p.points = line;
    if (!o.svg.empty()) io::writeSvg(o.svg, {p}, {}, img.metadata);
    report.results()["segments"] = line.size() - 1;
    if (!o.svg.empty()) report.addOutput("svg", o.svg, cat(line.size() - 1, " segments"));
    if (!o.out.empty()) throw Error(ErrorKind::kUsage, "a coastline is drawn as SVG: use --svg");
    report.finish(total.seconds());
    return 0;
  }
  if (o.kind == "plasma") {
    terrain::TerrainParams tp;
    tp.hurst = o.hurst;
    tp.amplitude = 1;
    tp.seed = seed;
    tp.latticeLog2 = terrain::coveringLatticeLog2(std::max(w, h), false);
    const Grid<float> g = terrain::generate(tp, {0, 0, w, h}, &stats);
    const auto [lo, hi] = std::minmax_element(g.data(), g.data() + g.size());
    fromScalar(g, *lo, *hi);
  } else if (o.kind == "clouds") {
    const noise::Texture tex(noise::Preset::kClouds, noise::presetFractal(noise::Preset::kClouds, seed));
    Grid<float> g(w, h, 1.0);
    for (std::int64_t y = 0; y < h; ++y)
      for (std::int64_t x = 0; x < w; ++x) g(x, y) = float(tex.pattern(double(x) / double(w) * 4, double(y) / double(w) * 4).value);
    fromScalar(g, 0, 1);
  } else if (o.kind == "flame") {
    if (o.file.empty()) throw Error(ErrorKind::kUsage, "flame needs --file FILE.ifs (maps with var/color lines)");
    const fractal::Flame flame = fractal::loadFlame(o.file);
    std::vector<vec3> palette;
    for (int i = 0; i < 256; ++i) palette.push_back(ramp->at(double(i) / 255));
    const fractal::FlameImage f = fractal::renderFlame(flame, o.points, w, h, seed, palette, 2.2, &stats);
    for (std::int64_t i = 0; i < w * h * 3; ++i) img.pixels[std::size_t(i)] = linearToSrgb(f.rgb.data()[i]);
  } else {  // dla
    const std::int64_t side = std::min(w, h);
    const Grid<std::uint8_t> g = fractal::diffusionLimitedAggregation(o.points, side, seed, &stats);
    std::fill(img.pixels.begin(), img.pixels.end(), 1.0f);
    for (std::int64_t y = 0; y < side; ++y)
      for (std::int64_t x = 0; x < side; ++x)
        if (g(x, y))
          for (int k = 0; k < 3; ++k) img.pixels[std::size_t((y * w + x) * 3 + k)] = 0.0f;
    report.results()["mass_radius_dimension"] =
        fractal::massRadiusDimension(g, {double(side / 2), double(side / 2)}, 4, double(side) / 8);
  }
  StageTimer t(&stats, "write image");
  io::writeImage(o.out, img, io::PixelType::kUInt8);
  t.stop();
  report.addOutput("image", o.out, cat(w, "x", h), w, h);
  report.finish(total.seconds());
  return 0;
}

int run(FractalOptions& o) {
  if (o.kind == "ifs") return runIfs(o);
  if (o.kind == "plasma" || o.kind == "clouds" || o.kind == "coastline" || o.kind == "flame" || o.kind == "dla")
    return runStochastic(o);
  if (std::find(kGeometric.begin(), kGeometric.end(), o.kind) != kGeometric.end()) return runGeometric(o);
  Timer total;
  applyCommonOptions(o.common);
  const auto formula = fractal::parseFormula(o.kind);
  if (!formula)
    throw Error(ErrorKind::kUsage, cat("unknown fractal '", o.kind,
                                       "' (mandelbrot, julia, multibrot, burning-ship, newton, koch, snowflake, dragon, "
                                       "levy, sierpinski, carpet, cantor, menger, sierpinski-tetrahedron)"));
  const auto wh = parseSize(o.size, "--size", 1, 65536);
    const std::int64_t w = wh.first, h = wh.second;
  if (o.spp < 1 || o.spp > 16) throw Error(ErrorKind::kUsage, cat("--spp ", o.spp, ": use 1 … 16 (n×n samples per pixel)"));
  if (o.colouring != "smooth" && o.colouring != "histogram" && o.colouring != "distance")
    throw Error(ErrorKind::kUsage, cat("--colouring ", o.colouring, ": use smooth, histogram or distance"));
  fractal::EscapeParams p;
  p.formula = *formula;
  p.maxIterations = o.iterations;
  p.interiorChecks = !o.noInterior;
  p.guess = o.guess;
  p.distance = o.colouring == "distance";
  if (p.formula == fractal::Formula::kJulia) {
    const auto [re, im] = splitComplex(o.julia, "--julia");
    p.julia = {std::stod(re), std::stod(im)};
  }
  p.power = o.power;
  if (p.formula == fractal::Formula::kNewton) {
    p.polynomial = parseNumbers(o.poly, "--poly", std::size_t(std::count(o.poly.begin(), o.poly.end(), ',') + 1));
  }
  std::optional<noise::Ramp> ramp = noise::Ramp::named(o.ramp);
  if (!ramp) ramp = noise::Ramp::parse(o.ramp);
  std::vector<OutputPlan> plan;
  if (!o.out.empty()) plan.push_back({"image", o.out});
  if (!o.iterationsOut.empty()) {
    if (io::imageFormatFromPath(o.iterationsOut) != io::ImageFormat::kExr)
      throw Error(ErrorKind::kUsage, cat(o.iterationsOut, ": --iterations-out writes float counts: use .exr"));
    plan.push_back({"iterations", o.iterationsOut});
  }
  if (plan.empty()) throw Error(ErrorKind::kUsage, "nothing to write: give -o IMAGE and/or --iterations-out FILE.exr");
  checkOutputs(plan);
  const auto [re, im] = splitComplex(o.center, "--center");
  fractal::ViewText text{re, im, o.radius};
  const fractal::View view = fractal::parseView(text, w, h);

  Report report("fractal", o.common);
  auto& par = report.parameters();
  par["kind"] = o.kind;
  par["center"] = o.center;
  par["radius"] = o.radius;
  par["iterations"] = o.iterations;
  par["size"] = {w, h};
  auto progress = makeProgressSink(o.common);
  Stats& stats = report.stats();
  fractal::EscapeImage counts, samples;
  withThreads(o.common.threads, [&] {
    // The raw counts: one sample at each pixel centre.
    if (!o.iterationsOut.empty() || o.spp == 1) counts = fractal::renderEscape(view, p, &stats, progress.get());
    if (!o.out.empty() && o.spp > 1) {
      fractal::View fine = view;
      fine.width = w * o.spp, fine.height = h * o.spp;
      Stats s2;
      samples = fractal::renderEscape(fine, p, &s2, progress.get());
      stats.merge(s2, "supersampled.");
    }
  });
  const fractal::EscapeImage& src = o.spp > 1 && !o.out.empty() ? samples : counts;
  io::Metadata meta = baseMetadata("fractal");
  meta.emplace_back("proc:fractal", o.kind);
  meta.emplace_back("proc:center", o.center);
  meta.emplace_back("proc:radius", o.radius);
  meta.emplace_back("proc:iterations", std::to_string(o.iterations));
  if (!o.out.empty()) {
    StageTimer t(&stats, "colour");
    std::vector<float> cdf;
    if (o.colouring == "histogram") {
      std::vector<double> hist(std::size_t(o.iterations) + 1, 0.0);
      for (std::int64_t k = 0; k < src.count.size(); ++k)
        if (src.count.data()[k] >= 0) hist[std::size_t(std::min<float>(src.count.data()[k], float(o.iterations)))] += 1;
      double acc = 0, all = 0;
      for (double v : hist) all += v;
      cdf.resize(hist.size());
      for (std::size_t k = 0; k < hist.size(); ++k) acc += hist[k], cdf[k] = all > 0 ? float(acc / all) : 0.0f;
    }
    io::Image img;
    img.width = w, img.height = h, img.channels = 3, img.colorSpace = "sRGB";
    img.bytes.resize(std::size_t(w * h * 3));
    img.metadata = meta;
    const int n = o.spp;
    const Colouring mode = o.colouring == "histogram" ? Colouring::kHistogram
                           : o.colouring == "distance" ? Colouring::kDistance
                                                       : Colouring::kSmooth;
    // Smooth colouring at one sample per pixel: the ramp is periodic in
    // log(1 + ν), so its 8-bit colours are tabulated once (4096 steps per
    // period) instead of evaluated per pixel.
    std::vector<std::array<std::uint8_t, 3>> lut;
    const bool tabulated = n == 1 && mode == Colouring::kSmooth && src.root.empty();
    if (tabulated) {
      lut.resize(4097);
      for (std::size_t k = 0; k <= 4096; ++k) {
        const double x = double(k) / 4096;
        const vec3 c = ramp->at(1.0 - std::abs(2.0 * x - 1.0));
        for (int q = 0; q < 3; ++q) lut[k][std::size_t(q)] = std::uint8_t(std::lround(linearToSrgb8(c[q]) * 255.0f));
      }
    }
    withThreads(o.common.threads, [&] {
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, h), [&](const tbb::blocked_range<std::int64_t>& r) {
      if (tabulated) {
        for (std::int64_t j = r.begin(); j < r.end(); ++j)
          for (std::int64_t i = 0; i < w; ++i) {
            std::uint8_t* out = img.bytes.data() + std::size_t((j * w + i) * 3);
            if (src.count(i, j) < 0) {
              out[0] = out[1] = out[2] = 0;
              continue;
            }
            const double nu = src.smooth.empty() ? double(src.count(i, j)) : double(src.smooth(i, j));
            double phase = std::log1p(std::max(nu, 0.0)) * 0.45;
            phase -= std::floor(phase);
            const auto& c = lut[std::size_t(phase * 4096 + 0.5)];
            out[0] = c[0], out[1] = c[1], out[2] = c[2];
          }
        return;
      }
      for (std::int64_t j = r.begin(); j < r.end(); ++j)
        for (std::int64_t i = 0; i < w; ++i) {
          vec3 c(0.0f);
          for (int b = 0; b < n; ++b)
            for (int a = 0; a < n; ++a) c += shadeSample(src, i * n + a, j * n + b, *ramp, mode, cdf, o.iterations);
          c /= float(n * n);
          for (int k = 0; k < 3; ++k)
            img.bytes[std::size_t((j * w + i) * 3 + k)] = std::uint8_t(std::lround(linearToSrgb8(c[k]) * 255.0f));
        }
    });
    });
    t.stop();
    StageTimer tw(&stats, "write image");
    io::writeImage(o.out, img, io::PixelType::kUInt8);
    tw.stop();
    report.addOutput("image", o.out, cat(w, "x", h, ", ", n * n, " samples per pixel"), w, h);
  }
  if (!o.iterationsOut.empty()) {
    StageTimer t(&stats, "write iterations");
    io::Image img;
    img.width = w, img.height = h, img.channels = 1;
    img.pixels.assign(counts.count.data(), counts.count.data() + counts.count.size());
    img.metadata = meta;
    io::writeImage(o.iterationsOut, img, io::PixelType::kFloat);
    report.addOutput("iterations", o.iterationsOut, "escape count per pixel centre (-1 inside)", w, h);
  }
  auto& res = report.results();
  res["iterations_total"] = stats.count("iterations");
  res["interior_test"] = stats.count("interior_test");
  res["interior_period"] = stats.count("interior_period");
  res["guessed"] = stats.count("guessed");
  report.finish(total.seconds());
  return 0;
}

}  // namespace

Verb registerFractal(CLI::App& app) {
  auto o = std::make_shared<FractalOptions>();
  CLI::App* cmd = app.add_subcommand("fractal", "Escape-time fractals: Mandelbrot, Julia, Multibrot, Burning Ship, Newton");
  cmd->add_option("kind", o->kind,
                  "Escape time: mandelbrot, julia, multibrot, burning-ship, newton. Drawn: koch, snowflake, dragon, "
                  "levy, sierpinski, carpet, cantor. Solid: menger, sierpinski-tetrahedron. ifs, flame (with --file). "
                  "Stochastic: plasma, clouds, coastline, dla")
      ->required();
  cmd->add_option("--level", o->level, "Construction level of a geometric fractal")->capture_default_str();
  cmd->add_option("--svg", o->svg, "Drawing of a geometric fractal (SVG)");
  cmd->add_option("--mesh", o->mesh, "Mesh of a solid fractal (.glb .obj .ply .stl .off)");
  cmd->add_option("--file", o->file, "ifs: the .ifs file of affine maps (grammars/ifs/)");
  cmd->add_option("--points", o->points, "ifs: chaos-game points")->capture_default_str();
  cmd->add_option("--burn-in", o->burnIn, "ifs: orbit points dropped before plotting")->capture_default_str();
  cmd->add_option("--depth", o->depth, "ifs: deterministic iteration of a seed point to this depth instead");
  cmd->add_option("--seed", o->seed, "Seed of the random fractals (ifs, flame, plasma, clouds, coastline, dla)")
      ->capture_default_str();
  cmd->add_option("--hurst", o->hurst, "plasma, coastline: the Hurst exponent H (higher is smoother)")->capture_default_str();
  cmd->add_option("--center", o->center, "RE,IM: the view's centre, decimals of any length")->capture_default_str();
  cmd->add_option("--radius", o->radius, "Half the view's height in the complex plane (any exponent)")->capture_default_str();
  cmd->add_option("--iterations", o->iterations, "Maximum iterations")->capture_default_str();
  cmd->add_option("--size", o->size, "Image size WxH")->capture_default_str();
  cmd->add_option("-o,--out", o->out, "Colour image (PNG sRGB 8-bit)");
  cmd->add_option("--iterations-out", o->iterationsOut,
                  "Raw escape count of every pixel centre as a float EXR (first n with |z_n| > 2, z_0 = 0; -1 inside)");
  cmd->add_option("--julia", o->julia, "RE,IM: the Julia set's constant c")->capture_default_str();
  cmd->add_option("--power", o->power, "Multibrot exponent d in z^d + c")->capture_default_str();
  cmd->add_option("--poly", o->poly, "Newton: polynomial coefficients, highest power first")->capture_default_str();
  cmd->add_option("--ramp", o->ramp, "Colour ramp: a name or stops 0:#000000,1:#ffffff")->capture_default_str();
  cmd->add_option("--colouring,--coloring", o->colouring, "smooth (continuous count), histogram or distance")
      ->capture_default_str();
  cmd->add_option("--spp", o->spp, "n: n×n samples per pixel for the colour image")->capture_default_str();
  cmd->add_flag("--no-interior-check", o->noInterior, "No cardioid/bulb test or periodicity checking");
  cmd->add_flag("--guess", o->guess, "Solid guessing (Mariani–Silver): skip the inside of one-count rectangles");
  addCommonOptions(*cmd, o->common);
  cmd->footer(
      "Pixel (i, j) of a WxH image is centred at c = centre + ((i + 0.5 - W/2)*2R/H, (H/2 - j - 0.5)*2R/H).\n"
      "Views finer than double resolves (pixel spacing below ~6e-14 of |c|) are refused.\n\n"
      "Examples:\n"
      "  proc fractal mandelbrot --center -0.5,0 --radius 1.25 --iterations 1000 --size 1920x1080 -o m.png\n"
      "  proc fractal mandelbrot --center -0.743643887037151,0.13182590420533 --radius 1e-8 --iterations 20000 -o deep.png\n"
      "  proc fractal julia --julia -0.8,0.156 --radius 1.2 -o j.png --iterations-out j.exr\n"
      "  proc fractal newton --poly 1,0,0,-1 --radius 1.5 -o newton.png\n"
      "  proc fractal menger --level 3 --mesh m.glb\n"
      "  proc fractal ifs --file grammars/ifs/fern.ifs --points 5000000 -o fern.png --ramp 0:#000000,1:#7fff60\n"
      "  proc fractal snowflake --level 5 --svg snowflake.svg -o snowflake.png");
  return {cmd, [o] { return run(*o); }};
}

}  // namespace proc::cli
