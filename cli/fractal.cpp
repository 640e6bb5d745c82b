// proc fractal: escape-time fractals (Mandelbrot, Julia, Multibrot, Burning
// Ship, Newton basins) as colour images and raw iteration counts; the other
// families are in fractal_geometric.cpp and fractal_stochastic.cpp.
#include <algorithm>
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#include "fractal_options.hpp"
#include "proc/core/color.hpp"
#include "proc/core/error.hpp"
#include "proc/core/format.hpp"
#include "proc/core/parallel.hpp"
#include "proc/fractal/colouring.hpp"
#include "proc/fractal/deep_zoom.hpp"
#include "proc/fractal/escape_time.hpp"
#include "proc/io/image.hpp"
#include "proc/noise/texture.hpp"
#include "verbs.hpp"

namespace proc::cli {

namespace {
// Every kind `proc fractal` draws, for the unknown-kind message and completion.
constexpr std::array<std::string_view, 20> kFractalKinds = {
    "mandelbrot", "julia", "multibrot",  "burning-ship", "newton",    "koch",   "snowflake",
    "dragon",     "levy",  "sierpinski", "carpet",       "cantor",    "menger", "sierpinski-tetrahedron",
    "ifs",        "flame", "plasma",     "clouds",       "coastline", "dla"};
}  // namespace

namespace {

std::pair<std::string, std::string> splitComplex(const std::string& text, const char* flag) {
  const auto comma = text.find(',');
  if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos)
    throw Error(ErrorKind::kUsage, cat(flag, " ", text, ": expected RE,IM"));
  return {text.substr(0, comma), text.substr(comma + 1)};
}

int run(FractalOptions& o) {
  if (o.kind == "ifs") return runIfs(o);
  if (o.kind == "plasma" || o.kind == "clouds" || o.kind == "coastline" || o.kind == "flame" ||
      o.kind == "dla")
    return runStochastic(o);
  if (isGeometricKind(o.kind)) return runGeometric(o);
  Timer total;
  applyCommonOptions(o.common);
  const auto formula = fractal::parseFormula(o.kind);
  if (!formula) {
    const std::vector<std::string_view> kinds(kFractalKinds.begin(), kFractalKinds.end());
    std::string list;
    for (std::string_view k : kinds) list += cat(list.empty() ? "" : ", ", k);
    throw Error(ErrorKind::kUsage,
                cat("unknown fractal '", o.kind, "'", didYouMean(o.kind, kinds), " (", list, ")"));
  }
  const auto wh = parseSize(o.size, "--size", 1, 65536);
  const std::int64_t w = wh.first, h = wh.second;
  if (o.spp < 1 || o.spp > 16)
    throw Error(ErrorKind::kUsage, cat("--spp ", o.spp, ": use 1 … 16 (n×n samples per pixel)"));
  if (!fractal::parseColouring(o.colouring))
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
    p.polynomial =
        parseNumbers(o.poly, "--poly", std::size_t(std::count(o.poly.begin(), o.poly.end(), ',') + 1));
  }
  const noise::Ramp ramp = noise::Ramp::fromText(o.ramp);
  std::vector<OutputPlan> plan;
  const io::ImageFormat outFormat = o.out.empty()
                                        ? io::ImageFormat::kPng
                                        : io::imageFormatFromPath(o.out).value_or(io::ImageFormat::kRaw16);
  if (!o.out.empty()) {
    if (outFormat == io::ImageFormat::kRaw16)
      throw Error(ErrorKind::kUsage, cat(o.out,
                                         ": the colour image is written as .png (8-bit sRGB), .exr (linear "
                                         "float) or .tif (16-bit sRGB)"));
    plan.push_back({"image", o.out});
  }
  if (!o.iterationsOut.empty()) {
    if (io::imageFormatFromPath(o.iterationsOut) != io::ImageFormat::kExr)
      throw Error(ErrorKind::kUsage,
                  cat(o.iterationsOut, ": --iterations-out writes float counts: use .exr"));
    plan.push_back({"iterations", o.iterationsOut});
  }
  if (plan.empty())
    throw Error(ErrorKind::kUsage, "nothing to write: give -o IMAGE and/or --iterations-out FILE.exr");
  checkOutputs(plan, {}, &o.common);
  const auto [re, im] = splitComplex(o.center, "--center");
  fractal::ViewText text{re, im, o.radius};
  if (!(o.blaTolerance > 0 && o.blaTolerance < 1))
    throw Error(ErrorKind::kUsage,
                cat("--bla-tolerance ", shortest(o.blaTolerance), ": use a number in (0, 1)"));
  if (o.referenceCheck < -1) throw Error(ErrorKind::kUsage, "--reference-check K: K must be 0 or more");
  fractal::MethodChoice method = fractal::chooseMethod(text, w, h, o.iterations, p.formula);
  if (o.method == "perturbation" && p.formula != fractal::Formula::kMandelbrot)
    throw Error(ErrorKind::kUsage,
                cat("--method perturbation: only mandelbrot has a perturbation path, not ", o.kind));
  if (o.method == "perturbation" && !method.perturbation) {
    method.perturbation = true;
    method.reason = "--method perturbation";
  } else if (o.method == "double" && method.perturbation) {
    method.perturbation = false;
    method.reason =
        cat("--method double (the estimated rounding error is ", shortest(method.doubleError), " pixels)");
  }
  const bool deep = method.perturbation;
  if (deep && o.colouring == "distance")
    throw Error(ErrorKind::kUsage,
                "--colouring distance needs the double path; deep zooms colour by smooth or histogram");
  if (!o.reference.empty() && !deep)
    throw Error(ErrorKind::kUsage, "--reference applies to perturbation (deep zooms of mandelbrot) only");
  fractal::View view;
  if (!deep) view = fractal::parseView(text, w, h);
  fractal::DeepParams dp;
  dp.maxIterations = o.iterations;
  dp.bla = !o.noBla;
  dp.blaTolerance = o.blaTolerance;
  dp.number = o.number == "double"     ? fractal::DeepNumber::kDouble
              : o.number == "floatexp" ? fractal::DeepNumber::kFloatExp
                                       : fractal::DeepNumber::kAuto;
  if (!o.reference.empty()) {
    std::tie(dp.referenceRe, dp.referenceIm) = splitComplex(o.reference, "--reference");
    if (dp.referenceRe.empty() || dp.referenceIm.empty())
      throw Error(ErrorKind::kUsage, cat("--reference ", o.reference, ": expected RE,IM (both parts)"));
  }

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
  fractal::DeepInfo info;
  // Raw counts are exact for every pixel: solid guessing fills a rectangle
  // from its border, which may be wrong inside (a pixel guessed outside with
  // count n can be inside), so it never writes --iterations-out.
  fractal::EscapeParams exact = p;
  exact.guess = false;
  if (deep && o.guess) report.note("--guess is not applied to deep zooms: every pixel is iterated");
  if (!deep && o.guess && !o.iterationsOut.empty())
    report.note(o.spp == 1 ? "--guess is off: --iterations-out needs the exact count of every pixel"
                           : "--guess applies to the colour image only: --iterations-out counts every pixel");
  withThreads(o.common.threads, [&] {
    // The raw counts: one sample at each pixel centre.
    if (!o.iterationsOut.empty() || o.spp == 1) {
      if (deep)
        counts = fractal::renderDeep(text, w, h, dp, &info, &stats, progress.get());
      else
        counts = fractal::renderEscape(view, o.iterationsOut.empty() ? p : exact, &stats, progress.get());
    }
    if (!o.out.empty() && o.spp > 1) {
      Stats s2;
      if (deep) {
        fractal::DeepInfo fineInfo;
        samples = fractal::renderDeep(text, w * o.spp, h * o.spp, dp, &fineInfo, &s2, progress.get());
        if (o.iterationsOut.empty()) info = fineInfo;
      } else {
        fractal::View fine = view;
        fine.width = w * o.spp, fine.height = h * o.spp;
        samples = fractal::renderEscape(fine, p, &s2, progress.get());
      }
      stats.merge(s2, "supersampled.");
    }
  });
  // The run's own error figure: K pixels recomputed directly in MPFR.
  const bool shown = !o.common.quiet || o.common.json;
  const std::int64_t checkK = o.referenceCheck >= 0 ? o.referenceCheck : (deep && shown ? 16 : 0);
  std::optional<fractal::ReferenceCheck> refCheck;
  if (checkK > 0) {
    if (p.formula != fractal::Formula::kMandelbrot)
      throw Error(ErrorKind::kUsage, "--reference-check applies to mandelbrot only");
    const fractal::EscapeImage& checked = counts.count.empty() ? samples : counts;
    const std::int64_t cw = checked.count.width(), ch = checked.count.height();
    withThreads(o.common.threads, [&] {
      refCheck = fractal::referenceCheck(text, cw, ch, checked.count, o.iterations, checkK, parseSeed(o.seed),
                                         &stats, progress.get());
    });
  }
  // Only when someone will see it (the summary or --json).
  std::optional<fractal::RoundingUncertainty> rounding;
  if (!deep && shown)
    withThreads(o.common.threads, [&] {
      rounding = fractal::roundingUncertainty(view, exact, parseSeed(o.seed), 4, 256, &stats);
    });
  const fractal::EscapeImage& src = o.spp > 1 && !o.out.empty() ? samples : counts;
  io::Metadata meta = baseMetadata("fractal");
  meta.emplace_back("proc:fractal", o.kind);
  meta.emplace_back("proc:center", o.center);
  meta.emplace_back("proc:radius", o.radius);
  meta.emplace_back("proc:iterations", std::to_string(o.iterations));
  meta.emplace_back("proc:method",
                    deep ? cat("perturbation (", info.number, ", ", info.precisionBits, "-bit reference)")
                         : std::string("double"));
  if (refCheck)
    meta.emplace_back("proc:reference_check", cat(refCheck->differ, " of ", refCheck->sampled,
                                                  " pixels differ from direct MPFR iteration"));
  if (!o.out.empty()) {
    StageTimer t(&stats, "colour");
    io::Image img;
    img.width = w, img.height = h, img.channels = 3, img.colorSpace = "sRGB";
    img.metadata = meta;
    const int n = o.spp;
    withThreads(o.common.threads, [&] {
      img.bytes = fractal::colourEscape(src, n, ramp, *fractal::parseColouring(o.colouring), o.iterations);
    });
    t.stop();
    StageTimer tw(&stats, "write image");
    if (outFormat == io::ImageFormat::kPng) {
      io::writeImage(o.out, img, io::PixelType::kUInt8, nullptr, report.outputs());
    } else {
      // EXR: the colours decoded to linear light, as EXR readers expect;
      // TIFF: the sRGB codes at 16 bits. (From the 8-bit colouring.)
      const bool exr = outFormat == io::ImageFormat::kExr;
      img.pixels.resize(img.bytes.size());
      for (std::size_t k = 0; k < img.bytes.size(); ++k) {
        const float v = float(img.bytes[k]) / 255.0f;
        img.pixels[k] = exr ? srgbToLinear(v) : v;
      }
      img.bytes.clear();
      img.colorSpace = exr ? "Linear" : "sRGB";
      io::writeImage(o.out, img, exr ? io::PixelType::kFloat : io::PixelType::kUInt16, nullptr,
                     report.outputs());
    }
    tw.stop();
    report.addOutput("image", o.out, cat(w, "x", h, ", ", n * n, " samples per pixel"), w, h);
  }
  if (!o.iterationsOut.empty()) {
    StageTimer t(&stats, "write iterations");
    io::Image img;
    img.width = w, img.height = h, img.channels = 1;
    img.pixels.assign(counts.count.data(), counts.count.data() + counts.count.size());
    img.metadata = meta;
    io::writeImage(o.iterationsOut, img, io::PixelType::kFloat, nullptr, report.outputs());
    report.addOutput("iterations", o.iterationsOut, "escape count per pixel centre (-1 inside)", w, h);
  }
  auto& res = report.results();
  if (deep) {
    res["method"] = {
        {"name", "perturbation"},
        {"reason", method.reason},
        {"number", info.number},
        {"precision_bits", info.precisionBits},
        {"references", info.references},
        {"reference_length", info.referenceLength},
        {"reference_escaped", info.referenceEscaped},
        {"reference_seconds", info.referenceSeconds},
        {"rebases", info.rebases},
        {"pixels_rebased", info.pixelsRebased},
        {"glitches_detected", info.glitchesDetected},
        {"glitches_fixed", info.glitchesDetected},
        {"pixels_recomputed_double_double", info.pixelsRecomputed},
        {"iterations_double_double", info.iterationsDoubleDouble},
        {"pixels_direct_mpfr", info.pixelsDirect},
        {"pixels_uncertain", info.pixelsUncertain},
        {"bla",
         {{"on", info.blaLevels > 0},
          {"tolerance", o.blaTolerance},
          {"levels", info.blaLevels},
          {"entries", info.blaEntries},
          {"steps", info.blaSteps},
          {"iterations_skipped", info.iterationsSkipped},
          {"table_seconds", info.blaSeconds},
          {"note", info.blaNote}}},
        {"iterations_computed", info.iterationsComputed},
        {"iterations_floatexp", info.floatexpIterations},
        {"pixel_seconds", info.pixelSeconds},
        {"iterations_per_second",
         info.pixelSeconds > 0 ? double(info.iterationsComputed + info.iterationsSkipped) / info.pixelSeconds
                               : 0.0},
        {"computed_iterations_per_second",
         info.pixelSeconds > 0 ? double(info.iterationsComputed) / info.pixelSeconds : 0.0}};
    if (!info.blaNote.empty() && !o.noBla) report.warn(info.blaNote);
    if (info.pixelsUncertain > 0)
      report.warn(cat(info.pixelsUncertain,
                      " pixels' counts may be wrong: the error bound flagged them and they "
                      "were past the budget of 20000 for direct MPFR iteration"));
  } else {
    res["method"] = {
        {"name", "double"}, {"reason", method.reason}, {"estimated_error_pixels", method.doubleError}};
    if (method.doubleError > 1e-3)
      report.warn(
          cat("double rounding over ", o.iterations, " iterations is estimated at ",
              shortest(method.doubleError), " pixels: counts may be wrong",
              p.formula == fractal::Formula::kMandelbrot ? " (--method auto picks perturbation)" : ""));
  }
  if (refCheck) {
    nlohmann::json misses = nlohmann::json::array();
    for (const auto& m : refCheck->misses)
      misses.push_back({{"pixel", {m.i, m.j}}, {"count", m.got}, {"mpfr", m.want}});
    res["reference_check"] = {
        {"sampled", refCheck->sampled},
        {"differ", refCheck->differ},
        {"differ_beyond_bailout_slack", refCheck->differBeyondSlack},
        {"max_abs_difference", refCheck->maxAbsDiff},
        {"precision_bits", refCheck->precisionBits},
        {"seconds", refCheck->seconds},
        {"misses", misses},
        {"meaning", "pixels drawn by --seed, recomputed by direct MPFR iteration of the pixel centre"}};
    stats.setMetric("reference_check_differ", double(refCheck->differ),
                    cat("of ", refCheck->sampled, " pixels recomputed in MPFR (max |difference| ",
                        shortest(refCheck->maxAbsDiff), ")"));
    if (refCheck->differBeyondSlack > 0)
      report.warn(cat(refCheck->differBeyondSlack, " of ", refCheck->sampled,
                      " pixels checked in MPFR have a different count"));
  }
  res["iterations_total"] = stats.count("iterations");
  res["interior_test"] = stats.count("interior_test");
  res["interior_period"] = stats.count("interior_period");
  res["guessed"] = stats.count("guessed");
  if (rounding) {
    res["rounding_uncertainty"] = {
        {"sampled", rounding->sampled},
        {"changed", rounding->changed},
        {"fraction", rounding->fraction},
        {"interval95", {rounding->lo, rounding->hi}},
        {"perturbation_ulps", rounding->ulps},
        {"spacing_over_ulp", rounding->spacingOverUlp},
        {"meaning", "pixels whose count changes when c moves by a few ulps of |c| (seeded subsample)"}};
    stats.setMetric("rounding_uncertain_fraction", rounding->fraction,
                    cat("of ", rounding->sampled, " sampled pixels, 95 % ", shortest(rounding->lo), " … ",
                        shortest(rounding->hi)));
    stats.setMetric("spacing_over_ulp", rounding->spacingOverUlp, "pixel spacing / ulp(|centre|)");
    if (rounding->spacingOverUlp < 16)
      report.warn(cat("the pixel spacing is only ", shortest(rounding->spacingOverUlp),
                      " ulps of |c|: the view is at the limit of double precision (counts of ",
                      shortest(100 * rounding->fraction), " % of sampled pixels change under rounding)"));
  }
  report.finish(total.seconds());
  return 0;
}

}  // namespace

