// Options shared by proc noise and proc noise sample, and their translation
// into noise::FractalParams.
#include <algorithm>
#include <cmath>

#include "noise_options.hpp"
#include "proc/core/error.hpp"
#include "proc/core/format.hpp"

namespace proc::cli {

namespace {

const char* const kGainHelp =
    "Amplitude ratio between octaves (0…1). Or give --hurst H: gain = lacunarity^-H; "
    "gain 0.5 at lacunarity 2 is H = 1, very smooth; H = 0 keeps all octaves at full strength";

}  // namespace

void addFractalOptions(CLI::App& cmd, NoiseFractalOptions& o) {
  const auto* g = "Noise";
  cmd.add_option("--type", o.type, "perlin, fbm, turbulence, billow, ridged, cellular")
      ->capture_default_str()
      ->check(CLI::IsMember({"perlin", "fbm", "turbulence", "billow", "ridged", "cellular"}))
      ->group(g);
  cmd.add_option("--dimensions", o.dimensions, "Noise dimension: 2, 3 or 4 (images are z/w slices)")
      ->capture_default_str()
      ->group(g);
  cmd.add_option("--octaves", o.octaves, "Octaves (1…64)")->capture_default_str()->group(g);
  cmd.add_option("--frequency", o.frequency, "Lattice cells per unit at octave 0 (images: per texture width)")
      ->capture_default_str()
      ->group(g);
  cmd.add_option("--lacunarity", o.lacunarity, "Frequency ratio between octaves (>= 1)")
      ->capture_default_str()
      ->group(g);
  auto* gain = cmd.add_option("--gain", o.gain, kGainHelp)->group(g);
  cmd.add_option("--hurst", o.hurst, "Hurst exponent H >= 0 instead of --gain (gain = lacunarity^-H)")
      ->excludes(gain)
      ->group(g);
  cmd.add_option("--seed", o.seed, "Seed: a shuffled permutation (default: Perlin's reference permutation)")
      ->group(g);
  cmd.add_option("--warp", o.warp, "Domain-warp amplitude in input units (0 = none)")
      ->capture_default_str()
      ->group(g);
  cmd.add_option("--ridge-offset", o.ridgeOffset, "Ridged multifractal offset")
      ->capture_default_str()
      ->group(g);
  cmd.add_option("--ridge-gain", o.ridgeGain, "Ridged multifractal gain")->capture_default_str()->group(g);
  cmd.add_option("--distance", o.distance, "Cellular metric: euclidean, manhattan, chebyshev")
      ->capture_default_str()
      ->check(CLI::IsMember({"euclidean", "manhattan", "chebyshev"}))
      ->group(g);
  cmd.add_option("--period", o.period,
                 "PX,PY[,PZ[,PW]]: integer lattice periods of octave 0 (tileable noise in input space)")
      ->group(g);
  cmd.add_option("--cellular", o.cellular, "Cellular value: f1, f2, f2-f1")
      ->capture_default_str()
      ->check(CLI::IsMember({"f1", "f2", "f2-f1"}))
      ->group(g);
}

noise::FractalParams toParams(const NoiseFractalOptions& o) {
  noise::FractalParams p;
  p.type = *noise::parseFractalType(o.type);
  p.dimensions = o.dimensions;
  p.octaves = o.octaves;
  p.frequency = o.frequency;
  p.lacunarity = o.lacunarity;
  if (o.hurst) {
    if (!(*o.hurst >= 0 && std::isfinite(*o.hurst)))
      throw Error(ErrorKind::kUsage, cat("--hurst must be a finite number >= 0, got ", shortest(*o.hurst)));
    p.gain = std::pow(o.lacunarity, -*o.hurst);
  } else if (o.gain) {
    p.gain = *o.gain;
  }
  if (o.seed) {
    p.seed = parseSeed(*o.seed);
    p.referencePermutation = false;
  }
  p.warp = o.warp;
  p.ridgeOffset = o.ridgeOffset;
  p.ridgeGain = o.ridgeGain;
  p.cellularMetric = *noise::parseDistance(o.distance);
  p.cellularReturn = *noise::parseCellularReturn(o.cellular);
  if (!o.period.empty()) {
    const auto periods = parseIntegers(o.period, "--period",
                                       std::size_t(std::count(o.period.begin(), o.period.end(), ',') + 1));
    if (periods.size() < 2 || periods.size() > 4)
      throw Error(ErrorKind::kUsage, "--period: expected 2 to 4 comma-separated integers");
    if (!(p.frequency > 0)) throw Error(ErrorKind::kUsage, "--period needs a positive --frequency");
    for (std::size_t i = 0; i < periods.size(); ++i) {
      if (periods[i] < 1)
        throw Error(ErrorKind::kUsage, cat("--period: periods must be >= 1 lattice cells, got ", periods[i]));
      p.tile[i] = double(periods[i]) / p.frequency;
    }
  }
  try {
    noise::validate(p);
  } catch (const Error& e) {
    throw Error(ErrorKind::kUsage, e.message());
  }
  return p;
}

}  // namespace proc::cli
