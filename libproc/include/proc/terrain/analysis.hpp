// Statistics that check a fractal terrain against the law it was built to
// follow: the Hurst exponent from the structure function and from the power
// spectrum, and Miller's crease score. Used by `proc terrain --analyze`, the
// tests and the benchmarks.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "proc/core/grid.hpp"

namespace proc::terrain {

/// H from the structure function S(d) = E|h(x + d) − h(x)|² ∝ d^(2H), averaged
/// over rows and columns, fitted by least squares in log-log over
/// d = minLag … maxLag (power-of-two steps … every integer lag in range).
double hurstFromStructureFunction(const Grid<float>& height, std::int64_t minLag, std::int64_t maxLag);

/// The structure-function fit of structureFunctionFit.
struct StructureFunctionFit {
  double hurst = 0;                ///< slope / 2 of the least-squares fit of log S(r) on log r
  double standardError = 0;        ///< of hurst: the fit's residual standard error of the slope, / 2
  double confidence = 0;           ///< 95 % half-width: t(0.975, lags − 2) × standardError
  std::vector<std::int64_t> lags;  ///< r = 2, 4, 8, … ≤ min(width, height) / 8
  std::vector<double> structure;   ///< S(r), one per lag
  std::int64_t pairsPerLag = 0;    ///< point pairs per lag, half along x and half along y
};

/// H from the structure function on a subsample, cheap enough for every run:
/// for each lag r = 2, 4, 8, … up to min(width, height) / 8, S(r) is the mean
/// of (h(p + r·e) − h(p))² over `pairsPerLag` pairs, in runs of 256 consecutive
/// first points p along a row (min(256, side/2) on small grids), the runs
/// alternating e = x̂ and e = ŷ; each run starts at a point drawn uniformly,
/// with replacement, from a hash of (seed, lag, run) — the same pairs on
/// every run of the program. Least squares of log S on log r: H = slope / 2
/// (S ∝ r^(2H)). Cost: 2·pairsPerLag streamed reads per lag (7 lags at
/// 1025²: 1.4·10^6 reads for 10^5 pairs, about a millisecond).
/// nullopt when fewer than three lags fit (min side < 64), or when S is 0 at
/// some lag (a flat terrain).
std::optional<StructureFunctionFit> structureFunctionFit(const Grid<float>& height,
                                                         std::int64_t pairsPerLag = 100000,
                                                         std::uint64_t seed = 0);

/// H from the radially averaged power spectrum P(k) ∝ k^−(2H+2) of the largest
/// centred power-of-two square window, Hann-tapered, fitted over radial
/// wavenumbers kMin … kMax (cycles per window).
double hurstFromSpectrum(const Grid<float>& height, double kMin, double kMax);

/// Mean squared second difference across the rows and columns whose world
/// coordinate is an odd multiple of 2^k, k ≥ 3, divided by the mean over all
/// rows and columns: 1.0 for a stationary field, well above 1 where the field
/// creases along early subdivision lines. worldX0/worldY0 are the world
/// coordinates of sample (0, 0).
double creaseScore(const Grid<float>& height, std::int64_t worldX0, std::int64_t worldY0);

}  // namespace proc::terrain
