// The noise options shared by `proc noise` and `proc noise sample`
// (noise_options.cpp), and the sample sub-verb (noise_sample.cpp).
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "common.hpp"
#include "proc/noise/fractal_sum.hpp"

namespace proc::cli {

struct NoiseFractalOptions {
  NoiseFractalOptions(std::string t, int o, double f) : type(std::move(t)), octaves(o), frequency(f) {}
  std::string type;
  int dimensions = 3;
  int octaves;
  double frequency;
  double lacunarity = 2.0;
  std::optional<double> gain;
  std::optional<double> hurst;
  std::optional<std::string> seed;
  double warp = 0;
  double ridgeOffset = 1.0, ridgeGain = 2.0;
  std::string distance = "euclidean";
  std::string cellular = "f1";
  std::string period;
};

struct SampleOptions {
  NoiseFractalOptions fractal{"perlin", 1, 1.0};
  CommonOptions common;
};

void addFractalOptions(CLI::App& cmd, NoiseFractalOptions& o);
/// The library's parameters; throws Error(kUsage) for inconsistent options.
noise::FractalParams toParams(const NoiseFractalOptions& o);

extern const char* const kSampleFooter;
/// proc noise sample: points from stdin, value and gradient per line.
int runSample(SampleOptions& o);

}  // namespace proc::cli
