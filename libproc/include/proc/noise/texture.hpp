// Procedural textures after Perlin (1985), "An Image Synthesizer": a scalar
// pattern t ∈ [0, 1] built from noise, coloured through a ramp.
//   marble   t = ½ + ½ sin(2π (x·stripes + k·turbulence(p)))   veined bands
//   wood     t = ½ + ½ sin(2π (rings·r + k·fbm(p))), r = |(x, y) − centre|
//   clouds   t = ½ + ½ fbm(p) / bound · contrast, clamped       soft cumulus
//   granite  t = turbulence(p) / bound, high frequency          speckle
// The same scalar drives height, bump and normal maps (its analytic
// gradient gives the normals), so a texture and its relief always agree.
#pragma once
#include "proc/core/color.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "proc/core/grid.hpp"
#include "proc/core/types.hpp"
#include "proc/noise/fractal_sum.hpp"

namespace proc::noise {

/// Piecewise-linear colour ramp: stops at positions in [0, 1], colours given
/// as sRGB and interpolated in linear light.
class Ramp {
 public:
  struct Stop {
    double position;
    vec3 linear;  ///< linear RGB
  };

  /// "grey", "marble", "wood", "clouds", "granite", "terrain", "fire"; nullopt otherwise.
  static std::optional<Ramp> named(std::string_view name);
  static std::string_view names();  ///< for help and errors
  /// "0:#000000,0.5:#ff8000,1:#ffffff" (positions increasing in [0, 1], at
  /// least two stops). Throws Error(kUsage) naming the bad stop.
  static Ramp parse(std::string_view text);
  /// What a --ramp argument means: a name from names() if it is one, else
  /// stops as parse() reads them when the text has a ':'. Throws
  /// Error(kUsage) "--ramp: unknown ramp 'x' (named: …; or stops like …)"
  /// for any other text, and parse()'s errors for bad stops.
  static Ramp fromText(std::string_view text);

  /// Linear RGB at t (clamped to [0, 1]).
  vec3 at(double t) const;
  const std::vector<Stop>& stops() const { return stops_; }

 private:
  std::vector<Stop> stops_;
};

/// An image of `values`: each mapped from [lo, hi] onto t ∈ [0, 1] (t =
/// float((v − lo)/(hi − lo)) clamped, in double; 0.5 everywhere when hi ≤
/// lo), then without a ramp t itself (one channel), with one ramp->at(t)
/// (linear RGB). out[(y·width + x)·channels + c]. Serial, one pass.
std::vector<float> colourValues(const Grid<float>& values, double lo, double hi, const Ramp* ramp);

using proc::linearToSrgb;
using proc::srgbToLinear;

enum class Preset { kMarble, kWood, kClouds, kGranite };
std::optional<Preset> parsePreset(std::string_view name);
std::string_view presetName(Preset p);
std::string_view presetNames();

/// The fractal a preset uses (type, octaves, frequency…), for `seed`.
FractalParams presetFractal(Preset preset, std::uint64_t seed);
/// The preset's default ramp.
Ramp presetRamp(Preset preset);

class Texture {
 public:
  /// `fractal` usually comes from presetFractal (and may be edited).
  Texture(Preset preset, const FractalParams& fractal);

  /// The pattern t ∈ [0, 1] at (x, y, z), with its gradient.
  Sample pattern(double x, double y, double z = 0) const;
  /// The pattern band-limited for a sample spacing of `footprint` units:
  /// the fractal's octaves (Fractal::filteredValue), and marble's stripes and
  /// wood's rings faded to their mean (½) as they pass the Nyquist limit.
  /// footprint ≤ 0: pattern(x, y, z).value.
  double filteredPattern(double x, double y, double z, double footprint) const;
  const Fractal& fractal() const { return fractal_; }
  Preset preset() const { return preset_; }

 private:
  Preset preset_;
  Fractal fractal_;
};

}  // namespace proc::noise
