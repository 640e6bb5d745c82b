#include "proc/noise/fractal_sum.hpp"

#include <algorithm>
#include <cmath>

#include "proc/core/enum_names.hpp"
#include "proc/core/error.hpp"
#include "proc/core/format.hpp"
#include "proc/core/rng.hpp"

namespace proc::noise {

namespace {
constexpr std::uint64_t kOffsetLevel = 0x4F464653;  // "OFFS"
constexpr std::uint64_t kWarpSeed = 0x57415250;     // "WARP"
constexpr double kMinRelativeAmplitude = 0x1p-60;
constexpr double kMaxRelativeFrequency = 0x1p40;
}  // namespace

namespace {
constexpr auto kFractalTypeNames = enumNames<FractalType>({{FractalType::kPerlin, "perlin"},
                                                           {FractalType::kFbm, "fbm"},
                                                           {FractalType::kTurbulence, "turbulence"},
                                                           {FractalType::kBillow, "billow"},
                                                           {FractalType::kRidged, "ridged"},
                                                           {FractalType::kCellular, "cellular"}});
}  // namespace

std::optional<FractalType> parseFractalType(std::string_view name) { return kFractalTypeNames.parse(name); }

std::string_view fractalTypeName(FractalType value) { return kFractalTypeNames.name(value); }

void validate(const FractalParams& p) {
  const bool cellular = p.type == FractalType::kCellular;
  if (p.dimensions < 2 || p.dimensions > (cellular ? 3 : 4))
    throwInput("dimensions must be 2, 3", cellular ? "" : " or 4", " for ", fractalTypeName(p.type),
               " noise, got ", p.dimensions);
  if (p.octaves < 1 || p.octaves > 64) throwInput("octaves must be 1 … 64, got ", p.octaves);
  if (!(p.frequency >= 0 && p.frequency <= 1e15))
    throwInput("frequency must be within [0, 1e15], got ", shortest(p.frequency));
  if (!(p.lacunarity >= 1 && p.lacunarity <= 1e3))
    throwInput("lacunarity must be within [1, 1000], got ", shortest(p.lacunarity));
  if (!(p.gain >= 0 && p.gain <= 1)) throwInput("gain must be within [0, 1], got ", shortest(p.gain));
  if (!(std::isfinite(p.ridgeOffset) && std::fabs(p.ridgeOffset) <= 1e6))
    throwInput("ridge offset must be finite, got ", shortest(p.ridgeOffset));
  if (!(p.ridgeGain >= 0 && p.ridgeGain <= 1e6))
    throwInput("ridge gain must be within [0, 1e6], got ", shortest(p.ridgeGain));
  if (!(p.warp >= 0 && p.warp <= 1e12)) throwInput("warp must be within [0, 1e12], got ", shortest(p.warp));
  for (double t : p.tile)
    if (!(t >= 0 && t <= 1e12)) throwInput("tile size must be within [0, 1e12], got ", shortest(t));
}

Fractal::Fractal(const FractalParams& params)
    : params_(params),
      perm_(params.referencePermutation ? Permutation::reference() : Permutation(params.seed)) {
  validate(params_);
  const bool single = params_.type == FractalType::kPerlin;
  const int n = single ? 1 : params_.octaves;
  if (params_.type == FractalType::kCellular)
    baseBound_ = cellularBound(params_.dimensions, params_.cellularMetric, params_.cellularReturn);
  else
    baseBound_ = params_.dimensions == 2 ? kBound2 : params_.dimensions == 3 ? kBound3 : kBound4;

  double amplitude = 1.0, frequency = params_.frequency;
  for (int k = 0; k < n; ++k) {
    if (k > 0 && (amplitude < kMinRelativeAmplitude ||
                  (params_.frequency > 0 && frequency > kMaxRelativeFrequency * params_.frequency)))
      break;
    Octave o{};
    o.amplitude = amplitude;
    o.frequency = frequency;
    for (int i = 0; i < 4; ++i) {
      o.offset[i] = k == 0 ? 0.0 : 256.0 * rng::uniform(params_.seed, k, i, kOffsetLevel);
      const double tile = params_.tile[i];
      if (tile > 0) {
        // Round so the tile holds a whole number of this octave's cells.
        const double cells = std::max(1.0, std::round(frequency * tile));
        std::int64_t* period = i == 0   ? &o.period.x
                               : i == 1 ? &o.period.y
                               : i == 2 ? &o.period.z
                                        : &o.period.w;
        *period = std::int64_t(cells);
      }
    }
    // A tiled axis samples the lattice at period / tile instead of the
    // octave's frequency.
    const std::int64_t periods[4] = {o.period.x, o.period.y, o.period.z, o.period.w};
    for (int i = 0; i < 4; ++i)
      o.scale[i] = params_.tile[i] > 0 ? double(periods[i]) / params_.tile[i] : o.frequency;
    octaves_.push_back(o);
    amplitude *= params_.gain;
    frequency *= params_.lacunarity;
  }
  double sum = 0;
  for (const Octave& o : octaves_) sum += o.amplitude;
  const double b = baseBound_;
  switch (params_.type) {
    case FractalType::kPerlin:
    case FractalType::kFbm: boundMin_ = -b * sum, boundMax_ = b * sum; break;
    case FractalType::kTurbulence: boundMin_ = 0, boundMax_ = b * sum; break;
    case FractalType::kBillow: boundMin_ = -sum, boundMax_ = std::max(1.0, 2 * b - 1) * sum; break;
    case FractalType::kRidged: {
      // offset − |n| ranges over [offset − B, offset]; weights are ≤ 1.
      const double lo = params_.ridgeOffset - b, hi = params_.ridgeOffset;
      const double top = std::max(lo * lo, hi * hi);
      boundMin_ = 0, boundMax_ = top * sum;
      break;
    }
    case FractalType::kCellular: boundMin_ = 0, boundMax_ = b * sum; break;
  }
  // Each octave's mean term (what a band-limited sum puts in place of an
  // octave too fine for its footprint): E[v] of the base noise over 4096
  // hashed points, v as the type's term (ridged without its weight).
  // Gradient noise has mean 0 by symmetry: fBm and Perlin need no samples.
  if (params_.type != FractalType::kPerlin && params_.type != FractalType::kFbm) {
    constexpr int kPoints = 4096;
    double mean = 0;
    const Octave o0 = octaves_.front();
    for (int i = 0; i < kPoints; ++i) {
      double q[4];
      for (int a = 0; a < 4; ++a)
        q[a] = 1000.0 * rng::uniform(0x3EA9ull, i, a, 0) / std::max(o0.frequency, 1e-300);
      double none = 0;
      mean += term(baseValue(o0, q), 0, none);  // octave 0: the ridged weight is 1
    }
    termMean_ = mean / kPoints;
  }
  tailMean_.assign(octaves_.size() + 1, 0.0);
  for (std::size_t k = octaves_.size(); k-- > 0;)
    tailMean_[k] = tailMean_[k + 1] + octaves_[k].amplitude * termMean_;
  if (params_.warp > 0) {
    FractalParams w = params_;
    w.type = FractalType::kFbm;
    w.warp = 0;
    w.octaves = std::min(params_.octaves, 4);
    w.gain = 0.5;
    w.lacunarity = 2.0;
    for (int axis = 0; axis < std::min(params_.dimensions, 3); ++axis) {
      w.seed = rng::mix64(params_.seed ^ (kWarpSeed + std::uint64_t(axis)));
      w.referencePermutation = false;
      warp_[axis] = std::make_unique<Fractal>(w);
    }
  }
}

// Octave o of the base noise at input p (value and gradient w.r.t. p).
Sample Fractal::base(const Octave& o, const double* p) const {
  const int d = params_.dimensions;
  const double* scale = o.scale;
  double q[4];
  for (int i = 0; i < 4; ++i) q[i] = p[i] * scale[i] + o.offset[i];
  Sample s;
  if (params_.type == FractalType::kCellular) {
    const Cellular c = d == 2 ? cellular2(params_.seed, q[0], q[1], params_.cellularMetric, o.period)
                              : cellular3(params_.seed, q[0], q[1], q[2], params_.cellularMetric, o.period);
    const CellularReturn r = params_.cellularReturn;
    s.value = r == CellularReturn::kF1 ? c.f1 : r == CellularReturn::kF2 ? c.f2 : c.f2 - c.f1;
    for (int i = 0; i < d; ++i) {
      const double g = r == CellularReturn::kF1   ? c.g1[i]
                       : r == CellularReturn::kF2 ? c.g2[i]
                                                  : c.g2[i] - c.g1[i];
      s.gradient[i] = g * scale[i];
    }
    return s;
  }
  if (d == 2) {
    const Noise2 n = perlin2Grad(perm_, q[0], q[1], o.period);
    s.value = n.value, s.gradient[0] = n.dx, s.gradient[1] = n.dy;
  } else if (d == 3) {
    const Noise3 n = perlin3Grad(perm_, q[0], q[1], q[2], o.period);
    s.value = n.value, s.gradient[0] = n.dx, s.gradient[1] = n.dy, s.gradient[2] = n.dz;
  } else {
    const Noise4 n = perlin4Grad(perm_, q[0], q[1], q[2], q[3], o.period);
    s.value = n.value, s.gradient[0] = n.dx, s.gradient[1] = n.dy, s.gradient[2] = n.dz, s.gradient[3] = n.dw;
  }
  for (int i = 0; i < 4; ++i) s.gradient[i] *= scale[i];
  return s;
}

Sample Fractal::unwarped(const double* p) const {
  Sample total;
  // Ridged (Musgrave): signal_k = (offset − |n_k|)² · weight_k with
  // weight_k = clamp(gain · signal_{k−1}, 0, 1), weight_0 = 1; the gradient
  // follows the weights through the chain rule.
  double signal = 0, signalGrad[4] = {0, 0, 0, 0};
  for (std::size_t k = 0; k < octaves_.size(); ++k) {
    const Octave& o = octaves_[k];
    const Sample n = base(o, p);
    double v = 0, grad[4] = {0, 0, 0, 0};
    switch (params_.type) {
      case FractalType::kPerlin:
      case FractalType::kFbm:
      case FractalType::kCellular:
        v = n.value;
        for (int i = 0; i < 4; ++i) grad[i] = n.gradient[i];
        break;
      case FractalType::kTurbulence:
        v = std::fabs(n.value);
        for (int i = 0; i < 4; ++i) grad[i] = (n.value < 0 ? -1 : 1) * n.gradient[i];
        break;
      case FractalType::kBillow:
        v = 2 * std::fabs(n.value) - 1;
        for (int i = 0; i < 4; ++i) grad[i] = (n.value < 0 ? -2 : 2) * n.gradient[i];
        break;
      case FractalType::kRidged: {
        double weight = 1, weightGrad[4] = {0, 0, 0, 0};
        if (k > 0) {
          const double raw = signal * params_.ridgeGain;
          weight = std::clamp(raw, 0.0, 1.0);
          if (raw > 0 && raw < 1)
            for (int i = 0; i < 4; ++i) weightGrad[i] = params_.ridgeGain * signalGrad[i];
        }
        const double r = params_.ridgeOffset - std::fabs(n.value);
        const double sign = n.value < 0 ? -1 : 1;
        v = r * r * weight;
        for (int i = 0; i < 4; ++i) grad[i] = -2 * r * sign * n.gradient[i] * weight + r * r * weightGrad[i];
        signal = v;
        for (int i = 0; i < 4; ++i) signalGrad[i] = grad[i];
        break;
      }
    }
    total.value += o.amplitude * v;
    for (int i = 0; i < 4; ++i) total.gradient[i] += o.amplitude * grad[i];
  }
  return total;
}

Sample Fractal::sample(double x, double y, double z, double w) const {
  double p[4] = {x, y, z, w};
  if (!warp_[0]) return unwarped(p);
  // q = p + warp · (w_i(p) / B_i): each displacement field normalised to [−1, 1].
  const int axes = std::min(params_.dimensions, 3);
  double q[4] = {x, y, z, w};
  Sample field[3];
  for (int i = 0; i < axes; ++i) {
    field[i] = warp_[i]->sample(x, y, z, w);
    q[i] += params_.warp * field[i].value / warp_[i]->boundMax();
  }
  const Sample inner = unwarped(q);
  Sample s;
  s.value = inner.value;
  // ∂v/∂p_j = ∂v/∂q_j + warp/B_i · Σ_i ∂v/∂q_i · ∂w_i/∂p_j.
  for (int j = 0; j < 4; ++j) {
    s.gradient[j] = inner.gradient[j];
    for (int i = 0; i < axes; ++i)
      s.gradient[j] += inner.gradient[i] * params_.warp / warp_[i]->boundMax() * field[i].gradient[j];
  }
  return s;
}

// Value only: the same sums without gradients (about half the work).
double Fractal::baseValue(const Octave& o, const double* p) const {
  if (params_.type == FractalType::kCellular) return base(o, p).value;
  switch (params_.dimensions) {
    case 2: return perlin2(perm_, p[0] * o.scale[0] + o.offset[0], p[1] * o.scale[1] + o.offset[1], o.period);
    case 3:
      return perlin3(perm_, p[0] * o.scale[0] + o.offset[0], p[1] * o.scale[1] + o.offset[1],
                     p[2] * o.scale[2] + o.offset[2], o.period);
    default:
      return perlin4(perm_, p[0] * o.scale[0] + o.offset[0], p[1] * o.scale[1] + o.offset[1],
                     p[2] * o.scale[2] + o.offset[2], p[3] * o.scale[3] + o.offset[3], o.period);
  }
}

// Octave k's term of the sum from its noise value n; `signal` carries the
// ridged multifractal's previous term (its weight).
double Fractal::term(double n, std::size_t k, double& signal) const {
  switch (params_.type) {
    case FractalType::kPerlin:
    case FractalType::kFbm:
    case FractalType::kCellular: return n;
    case FractalType::kTurbulence: return std::fabs(n);
    case FractalType::kBillow: return 2 * std::fabs(n) - 1;
    case FractalType::kRidged: {
      const double weight = k > 0 ? std::clamp(signal * params_.ridgeGain, 0.0, 1.0) : 1.0;
      const double r = params_.ridgeOffset - std::fabs(n);
      signal = r * r * weight;
      return signal;
    }
  }
  return n;
}

double Fractal::unwarpedValue(const double* p) const {
  double total = 0, signal = 0;
  for (std::size_t k = 0; k < octaves_.size(); ++k) {
    const Octave& o = octaves_[k];
    const double n = baseValue(o, p);
    const double v = term(n, k, signal);
    total += o.amplitude * v;
  }
  return total;
}

double Fractal::value(double x, double y, double z, double w) const {
  double p[4] = {x, y, z, w};
  if (!warp_[0]) return unwarpedValue(p);
  const int axes = std::min(params_.dimensions, 3);
  double q[4] = {x, y, z, w};
  for (int i = 0; i < axes; ++i) q[i] += params_.warp * warp_[i]->value(x, y, z, w) / warp_[i]->boundMax();
  return unwarpedValue(q);
}

}  // namespace proc::noise

