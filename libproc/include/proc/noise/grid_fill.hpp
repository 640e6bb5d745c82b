// Bulk evaluation of a Fractal over a Grid: the sample (i, j) of the grid
// takes the input coordinate (x0 + i·dx, y0 + j·dy, z, w).
//
// Two paths. The scalar double path (Fractal::sample per sample, TBB over
// rows) is the reference and the only one for gradients, cellular, 4D and
// warped noise. The SIMD path (Highway, runtime dispatch; float) serves
// Perlin-based 2D and 3D slices: the lattice split of every row and of every
// vector-sized chunk is done in double, so float only ever sees fractions
// and huge origins stay exact. It measures its own error: every 61st sample
// is recomputed on the double path and the largest difference is reported
// (Stats metric "simd_max_deviation"). `--simd scalar` (SimdMode::kScalar)
// forces the double path.
#pragma once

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

/// True if fill() would take the SIMD path for this fractal and sampling.
bool simdApplies(const Fractal& fractal, const Sampling& sampling);

/// Values into `out`. Stats: time "noise", counts "samples", "octaves",
/// "simd" (1 if the SIMD path ran), metrics "value_min", "value_max",
/// "simd_max_deviation".
void fill(const Fractal& fractal, const Sampling& sampling, GridView<float> out, Stats* stats = nullptr,
          ProgressSink* progress = nullptr);

/// Values and analytic gradients ∂/∂x, ∂/∂y of the input coordinates, on the
/// double path.
void fillWithGradient(const Fractal& fractal, const Sampling& sampling, GridView<float> values,
                      GridView<vec2> gradient, Stats* stats = nullptr, ProgressSink* progress = nullptr);

/// A procedural texture's pattern t ∈ [0, 1] (and its gradient if
/// `gradient` is not null), on the double path.
void fillTexture(const Texture& texture, const Sampling& sampling, GridView<float> values,
                 Grid<vec2>* gradient, Stats* stats = nullptr, ProgressSink* progress = nullptr);

}  // namespace proc::noise
