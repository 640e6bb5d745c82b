// proc noise: Perlin / fractal / cellular noise and Perlin-1985 procedural
// textures as images, height, bump and normal maps; `proc noise sample`
// evaluates points from stdin.
#include <algorithm>
#include <cmath>

#include "noise_options.hpp"
#include "proc/core/error.hpp"
#include "proc/core/memory.hpp"
#include "proc/core/parallel.hpp"
#include "proc/io/height_map.hpp"
#include "proc/io/image.hpp"
#include "proc/io/srgb.hpp"
#include "proc/maps/height_maps.hpp"
#include "proc/noise/grid_fill.hpp"
#include "proc/noise/texture.hpp"
#include "verbs.hpp"

namespace proc::cli {

namespace {

struct NoiseOptions {
  NoiseFractalOptions fractal{"fbm", 8, 4.0};
  std::string size = "1024";
  bool tileable = false;
  std::string origin = "0,0";
  double extent = 1.0;
  double z = 0, w = 0;
  std::string preset, ramp;
  std::string out, height, normal, bump;
  std::string convention = "opengl";
  double heightScale = 0.05;
  int bits = 8;
  CLI::Option* bitsOption = nullptr;  ///< --bits 16 given: EXR outputs are half
  std::string range = "bound";
  bool exactDeviation = false;
  CommonOptions common;
};

const char* kNoiseFooter = R"(The image covers [origin, origin + extent] in input units; --frequency counts
lattice cells across it. --tileable makes it repeat exactly (values and gradients
match across the seam): each octave's frequency is rounded to whole cells per tile.
Value ranges are guaranteed bounds (see --json "bound"): perlin3 within +-1.05,
fbm within +-1.05 * sum of gains^k; images map the bound to [0, 1].
Plain values take the float SIMD path where the lattice coordinates are small
enough for it to agree with the double path (amplitude-weighted |x * frequency|
below 2^26 cells), the double path elsewhere (both, column ranges, in one image);
--json gives simd_samples / double_samples and simd_max_deviation, a bound over
every sample (or, with --exact-deviation, the measured maximum).

Examples:
  proc noise --type fbm --octaves 8 --frequency 4 --size 2048 --seed 1 --tileable -o tex.png --normal n.png --height h.exr
  proc noise --preset marble -o marble.png
  proc noise --type cellular --cellular f2-f1 --frequency 16 -o cells.png
  proc noise --type ridged --hurst 0.9 --ramp terrain --size 1024 -o ridges.png
  proc noise --origin 1e14,0 --height far.exr --exact-deviation --json
  echo "3.14 42 7" | proc noise sample)";

// --bits 16 given: EXR outputs are half floats (float unless asked).
bool exrHalf(const NoiseOptions& o) { return o.bitsOption && o.bitsOption->count() > 0 && o.bits == 16; }

io::PixelType pixelType(const std::string& path, int bits, bool half = false) {
  if (io::imageFormatFromPath(path) == io::ImageFormat::kExr)
    return half ? io::PixelType::kHalf : io::PixelType::kFloat;
  return bits == 8 ? io::PixelType::kUInt8 : io::PixelType::kUInt16;
}

int runNoise(NoiseOptions& o) {
  Timer total;
  applyCommonOptions(o.common);
  Report report("noise", o.common);
  // Plain variables, not a structured binding: clang 14 cannot capture those in lambdas.
  const auto size = parseSize(o.size, "--size", 1, std::int64_t{1} << 20);
  const std::int64_t width = size.first, height = size.second;
  noise::FractalParams params = toParams(o.fractal);
  std::optional<noise::Preset> preset;
  if (!o.preset.empty()) {
    preset = noise::parsePreset(o.preset);
    if (!preset)
      throw Error(ErrorKind::kUsage,
                  cat("--preset: unknown preset '", o.preset, "' (known: ", noise::presetNames(), ")"));
    noise::FractalParams pp = noise::presetFractal(*preset, params.seed);
    pp.referencePermutation = params.referencePermutation;
    params = pp;
  }
  std::optional<noise::Ramp> ramp;
  if (!o.ramp.empty()) {
    ramp = noise::Ramp::fromText(o.ramp);
  } else if (preset) {
    ramp = noise::presetRamp(*preset);
  }
  const auto origin = parseNumbers(o.origin, "--origin", 2);
  if (!(o.extent > 0 && std::isfinite(o.extent)))
    throw Error(ErrorKind::kUsage, "--extent must be a positive number");
  if (!(o.heightScale > 0 && std::isfinite(o.heightScale)))
    throw Error(ErrorKind::kUsage, "--height-scale must be a positive number");
  const double step = o.extent / double(width);
  noise::Sampling sampling;
  sampling.dx = sampling.dy = step;
  sampling.x0 = origin[0] + 0.5 * step;  // pixel centres
  sampling.y0 = origin[1] + 0.5 * step;
  sampling.z = o.z;
  sampling.w = o.w;
  if (o.tileable) {
    params.tile[0] = step * double(width);
    params.tile[1] = step * double(height);
  }
  checkOutputs({{"image", o.out}, {"height", o.height}, {"normal", o.normal}, {"bump", o.bump}}, {},
               &o.common);
  if (o.out.empty() && o.height.empty() && o.normal.empty() && o.bump.empty() && !o.common.json)
    report.note("no output requested (use -o, --height, --normal or --bump)");
  const std::uint64_t samples = mulSat(std::uint64_t(width), std::uint64_t(height));
  // The field, its gradient and a normal map, plus the largest encoder's
  // buffers (OpenEXR's grow with the width).
  std::uint64_t writer = 0;
  for (const auto& [path, channels] : {std::pair(o.out, ramp ? 3 : 1), std::pair(o.height, 1),
                                       std::pair(o.bump, 1), std::pair(o.normal, 3)}) {
    const auto format = io::imageFormatFromPath(path);
    if (!path.empty() && format)
      writer =
          std::max(writer, io::imageWriteBytes(*format, width, height, channels,
                                               pixelType(path, path == o.normal ? 16 : o.bits, exrHalf(o))));
  }
  checkMemory(addSat(mulSat(samples, 4 + 8 + 12 + 12), writer), cat("noise ", width, "x", height));

  const noise::Fractal fractal(params);
  const std::optional<noise::Texture> texture =
      preset ? std::optional<noise::Texture>(noise::Texture(*preset, params)) : std::nullopt;
  auto& pj = report.parameters();
  pj["type"] = std::string(noise::fractalTypeName(params.type));
  pj["preset"] = o.preset;
  pj["dimensions"] = params.dimensions;
  pj["octaves"] = params.octaves;
  pj["octaves_used"] = fractal.octavesUsed();
  pj["frequency"] = params.frequency;
  pj["lacunarity"] = params.lacunarity;
  pj["gain"] = params.gain;
  pj["seed"] = params.referencePermutation ? "reference" : std::to_string(params.seed);
  pj["size"] = {width, height};
  pj["tileable"] = o.tileable;
  if (o.tileable) {
    // Tiling rounds every octave to a whole number of lattice cells per tile:
    // report the frequencies used and warn where they differ from the ones
    // asked for (1e-9 relative).
    const auto& octaves = fractal.octaves();
    double worst = 0;
    for (const auto& oct : octaves)
      for (int i = 0; i < 2; ++i)
        if (oct.frequency > 0)
          worst = std::max(worst, std::abs(oct.scale[i] - oct.frequency) / oct.frequency);
    pj["frequency_used"] = {octaves.front().scale[0], octaves.front().scale[1]};
    pj["tile_rounding_max_relative"] = worst;
    if (worst > 1e-9)
      report.warn(cat("--tileable rounds each octave to whole lattice cells per tile: frequency ",
                      shortest(params.frequency), " became ", shortest(octaves.front().scale[0]), " × ",
                      shortest(octaves.front().scale[1]),
                      " (octave 0); the largest change over all octaves is ",
                      shortest(std::round(1000 * worst) / 10), "%"));
  }
  pj["bound"] = {fractal.boundMin(), fractal.boundMax()};

  io::Metadata meta = baseMetadata("noise");
  meta.emplace_back("proc:type", std::string(noise::fractalTypeName(params.type)));
  if (preset) meta.emplace_back("proc:preset", o.preset);
  meta.emplace_back("proc:seed", params.referencePermutation ? "reference" : std::to_string(params.seed));
  meta.emplace_back("proc:octaves", std::to_string(params.octaves));
  meta.emplace_back("proc:frequency", shortest(params.frequency));
  meta.emplace_back("proc:lacunarity", shortest(params.lacunarity));
  meta.emplace_back("proc:gain", shortest(params.gain));
  meta.emplace_back("proc:tileable", o.tileable ? "true" : "false");
  meta.emplace_back("proc:bound", cat(shortest(fractal.boundMin()), ",", shortest(fractal.boundMax())));

  auto progress = makeProgressSink(o.common);
  Stats& stats = report.stats();
  withThreads(o.common.threads, [&] {
    // The scalar field: the texture pattern t ∈ [0, 1], or the noise value.
    Grid<float> field(width, height, step);
    Grid<vec2> gradient;
    const bool needGradient = !o.normal.empty();
    double lo = fractal.boundMin(), hi = fractal.boundMax();
    if (texture) {
      lo = 0, hi = 1;
      if (needGradient) gradient = Grid<vec2>(width, height, step);
      noise::fillTexture(*texture, sampling, field.view(), needGradient ? &gradient : nullptr, &stats,
                         progress.get());
    } else if (needGradient) {
      gradient = Grid<vec2>(width, height, step);
      noise::fillWithGradient(fractal, sampling, field.view(), gradient.view(), &stats, progress.get());
    } else {
      noise::FillOptions fillOptions;
      fillOptions.exactDeviation = o.exactDeviation;
      noise::fill(fractal, sampling, field.view(), &stats, progress.get(), fillOptions);
    }
    if (o.range == "observed") {
      const auto [mn, mx] = maps::heightRange(field);
      lo = mn, hi = mx;
    }
    stats.setMetric("range_min", lo);
    stats.setMetric("range_max", hi);

    if (!o.out.empty()) {
      StageTimer timer(&stats, "write image");
      io::Image image;
      image.width = width;
      image.height = height;
      const bool exr = io::imageFormatFromPath(o.out) == io::ImageFormat::kExr;
      image.channels = ramp ? 3 : 1;
      image.pixels = noise::colourValues(field, lo, hi, ramp ? &*ramp : nullptr);
      if (ramp && !exr) io::encodeSrgb(image, io::SrgbPrecision::kFloat);
      image.metadata = meta;
      image.metadata.emplace_back("proc:kind", ramp ? "colour" : "value");
      image.metadata.emplace_back("proc:range", cat(shortest(lo), ",", shortest(hi)));
      io::writeImage(o.out, image, pixelType(o.out, o.bits, exrHalf(o)), progress.get(), report.outputs());
      report.addOutput(ramp ? "colour" : "value", o.out, ramp && !exr ? "sRGB" : "linear", width, height);
    }
    if (!o.height.empty()) {
      StageTimer timer(&stats, "write height");
      const bool floating = io::imageFormatFromPath(o.height) == io::ImageFormat::kExr;
      io::Metadata m = meta;
      m.emplace_back("proc:kind", "height");
      io::HeightMapWriteOptions hw;
      hw.exrHalf = exrHalf(o);
      hw.range = std::pair(lo, hi);
      io::writeHeightMap(o.height, field, std::move(m), hw, progress.get(), report.outputs());
      report.addOutput(
          "height", o.height,
          floating ? (hw.exrHalf ? "half" : "float") : cat("16-bit, ", o.range, " mapped to [0,1]"), width,
          height);
    }
    if (!o.bump.empty()) {
      StageTimer timer(&stats, "write bump");
      io::Metadata m = meta;
      m.emplace_back("proc:kind", "bump");
      io::HeightMapWriteOptions hw;
      hw.exrHalf = exrHalf(o);
      hw.range = std::pair(lo, hi);
      hw.normaliseFloat = true;
      io::writeHeightMap(o.bump, field, std::move(m), hw, progress.get(), report.outputs());
      report.addOutput("bump", o.bump, "16-bit", width, height);
    }
    if (!o.normal.empty()) {
      StageTimer timer(&stats, "normal map");
      // Analytic gradient → tangent-space normal; heights are value × height-scale.
      io::Image image;
      image.width = width, image.height = height, image.channels = 3;
      image.pixels = maps::encodeNormals(maps::normalMapFromGradient(
          gradient, o.heightScale,
          o.convention == "directx" ? maps::NormalConvention::kDirectX : maps::NormalConvention::kOpenGL));
      image.metadata = meta;
      image.metadata.emplace_back("proc:kind", "normal");
      image.metadata.emplace_back("proc:normal_convention", o.convention);
      image.metadata.emplace_back("proc:height_scale", shortest(o.heightScale));
      io::writeImage(o.normal, image, pixelType(o.normal, 16, exrHalf(o)), progress.get(), report.outputs());
      report.addOutput("normal", o.normal, o.convention + ", analytic gradient", width, height);
    }
  });
  report.finish(total.seconds());
  return 0;
}

}  // namespace

