// Bulk evaluation of a Fractal over a Grid: the sample (i, j) of the grid
// takes the input coordinate (x0 + i·dx, y0 + j·dy, z, w).
//
// Two paths. The scalar double path (Fractal::value per sample, or its
// row-hoisted equivalent, bit-identical; TBB over rows) is the reference and
// the only one for gradients, cellular, 4D and warped noise. The SIMD path
// (Highway, runtime dispatch; float) serves Perlin-based 2D and 3D slices:
// the lattice split of every row segment and of every vector-sized chunk is
// done in double, so float only ever sees fractions.
//
// The two paths agree only as far as the double path's own coordinates are
// resolved: the double path rounds x0 + i·dx and its product with the
// frequency at the magnitude of the coordinate (≈ |x·f|·2^-53 lattice cells),
// the SIMD path does not, so at 1e14 they sample different points. fill()
// therefore chooses per column range, the same for every row (both paths
// split y and z identically, in double, once per row: only x matters): the
// SIMD path on the columns where every octave's amplitude-weighted lattice
// magnitude a_k·(f_k·(|x0| + |x|) + |offset_k|) is at most 2^26 cells (x0
// the row start, from which the double path's x0 + i·dx is rounded; see
// kLatticeMagnitudeLimit in grid_fill.cpp for the error argument), the
// double path elsewhere; a texture straddling that limit uses both.
//
// Every fill reports "simd_max_deviation", a bound over every sample of
// |output − double-path value|: the analytic bound of the SIMD columns (from
// the magnitudes and steps actually used; see simdDeviationBound) and the
// float rounding of the double columns; or, with FillOptions::exactDeviation,
// the exact maximum, computed by also running the double path on every SIMD
// sample. `--simd scalar` (SimdMode::kScalar) forces the double path.
#pragma once

#include <cstdint>

#include "proc/core/grid.hpp"
#include "proc/core/progress.hpp"
#include "proc/core/stats.hpp"
#include "proc/noise/fractal_sum.hpp"
#include "proc/noise/texture.hpp"

namespace proc::noise {

struct Sampling {
  double x0 = 0, y0 = 0;  ///< input coordinate of sample (0, 0)
  double dx = 1, dy = 1;  ///< step per column and per row (input units)
  double z = 0, w = 0;    ///< the slice's fixed coordinates
};

/// True if the SIMD kernel can serve this fractal and sampling at all (SIMD
/// mode, a Perlin-based 2D or 3D unwarped type, finite origin, dx ≥ 0, at most
/// 1e5 cells per sample); planFill says which columns of a row it serves.
bool simdApplies(const Fractal& fractal, const Sampling& sampling);

struct FillOptions {
  /// Also run the double path on every SIMD sample and report the exact
  /// maximum deviation (costs the double path's time on top).
  bool exactDeviation = false;
  /// Studies and tests only: the SIMD path on every column it can serve,
  /// whatever the magnitude (the bound is still reported).
  bool forceSimd = false;
};

/// The path choice of fill() for rows of `width` samples: columns
/// [simdBegin, simdEnd) take the SIMD path (an empty range: none), the others
/// the double path; the same for every row.
struct FillPlan {
  std::int64_t simdBegin = 0, simdEnd = 0;
  /// Bound of |SIMD value − double-path value| over the SIMD columns (0 if none).
  double simdBound = 0;
  /// Bound of the float rounding of a double-path value (2^-24 × the fractal's bound).
  double roundingBound = 0;
};
FillPlan planFill(const Fractal& fractal, const Sampling& sampling, std::int64_t width,
                  const FillOptions& options = {});

/// Analytic bound of |SIMD value − double-path value| for the samples of a
/// row whose x runs over [xFirst, xLast] (row start x0 = sampling.x0), with
/// `lanes` float lanes per vector. From float's precision: the disagreement
/// of the two paths' lattice coordinates (≤ 2^-48 (|x0·f| + max|x·f| +
/// |offset| + 1) cells per octave, double rounding) and the float chunk
/// coordinate (≤ 2^-24 (2 + 3 (lanes − 1) cells-per-sample)), times the slope
/// bound kSlopeBound, plus the float evaluation of a cell (80·2^-24) and of
/// the octave sum, propagated through each fractal type's combination.
double simdDeviationBound(const Fractal& fractal, const Sampling& sampling, double xFirst, double xLast,
                          int lanes);

/// Values into `out`. Stats: time "noise", counts "samples", "octaves",
/// "simd" (1 if any sample took the SIMD path), "simd_samples",
/// "double_samples", "simd_segments", "double_segments" (row pieces per
/// path), "simd_deviation_measured" (1: exact maximum, 0: bound); metrics
/// "value_min", "value_max", "simd_max_deviation" (unit says bound or
/// measured) and, when measured, also "simd_deviation_bound".
void fill(const Fractal& fractal, const Sampling& sampling, GridView<float> out, Stats* stats = nullptr,
          ProgressSink* progress = nullptr, const FillOptions& options = {});

/// Values and analytic gradients ∂/∂x, ∂/∂y of the input coordinates, on the
/// double path.
void fillWithGradient(const Fractal& fractal, const Sampling& sampling, GridView<float> values,
                      GridView<vec2> gradient, Stats* stats = nullptr, ProgressSink* progress = nullptr);

/// A procedural texture's pattern t ∈ [0, 1] (and its gradient if
/// `gradient` is not null), on the double path.
void fillTexture(const Texture& texture, const Sampling& sampling, GridView<float> values,
                 Grid<vec2>* gradient, Stats* stats = nullptr, ProgressSink* progress = nullptr);

}  // namespace proc::noise
