// Fractal sums of noise: octaves of improved Perlin noise (or cellular
// noise), each with its guaranteed output bound, analytic gradients, domain
// warping and exactly tileable variants. (Also called fractal noise, octave
// noise, fBm — fractional Brownian motion — or spectral synthesis; Perlin,
// "An Image Synthesizer", SIGGRAPH 1985; turbulence |n|; Musgrave's ridged
// multifractal in Ebert et al., "Texturing and Modeling", 1994/2003.)
//
// Octave k samples the base noise at frequency f_k = frequency · lacunarity^k
// with amplitude a_k = gain^k, shifted by a per-octave offset (hashed from the
// seed; octave 0 is not shifted) so octaves do not share lattice zeros:
//   fbm        Σ a_k n_k                         ∈ [−B Σa_k, B Σa_k]
//   turbulence Σ a_k |n_k|                       ∈ [0, B Σa_k]
//   billow     Σ a_k (2|n_k| − 1)                ∈ [−Σa_k, (2B − 1) Σa_k]
//   ridged     Musgrave's ridged multifractal: s_k = (offset − |n_k|)² · w_k,
//              w_k = clamp(s_{k−1}·ridgeGain, 0, 1), w_0 = 1, summed with a_k
//                                 ∈ [0, max(offset², (offset − B)²) Σa_k]
// with B the base noise bound (kBound2/3/4, cellularBound). Gain may be given
// as a Hurst exponent instead: gain = lacunarity^(−H); gain 0.5 at lacunarity 2
// is H = 1, very smooth; H = 0 keeps every octave at full amplitude.
//
// Octaves whose amplitude falls below 2^−60 of the first, or whose frequency
// exceeds 2^40 times the base (below double resolution: they alias at any
// sampling and add nothing but cost), are dropped; octavesUsed() says how many
// remain.
//
// Tileable: with `tile` set, the pattern repeats every tile.x × tile.y units
// (and tile.z, tile.w) of the input. Each octave's frequency is rounded so
// that f_k · tile is an integer number of lattice cells, and that integer is
// the octave's lattice period: values and gradients match across the seam
// exactly, with no blending.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "proc/noise/cellular.hpp"
#include "proc/noise/perlin.hpp"
#include "proc/noise/permutation.hpp"

namespace proc::noise {

enum class FractalType { kPerlin, kFbm, kTurbulence, kBillow, kRidged, kCellular };
/// The weight band-limiting gives an octave of frequency f (cells per unit)
/// whose value stands for its average over a footprint `footprint` units
/// wide: the best linear estimate of that average from the value at the
/// centre, ρ(f·footprint) = E[n·box n]/E[n²], measured for improved Perlin
/// noise (bench/noise_filter_study.cpp) and fitted by a Gaussian; 0 past
/// where ρ falls below ~1%. `folded`: for |n| terms (turbulence, billow,
/// ridged), whose fold doubles the frequencies.
double octaveWeight(double frequency, double footprint, bool folded);

std::optional<FractalType> parseFractalType(std::string_view name);
std::string_view fractalTypeName(FractalType type);

struct FractalParams {
  FractalType type = FractalType::kFbm;
  int dimensions = 3;        ///< 2, 3 or 4 (cellular: 2 or 3)
  int octaves = 8;           ///< 1 … 64 (kPerlin: always 1)
  double frequency = 1.0;    ///< ≥ 0, lattice cells per input unit at octave 0
  double lacunarity = 2.0;   ///< ≥ 1
  double gain = 0.5;         ///< ≥ 0 (≤ 1 keeps the sum convergent)
  double ridgeOffset = 1.0;  ///< Musgrave's offset (ridged)
  double ridgeGain = 2.0;    ///< Musgrave's gain (ridged)
  double warp = 0.0;         ///< domain-warp amplitude in input units (0 = none)
  std::uint64_t seed = 0;
  bool referencePermutation = true;  ///< Perlin's table (the seed then only shifts octaves)
  Distance cellularMetric = Distance::kEuclidean;
  CellularReturn cellularReturn = CellularReturn::kF1;
  /// Tile size per axis in input units (0 = not tileable on that axis).
  double tile[4] = {0, 0, 0, 0};
};

/// Throws Error(kInput) naming the parameter for values outside the ranges above.
void validate(const FractalParams& params);

struct Sample {
  double value = 0;
  double gradient[4] = {0, 0, 0, 0};  ///< ∂value/∂(x, y, z, w) of the input coordinates
};

class Fractal {
 public:
  explicit Fractal(const FractalParams& params);

  const FractalParams& params() const { return params_; }
  const Permutation& permutation() const { return perm_; }
  int octavesUsed() const { return int(octaves_.size()); }
  /// Guaranteed bound: every value lies in [min, max].
  double boundMin() const { return boundMin_; }
  double boundMax() const { return boundMax_; }

  /// The value at (x, y, z, w); unused coordinates are ignored.
  double value(double x, double y, double z = 0, double w = 0) const;
  /// Value and analytic gradient.
  Sample sample(double x, double y, double z = 0, double w = 0) const;
  /// The value band-limited for a footprint `footprint` input units wide
  /// (a pixel's): each octave weighted by octaveWeight, the rest of it its
  /// mean term (Norton, Rockwood & Skolmoski 1982, "clamping", with the
  /// weight measured rather than a step); octaves past the cut are not
  /// evaluated. footprint ≤ 0: value().
  double filteredValue(double x, double y, double z, double w, double footprint) const;
  /// Octaves filteredValue evaluates at this footprint.
  int octavesFor(double footprint) const;
  /// Whether the terms are folded (|n|: turbulence, billow, ridged).
  bool folded() const {
    return params_.type == FractalType::kTurbulence || params_.type == FractalType::kBillow ||
           params_.type == FractalType::kRidged;
  }

  struct Octave {
    double frequency;
    double amplitude;
    double offset[4];
    Period period;    ///< lattice period of this octave (tileable), else 0
    double scale[4];  ///< lattice cells per input unit per axis (frequency, or period / tile)
  };
  const std::vector<Octave>& octaves() const { return octaves_; }
  /// Base noise bound B.
  double baseBound() const { return baseBound_; }

 private:
  Sample unwarped(const double* p) const;
  Sample base(const Octave& o, const double* p) const;
  double unwarpedValue(const double* p) const;
  double baseValue(const Octave& o, const double* p) const;
  double term(double n, std::size_t k, double& signal) const;

  FractalParams params_;
  Permutation perm_;
  std::vector<Octave> octaves_;
  double baseBound_ = 1;
  double boundMin_ = 0, boundMax_ = 0;
  double termMean_ = 0;               ///< E of one octave's term (see filteredValue)
  std::vector<double> tailMean_;      ///< Σ_{j ≥ k} a_j · termMean_
  std::unique_ptr<Fractal> warp_[3];  ///< displacement fields, one per warped axis
};

}  // namespace proc::noise
