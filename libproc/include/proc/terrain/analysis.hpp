// Statistics that check a fractal terrain against the law it was built to
// follow: the Hurst exponent from the structure function and from the power
// spectrum, and Miller's crease score. Used by `proc terrain --analyze`, the
// tests and the benchmarks.
#pragma once

#include <cstdint>

#include "proc/core/grid.hpp"

namespace proc::terrain {

/// H from the structure function S(d) = E|h(x + d) − h(x)|² ∝ d^(2H), averaged
/// over rows and columns, fitted by least squares in log-log over
/// d = minLag … maxLag (power-of-two steps … every integer lag in range).
double hurstFromStructureFunction(const Grid<float>& height, std::int64_t minLag, std::int64_t maxLag);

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
