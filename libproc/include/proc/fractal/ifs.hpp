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

struct Density {
  Grid<float> density;               ///< log-density tone mapped to [0, 1]
  dvec2 lo{0.0}, hi{0.0};            ///< the bounds the image covers (the orbit's box, 2% margin)
  dvec2 orbitLo{0.0}, orbitHi{0.0};  ///< the box of every plotted point
  std::int64_t plotted = 0;
  std::int64_t maxCount = 0;
};

/// The chaos game: one orbit, maps drawn by probability (hashed from seed
/// and step: the same image on every machine and thread count), the first
/// burnIn points dropped. Stats: time "chaos game", counts "points".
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
