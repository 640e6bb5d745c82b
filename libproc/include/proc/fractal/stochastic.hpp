// Stochastic fractals: midpoint-displacement coastlines, fractal flames
// (IFS with non-linear variations and log-density colouring) and
// diffusion-limited aggregation. Random numbers are hashed from the seed and
// the step, so results are the same on every machine.
// (Plasma and fBm clouds come from the terrain and noise modules; `proc
// fractal plasma|clouds` colours them.)
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "proc/core/grid.hpp"
#include "proc/core/progress.hpp"
#include "proc/core/stats.hpp"
#include "proc/core/types.hpp"
#include "proc/fractal/ifs.hpp"

namespace proc::fractal {

/// A coastline from (0, 0) to (1, 0) by 1D midpoint displacement: 2^level
/// segments; at depth k the midpoint moves along the segment's normal by a
/// Gaussian of standard deviation sigma·2^(−k·H). The curve's box-counting
/// dimension tends to 2 − H.
std::vector<dvec2> coastline(int level, double hurst, double sigma, std::uint64_t seed);

/// Flame variations (Draves & Reckase, "The Fractal Flame Algorithm").
enum class Variation { kLinear, kSinusoidal, kSpherical, kSwirl, kHorseshoe, kPolar, kHandkerchief, kHeart, kDisc, kSpiral };
std::optional<Variation> parseVariation(std::string_view name);
std::string_view variationNames();

struct FlameMap {
  AffineMap affine;
  std::vector<std::pair<Variation, double>> variations;  ///< weights; empty = linear 1
  double color = 0.0;                                    ///< palette index 0 … 1
};

struct Flame {
  std::vector<FlameMap> maps;
};

/// An IFS file read as a flame: `var NAME WEIGHT` and `color C` lines after
/// a `map` line apply to that map. Errors: "file:line:col: …".
Flame parseFlame(std::string_view text, const std::string& file);
Flame loadFlame(const std::string& path);

struct FlameImage {
  Grid<float> rgb;  ///< width*3 × height, linear, log-density tone mapped
  std::int64_t width = 0, height = 0;
  std::int64_t plotted = 0;
};

/// Renders by the chaos game: colour = average of the maps' colours along
/// the orbit through `palette` (a function of 0 … 1), brightness =
/// log(1 + n)/log(1 + max) with gamma.
FlameImage renderFlame(const Flame& flame, std::int64_t points, std::int64_t width, std::int64_t height,
                       std::uint64_t seed, const std::vector<vec3>& palette, double gamma = 2.2, Stats* stats = nullptr);

/// Diffusion-limited aggregation on a square lattice: `particles` random
/// walkers released on a circle around the cluster stick on touching it.
/// Returns the occupied cells (a size × size image, seed at the centre).
/// Stats: counts "particles", "steps".
Grid<std::uint8_t> diffusionLimitedAggregation(std::int64_t particles, std::int64_t size, std::uint64_t seed,
                                               Stats* stats = nullptr, ProgressSink* progress = nullptr);

}  // namespace proc::fractal
