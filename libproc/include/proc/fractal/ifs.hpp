// Iterated function systems: affine maps with probabilities, from `.ifs`
// files (docs/FORMATS.md), rendered by the chaos game into a density image
// or by deterministic iteration of a seed set.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "proc/core/grid.hpp"
#include "proc/core/progress.hpp"
#include "proc/core/stats.hpp"
#include "proc/core/types.hpp"

namespace proc::fractal {

struct AffineMap {
  double a = 1, b = 0, c = 0, d = 1, e = 0, f = 0;  ///< x' = a·x + b·y + e, y' = c·x + d·y + f
  double p = 0;                                     ///< probability (normalised)
  dvec2 apply(dvec2 q) const { return {a * q.x + b * q.y + e, c * q.x + d * q.y + f}; }
  double det() const { return a * d - b * c; }
};

struct Ifs {
  std::string name;
  std::vector<AffineMap> maps;
  std::vector<std::string> warnings;  ///< e.g. probabilities normalised
};

/// Parses `.ifs` text. Errors: Error(kInput) "file:line:col: message".
Ifs parseIfs(std::string_view text, const std::string& file);
Ifs loadIfs(const std::string& path);

/// The fixed point of one map (its attractor's point under that map alone);
/// throws for a map without one (det(I − A) = 0).
dvec2 fixedPoint(const AffineMap& m);

struct ChaosOptions {
  std::int64_t points = 1000000;
  int burnIn = 100;
  std::uint64_t seed = 1;
  std::int64_t width = 1024, height = 1024;
};

/// How far a chaos-game density has converged: the histogram of the first
/// half of the points (A, n/2 points) against that of all n points, each
/// normalised to unit mass, summed over the image grid.
///
/// Why this is the error of the full image: let p be the limit density and
/// B the histogram of the second half. For a well-mixed orbit A and B are
/// (nearly) independent estimates of p with the same per-cell variance
/// 2σ²/n, and all = (A + B)/2. Then all − p has variance σ²/n, and
/// all − A = (B − A)/2 has variance (2σ²/n + 2σ²/n)/4 = σ²/n as well: the
/// difference is distributed like the error of the full image itself, no
/// factor (exactly for the RMS in expectation, to the same scale for L1).
/// Read it also as a convergence step: the change when the points doubled.
/// It falls as 1/√n while the occupied cells hold many points each; it
/// overstates when an orbit mixes slowly (consecutive halves correlate).
struct DensityConvergence {
  std::int64_t halfPoints = 0;  ///< plotted points in the first half
  std::int64_t allPoints = 0;   ///< plotted points in all
  double l1 = 0;                ///< Σ |a_i − b_i| over cells, in 0 … 2
  double rms = 0;  ///< √(Σ (a_i − b_i)² / cells) · cells: RMS relative to a uniform density
};

/// The figure above from two histograms of `cells` cells each (the counts of
/// the first half and of all points). 0s when either is empty. One pass.
DensityConvergence densityConvergence(const std::uint32_t* half, const std::uint32_t* all, std::size_t cells);
DensityConvergence densityConvergence(const float* half, const float* all, std::size_t cells);

struct Density {
  Grid<float> density;               ///< log-density tone mapped to [0, 1]
  dvec2 lo{0.0}, hi{0.0};            ///< the bounds the image covers (the orbit's box, 2% margin)
  dvec2 orbitLo{0.0}, orbitHi{0.0};  ///< the box of every plotted point
  std::int64_t plotted = 0;
  std::int64_t maxCount = 0;
  DensityConvergence convergence;  ///< first half against all points
};

/// The chaos game: one orbit, maps drawn by probability (hashed from seed
/// and step: the same image on every machine and thread count), the first
/// burnIn points dropped. Stats: time "chaos game", counts "points";
/// the histogram is copied once at the half-way point for `convergence`
/// (one more W·H·4 bytes, one memcpy).
Density chaosGame(const Ifs& ifs, const ChaosOptions& options, Stats* stats = nullptr,
                  ProgressSink* progress = nullptr);

/// Deterministic iteration: the images of {fixed point of map 0} under all
/// words of `depth` maps (maps^depth points). Throws past 10^8 points.
std::vector<dvec2> iterateSeedSet(const Ifs& ifs, int depth);

/// A width × height raster of a point set (iterateSeedSet's): 0 background,
/// 1 at each point's pixel; the points' bounds fill 1/1.04 of the limiting
/// side, centred, y down. points must not be empty. Serial, one pass.
Grid<float> rasteriseSeedSet(const std::vector<dvec2>& points, std::int64_t width, std::int64_t height);

}  // namespace proc::fractal