Verb registerNoise(CLI::App& app) {
  auto options = std::make_shared<NoiseOptions>();
  auto sampleOptions = std::make_shared<SampleOptions>();
  CLI::App* cmd = app.add_subcommand("noise", "Perlin, fractal and cellular noise; procedural textures");
  addFractalOptions(*cmd, options->fractal);
  NoiseOptions& o = *options;
  const auto* g = "Image";
  cmd->add_option("--size", o.size, "Image size N or WxH")->capture_default_str()->group(g);
  cmd->add_flag("--tileable", o.tileable, "Repeat exactly across the image edges")->group(g);
  cmd->add_option("--origin", o.origin, "X,Y: input coordinate of the image's top-left corner")
      ->capture_default_str()
      ->group(g);
  cmd->add_option("--extent", o.extent, "Input units across the image width")
      ->capture_default_str()
      ->group(g);
  cmd->add_option("--z", o.z, "z of the slice (3D/4D noise)")->capture_default_str()->group(g);
  cmd->add_option("--w", o.w, "w of the slice (4D noise)")->capture_default_str()->group(g);
  cmd->add_option("--preset", o.preset, "Procedural texture: marble, wood, clouds, granite")->group(g);
  cmd->add_option("--ramp", o.ramp,
                  "Colour ramp: a name (grey, marble, wood, clouds, granite, terrain, fire) or stops "
                  "0:#000000,1:#ffffff")
      ->group(g);
  cmd->add_option("-o,--out", o.out, "Image: colour through the ramp, else the value as grey")
      ->group("Outputs");
  cmd->add_option("--height", o.height,
                  "Height map: EXR float values, or 16-bit with the bound mapped to [0,1]")
      ->group("Outputs");
  cmd->add_option("--normal", o.normal, "Normal map from the analytic gradient")->group("Outputs");
  cmd->add_option("--normal-convention", o.convention, "opengl (Y+) or directx (Y-)")
      ->capture_default_str()
      ->check(CLI::IsMember({"opengl", "directx"}))
      ->group("Outputs");
  cmd->add_option("--height-scale", o.heightScale,
                  "Normal map strength: height = value x scale (input units)")
      ->capture_default_str()
      ->group("Outputs");
  cmd->add_option("--bump", o.bump, "Bump map: value normalised to [0,1], 16-bit")->group("Outputs");
  cmd->add_option("--range", o.range,
                  "What integer images map to [0,1]: bound (the guaranteed bound: tiles and runs agree) or "
                  "observed (this image's min..max: more contrast)")
      ->capture_default_str()
      ->check(CLI::IsMember({"bound", "observed"}))
      ->group("Outputs");
  o.bitsOption =
      cmd->add_option("--bits", o.bits, "Bits per channel of PNG/TIFF images (8 or 16); 16 makes EXR half")
          ->capture_default_str()
          ->check(CLI::IsMember({8, 16}))
          ->group("Outputs");
  cmd->add_flag("--exact-deviation", o.exactDeviation,
                "Stats: also run the double path on every sample and report the measured maximum "
                "deviation from it (simd_max_deviation) instead of the analytic bound; costs the double "
                "path's time (values only: --normal and --preset already run the double path)")
      ->group(g);
  addCommonOptions(*cmd, o.common);
  addOutputOptions(*cmd, o.common);
  cmd->footer(kNoiseFooter);

  CLI::App* sample = cmd->add_subcommand("sample", "Evaluate points from stdin: value and gradient per line");
  addFractalOptions(*sample, sampleOptions->fractal);
  addCommonOptions(*sample, sampleOptions->common);
  sample->footer(kSampleFooter);

  return {cmd, [options, sampleOptions, sample] {
            return sample->parsed() ? runSample(*sampleOptions) : runNoise(*options);
          }};
}

}  // namespace proc::cli