Verb registerFractal(CLI::App& app) {
  auto o = std::make_shared<FractalOptions>();
  CLI::App* cmd = app.add_subcommand(
      "fractal", "Fractals: escape-time (deep zoom), drawn and solid, IFS and flames, stochastic");
  auto* kind = cmd->add_option("kind", o->kind,
                               "Escape time: mandelbrot, julia, multibrot, burning-ship, newton. Drawn: "
                               "koch, snowflake, dragon, "
                               "levy, sierpinski, carpet, cantor. Solid: menger, sierpinski-tetrahedron. "
                               "ifs, flame (with --file). "
                               "Stochastic: plasma, clouds, coastline, dla")
                   ->required();
  setCompletionValues(kind, {kFractalKinds.begin(), kFractalKinds.end()});
  cmd->add_option("--level", o->level, "Construction level of a geometric fractal")->capture_default_str();
  cmd->add_option("--svg", o->svg, "Drawing of a geometric fractal (SVG)");
  cmd->add_option("--mesh", o->mesh, "Mesh of a solid fractal (.glb .obj .ply .stl .off)");
  addMeshPrecisionOption(*cmd, o->precision);
  cmd->add_option("--file", o->file, "ifs: the .ifs file of affine maps (grammars/ifs/)");
  cmd->add_option("--points", o->points,
                  "ifs, flame: chaos-game points; dla: particles (default (side/3)^1.7, what the grid holds)")
      ->capture_default_str()
      ->each([o](const std::string&) { o->pointsGiven = true; });
  cmd->add_option("--burn-in", o->burnIn, "ifs: orbit points dropped before plotting")->capture_default_str();
  cmd->add_option("--depth", o->depth, "ifs: deterministic iteration of a seed point to this depth instead");
  cmd->add_option("--seed", o->seed,
                  "Seed of the random fractals (ifs, flame, plasma, clouds, coastline, dla)")
      ->capture_default_str();
  cmd->add_option("--hurst", o->hurst, "plasma, coastline: the Hurst exponent H (higher is smoother)")
      ->capture_default_str();
  cmd->add_option("--center", o->center, "RE,IM: the view's centre, decimals of any length")
      ->capture_default_str();
  cmd->add_option("--radius", o->radius, "Half the view's height in the complex plane (any exponent)")
      ->capture_default_str();
  cmd->add_option("--iterations", o->iterations, "Maximum iterations")->capture_default_str();
  cmd->add_option("--size", o->size, "Image size WxH")->capture_default_str();
  cmd->add_option(
      "-o,--out", o->out,
      "Colour image: .png (sRGB 8-bit); escape-time kinds also .exr (linear float) or .tif (16-bit)");
  cmd->add_option(
      "--iterations-out", o->iterationsOut,
      "Raw escape count of every pixel centre as a float EXR (first n with |z_n| > 2, z_0 = 0; -1 inside)");
  cmd->add_option("--julia", o->julia, "RE,IM: the Julia set's constant c")->capture_default_str();
  cmd->add_option("--power", o->power, "Multibrot exponent d in z^d + c")->capture_default_str();
  cmd->add_option("--poly", o->poly, "Newton: polynomial coefficients, highest power first")
      ->capture_default_str();
  cmd->add_option("--ramp", o->ramp, "Colour ramp: a name or stops 0:#000000,1:#ffffff")
      ->capture_default_str();
  cmd->add_option("--colouring,--coloring", o->colouring, "smooth (continuous count), histogram or distance")
      ->capture_default_str()
      ->check(CLI::IsMember({"smooth", "histogram", "distance"}));
  cmd->add_option("--spp", o->spp, "n: n×n samples per pixel for the colour image")->capture_default_str();
  cmd->add_flag("--no-interior-check", o->noInterior, "No cardioid/bulb test or periodicity checking");
  cmd->add_option(
         "--method", o->method,
         "mandelbrot: auto (perturbation where double's rounding would change counts), double, perturbation")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "double", "perturbation"}));
  cmd->add_option("--number", o->number,
                  "Perturbation deltas: auto (double, extended exponent below 2^-500), double, floatexp")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "double", "floatexp"}));
  cmd->add_flag("--no-bla", o->noBla, "Perturbation without bilinear approximation (iterate every step)");
  cmd->add_option(
         "--bla-tolerance", o->blaTolerance,
         "BLA: the dropped z² term's largest share of |2·Z·z| in a skipped step (default 2^-53, as small as "
         "double's rounding; larger skips more, and sends more pixels to the error bound's second look)")
      ->capture_default_str();
  cmd->add_option("--reference", o->reference,
                  "RE,IM: the perturbation's reference point (default: the centre)");
  cmd->add_option("--reference-check", o->referenceCheck,
                  "K pixels (drawn by --seed) recomputed directly in MPFR; reports how many differ "
                  "(default 16 with perturbation, 0 otherwise)");
  cmd->add_flag("--guess", o->guess,
                "Solid guessing (Mariani–Silver): skip the inside of one-count rectangles");
  addCommonOptions(*cmd, o->common);
  addOutputOptions(*cmd, o->common);
  cmd->footer(
      "Pixel (i, j) of a WxH image is centred at c = centre + ((i + 0.5 - W/2)*2R/H, (H/2 - j - 0.5)*2R/H).\n"
      "mandelbrot zooms to any depth: where double's rounding would change counts (estimated "
      "2^-53*N*|c|/spacing\n"
      "> 0.001 pixels) it switches to perturbation (MPFR reference orbit, rebasing, BLA). The other kinds "
      "refuse\n"
      "views finer than double resolves (pixel spacing below ~6e-14 of |c|).\n\n"
      "Examples:\n"
      "  proc fractal mandelbrot --center -0.5,0 --radius 1.25 --iterations 1000 --size 1920x1080 -o m.png\n"
      "  proc fractal mandelbrot --center -0.743643887037151,0.13182590420533 --radius 1e-8 --iterations "
      "20000 -o deep.png\n"
      "  proc fractal mandelbrot --center 0,1 --radius 1e-1000 --iterations 10000 --colouring histogram "
      "--reference-check 100 -o i.png\n"
      "  proc fractal julia --julia -0.8,0.156 --radius 1.2 -o j.png --iterations-out j.exr\n"
      "  proc fractal newton --poly 1,0,0,-1 --radius 1.5 -o newton.png\n"
      "  proc fractal menger --level 3 --mesh m.glb\n"
      "  proc fractal ifs --file grammars/ifs/fern.ifs --points 5000000 -o fern.png --ramp "
      "0:#000000,1:#7fff60\n"
      "  proc fractal snowflake --level 5 --svg snowflake.svg -o snowflake.png");
  return {cmd, [o] { return run(*o); }};
}

}  // namespace proc::cli