namespace proc::noise {

namespace {
// Widths (lattice cells) of the Gaussian fits to ρ (see octaveWeight), and
// where the weight reaches 0 (x/a = 2.1: exp(−4.4) = 1.2%).
constexpr double kPlainWidth = 1.355, kFoldedWidth = 0.9, kCut = 2.1;
}  // namespace

double octaveWeight(double frequency, double footprint, bool folded) {
  // ρ(x) ≈ exp(−(x/a)²) for a box x cells wide, a fitted to the measured
  // correlation (bench/noise_filter_study.cpp), shifted to reach 0 at kCut.
  const double a = folded ? kFoldedWidth : kPlainWidth;
  const double x = frequency * footprint / a;
  if (!(x > 0)) return 1.0;
  if (x >= kCut) return 0.0;
  static const double floor = std::exp(-kCut * kCut);
  return (std::exp(-x * x) - floor) / (1 - floor);
}

double Fractal::filteredValue(double x, double y, double z, double w, double footprint) const {
  if (!(footprint > 0) || !std::isfinite(footprint)) return value(x, y, z, w);
  double p[4] = {x, y, z, w};
  if (warp_[0]) {
    // The warp displaces; its own detail is kept (it moves the pattern, it
    // does not add frequencies of its own at the footprint's scale).
    const int axes = std::min(params_.dimensions, 3);
    for (int i = 0; i < axes; ++i) p[i] += params_.warp * warp_[i]->value(x, y, z, w) / warp_[i]->boundMax();
  }
  const bool folded = this->folded();
  double total = 0, signal = 0;
  for (std::size_t k = 0; k < octaves_.size(); ++k) {
    const Octave& o = octaves_[k];
    const double f = std::max({o.scale[0], o.scale[1], o.scale[2], o.scale[3]});
    const double wk = octaveWeight(f, footprint, folded);
    if (wk <= 0) return total + tailMean_[k];  // every finer octave too
    const double n = baseValue(o, p);
    const double v = term(n, k, signal);
    total += o.amplitude * (wk * v + (1 - wk) * termMean_);
  }
  return total;
}

int Fractal::octavesFor(double footprint) const {
  if (!(footprint > 0) || !std::isfinite(footprint)) return octavesUsed();
  int n = 0;
  for (const Octave& o : octaves_) {
    if (octaveWeight(std::max({o.scale[0], o.scale[1], o.scale[2], o.scale[3]}), footprint, folded()) <= 0)
      break;
    ++n;
  }
  return n;
}

}  // namespace proc::noise
