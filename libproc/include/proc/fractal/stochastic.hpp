// Stochastic fractals: midpoint-displacement coastlines, fractal flames
// (IFS with non-linear variations and log-density colouring) and
// diffusion-limited aggregation. Random numbers are hashed from the seed and
// the step, so results are the same on every machine.
// Plasma and fBm clouds are the terrain and noise modules' fields coloured
// through a ramp.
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
#include "proc/fractal/geometric.hpp"
#include "proc/fractal/ifs.hpp"
#include "proc/noise/texture.hpp"

namespace proc::fractal {

/// A coastline from (0, 0) to (1, 0) by 1D midpoint displacement: 2^level
/// segments; at depth k the midpoint moves along the segment's normal by a
/// Gaussian of standard deviation sigma·2^(−k·H). The curve's box-counting
/// dimension tends to 2 − H.
std::vector<dvec2> coastline(int level, double hurst, double sigma, std::uint64_t seed);

/// Flame variations (Draves & Reckase, "The Fractal Flame Algorithm").
enum class Variation {
  kLinear,
  kSinusoidal,
  kSpherical,
  kSwirl,
  kHorseshoe,
  kPolar,
  kHandkerchief,
  kHeart,
  kDisc,
  kSpiral
};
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
  DensityConvergence convergence;  ///< histogram of the first half of the points against all (ifs.hpp)
};

/// Renders by the chaos game: colour = average of the maps' colours along
/// the orbit through `palette` (a function of 0 … 1), brightness =
/// log(1 + n)/log(1 + max) with gamma.
FlameImage renderFlame(const Flame& flame, std::int64_t points, std::int64_t width, std::int64_t height,
                       std::uint64_t seed, const std::vector<vec3>& palette, double gamma = 2.2,
                       Stats* stats = nullptr);

/// Diffusion-limited aggregation on a square lattice: `particles` random
/// walkers released on a circle around the cluster stick on touching it.
/// Returns the occupied cells (a size × size image, seed at the centre).
/// Stats: counts "particles", "steps".
Grid<std::uint8_t> diffusionLimitedAggregation(std::int64_t particles, std::int64_t size, std::uint64_t seed,
                                               Stats* stats = nullptr, ProgressSink* progress = nullptr);

/// How dlaDimension chooses its radii.
struct DlaFitOptions {
  double rMin = 4;         ///< smallest radius, in cells (particle diameters)
  double fraction = 1.0;   ///< largest radius, a fraction of the radius of gyration
  int radiiPerOctave = 4;  ///< radii per factor 2, evenly spaced in log r
};

/// The mass–radius dimension of a DLA cluster (diffusionLimitedAggregation's
/// grid): massRadiusFit about the seed (size/2, size/2) over the radii the
/// cluster resolves, from options.rMin cells (below a few particle
/// diameters the lattice, not the aggregate, sets the mass) to
/// options.fraction × the radius of gyration (radiusOfGyration; beyond
/// it the outer branches are still growing and M(r) bends over). The
/// interval is massRadiusFit's, from the local slopes of disjoint octaves.
/// nullopt when that range is less than two octaves (a cluster of a few
/// hundred particles or fewer).
///
/// Ours is on-lattice DLA (square lattice, nearest-neighbour sticking,
/// sticking probability 1, walkers launched on a circle). The accepted
/// dimension of 2-D DLA is 1.71: 1.715 ± 0.004 off-lattice (Tolman & Meakin,
/// Phys. Rev. A 40, 428, 1989); square-lattice clusters of 10^3 … 10^5
/// particles measure 1.70 ± 0.02 (Meakin, Phys. Rev. A 27, 1495, 1983);
/// only far larger square-lattice clusters turn anisotropic (4-armed) and
/// drift lower.
std::optional<BoxCount> dlaDimension(const Grid<std::uint8_t>& cluster, const DlaFitOptions& options = {});

/// Plasma: diamond-square terrain (terrain::generate with this Hurst
/// exponent and seed, amplitude 1, on the lattice covering max(width,
/// height), window at the origin) mapped linearly from its min … max onto the
/// ramp. Linear RGB, out[(y·width + x)·3 + c]. Stats: terrain::generate's.
/// `field`, when given, receives the terrain before colouring (for
/// terrain::structureFunctionFit).
std::vector<float> plasma(std::int64_t width, std::int64_t height, double hurst, std::uint64_t seed,
                          const noise::Ramp& ramp, Stats* stats = nullptr, Grid<float>* field = nullptr);

/// Clouds: the kClouds texture preset's pattern t ∈ [0, 1] for `seed` at
/// (4x/width, 4y/width) for pixel (x, y) — four texture units across the
/// width — through the ramp. Linear RGB, out[(y·width + x)·3 + c]. Serial,
/// one fBm sample per pixel.
std::vector<float> clouds(std::int64_t width, std::int64_t height, std::uint64_t seed,
                          const noise::Ramp& ramp);

/// `size` colours of the ramp at i/(size − 1), i = 0 … size − 1 (size ≥ 2):
/// the palette renderFlame takes.
std::vector<vec3> rampPalette(const noise::Ramp& ramp, int size = 256);

/// A DLA cluster (diffusionLimitedAggregation) as a width × height linear
/// RGB image: white, the cluster's cells black at their own coordinates
/// (cells outside the image dropped). out[(y·width + x)·3 + c].
std::vector<float> clusterImage(const Grid<std::uint8_t>& cluster, std::int64_t width, std::int64_t height);

}  // namespace proc::fractal
