// proc fractal KIND for the stochastic fractals: plasma (diamond-square
// through a ramp), fBm clouds, coastlines (SVG), flames, diffusion-limited
// aggregation.
#include <algorithm>
#include <cmath>

#include "fractal_options.hpp"
#include "proc/core/error.hpp"
#include "proc/core/format.hpp"
#include "proc/fractal/geometric.hpp"
#include "proc/fractal/stochastic.hpp"
#include "proc/io/image.hpp"
#include "proc/io/srgb.hpp"
#include "proc/io/svg.hpp"
#include "proc/noise/texture.hpp"
#include "structure_function_report.hpp"

namespace proc::cli {

int runStochastic(FractalOptions& o) {
  Timer total;
  applyCommonOptions(o.common);
  const auto wh = parseSize(o.size, "--size", 1, 16384);
  const std::int64_t w = wh.first, h = wh.second;
  std::vector<OutputPlan> plan;
  if (!o.out.empty()) plan.push_back({"image", o.out});
  if (!o.svg.empty()) plan.push_back({"svg", o.svg});
  if (plan.empty())
    throw Error(ErrorKind::kUsage, o.kind == "coastline" ? "nothing to write: give --svg FILE"
                                                         : "nothing to write: give -o IMAGE");
  checkOutputs(plan, {o.file}, &o.common);
  Report report("fractal", o.common);
  report.parameters()["kind"] = o.kind;
  Stats& stats = report.stats();
  const std::uint64_t seed = parseSeed(o.seed);
  const noise::Ramp ramp = noise::Ramp::fromText(o.ramp);
  io::Image img;
  img.width = w, img.height = h, img.channels = 3;
  img.metadata = baseMetadata("fractal");
  img.metadata.emplace_back("proc:fractal", o.kind);
  if (o.kind == "coastline") {
    const auto line = fractal::coastline(o.level, o.hurst, 0.15, seed);
    io::SvgPath p;
    p.points = line;
    if (!o.svg.empty()) io::writeSvg(o.svg, {p}, {}, img.metadata, report.outputs());
    report.results()["segments"] = line.size() - 1;
    if (!o.svg.empty()) report.addOutput("svg", o.svg, cat(line.size() - 1, " segments"));
    if (!o.out.empty()) throw Error(ErrorKind::kUsage, "a coastline is drawn as SVG: use --svg");
    report.finish(total.seconds());
    return 0;
  }
  if (o.kind == "plasma") {
    Grid<float> field;
    img.pixels = fractal::plasma(w, h, o.hurst, seed, ramp, &stats, &field);
    // Measured on the terrain before the ramp (the colours are not fBm).
    report.parameters()["hurst"] = o.hurst;
    reportStructureFunction(report, o.common, field, o.hurst);
    io::encodeSrgb(img, io::SrgbPrecision::kFloat);
  } else if (o.kind == "clouds") {
    img.pixels = fractal::clouds(w, h, seed, ramp);
    if (!(o.common.quiet && !o.common.json))
      report.results()["structure_function"] = {
          {"measured_hurst", nullptr},
          {"reason", "lattice-noise octaves (the clouds texture), not fBm by construction: no target slope"}};
    io::encodeSrgb(img, io::SrgbPrecision::kFloat);
  } else if (o.kind == "flame") {
    if (o.file.empty())
      throw Error(ErrorKind::kUsage, "flame needs --file FILE.ifs (maps with var/color lines)");
    const fractal::Flame flame = fractal::loadFlame(o.file);
    const fractal::FlameImage f =
        fractal::renderFlame(flame, o.points, w, h, seed, fractal::rampPalette(ramp), 2.2, &stats);
    reportConvergence(report, f.convergence);
    img.pixels.assign(f.rgb.data(), f.rgb.data() + w * h * 3);
    io::encodeSrgb(img, io::SrgbPrecision::kFloat);
  } else {  // dla
    const std::int64_t side = std::min(w, h);
    // The chaos-game default (2·10^6 points) is no particle count: DLA's own
    // default fills a sixteenth of the grid, as far as it grows in seconds.
    // A cluster of N particles spans a radius of about N^(1/1.71); the
    // default fills about two thirds of the grid's half-width.
    const std::int64_t fits = std::int64_t(std::pow(0.33 * double(side), 1.7));
    const std::int64_t requested =
        o.pointsGiven ? o.points
                      : std::clamp<std::int64_t>(fits, 1, std::max<std::int64_t>(1, side * side / 4));
    const auto sink = makeProgressSink(o.common);
    const Grid<std::uint8_t> g =
        fractal::diffusionLimitedAggregation(requested, side, seed, &stats, sink.get());
    const std::int64_t placed = stats.count("particles");
    report.results()["particles_requested"] = requested;
    report.results()["particles_placed"] = placed;
    if (placed < requested)
      report.warn(cat("DLA stopped at ", placed, " of ", requested,
                      " particles: the cluster reached the edge of the ", side, "×", side,
                      " grid (use a larger --size or fewer --points)"));
    img.pixels = fractal::clusterImage(g, w, h);
    img.colorSpace = "sRGB";
    StageTimer dimensionTimer(&stats, "dimension");
    const double gyration = fractal::radiusOfGyration(g);
    // Only when someone will see it (the summary or --json).
    const auto fit = o.common.quiet && !o.common.json ? std::nullopt : fractal::dlaDimension(g);
    dimensionTimer.stop();
    report.results()["radius_of_gyration"] = gyration;
    if (fit) {
      report.results()["mass_radius_dimension"] = fit->dimension;
      report.results()["mass_radius_fit"] = {
          {"method",
           "least squares of log M(r) on log r about the seed; interval: t(0.975, m - 1) x the standard "
           "error of the mean of the local slopes of the m disjoint octaves of the range"},
          {"interval_95", {fit->dimension - fit->confidence, fit->dimension + fit->confidence}},
          {"confidence_95", fit->confidence},
          {"standard_error", fit->standardError},
          {"r_min", fit->scaleMin},
          {"r_max", fit->scaleMax},
          {"radii", fit->counts.size()},
          {"accepted", 1.71}};
      stats.setMetric("mass_radius_dimension", fit->dimension,
                      cat("± ", fit->confidence, " (95 %, ", fit->counts.size(), " radii ", fit->scaleMin,
                          " … ", fit->scaleMax, " cells; 2-D DLA: 1.71)"));
    } else {
      report.results()["mass_radius_dimension"] = nullptr;
      report.note(cat("no mass-radius dimension: the cluster (radius of gyration ", gyration,
                      " cells) spans less than two octaves above 4 cells"));
    }
  }
  StageTimer t(&stats, "write image");
  io::writeImage(o.out, img, io::PixelType::kUInt8, nullptr, report.outputs());
  t.stop();
  report.addOutput("image", o.out, cat(w, "x", h), w, h);
  report.finish(total.seconds());
  return 0;
}

}  // namespace proc::cli
