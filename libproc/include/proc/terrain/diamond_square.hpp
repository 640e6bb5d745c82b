// Fractal terrain on an unbounded world lattice: diamond-square (Fournier,
// Fussell & Carpenter 1982, with the variance law of Saupe's MidPointFM2D in
// "The Science of Fractal Images", 1988) and Miller's (1986) crease-free
// square-square subdivision, behind one interface. (Diamond-square is
// also written diamond–square, "random midpoint displacement", "the plasma
// fractal" or "cloud fractal"; Fournier, Fussell & Carpenter, "Computer
// Rendering of Stochastic Models", CACM 1982. Square-square: G. S. P.
// Miller, "The Definition and Rendering of Terrain Maps", SIGGRAPH 1986.
// Saupe's "successive random additions" is the variance rule per level.)
//
// The world. The coarsest level is a lattice of spacing L = 2^latticeLog2
// samples whose values are independent N(0, amplitude²) draws. Each finer level
// halves the spacing and adds Gaussian displacements whose standard deviation
// follows the fBm law σ(d) = amplitude · (d / L)^H at parent distance d. Every
// random number is hashed from (seed, level, lattice index), so the world is
// defined everywhere at once: generate() computes only the requested window,
// and any window is bit-identical to the same crop of a larger window, for
// any thread count.
//
// Hurst exponent H ∈ [0, 1]: HIGHER H IS SMOOTHER. H = 1 gives smooth rolling
// hills, H = 0.5 Brownian relief, H → 0 a rough, noisy surface. The fractal
// dimension of the surface is 3 − H.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>

#include "proc/core/grid.hpp"
#include "proc/core/progress.hpp"
#include "proc/core/stats.hpp"

namespace proc::terrain {

enum class Method {
  kDiamondSquare,  ///< midpoint displacement on the diamond/square lattices; creases along
                   ///< early subdivision lines (Miller 1986)
  kSquareSquare,   ///< Miller's square-square subdivision: every level is a new lattice
                   ///< (weights 9/16, 3/16, 3/16, 1/16), no creases
};

/// "diamond-square" / "ds", "square-square" / "ss"; nullopt otherwise.
std::optional<Method> parseMethod(std::string_view name);
std::string_view methodName(Method method);

struct TerrainParams {
  Method method = Method::kDiamondSquare;
  /// Coarse lattice spacing L = 2^latticeLog2 samples (1..30).
  int latticeLog2 = 10;
  /// Hurst exponent in [0, 1]; higher is smoother.
  double hurst = 0.8;
  /// Standard deviation of the coarse lattice values, in height units; 0 gives a
  /// flat terrain. Allowed: 0 or [1e-30, 1e30].
  double amplitude = 100.0;
  std::uint64_t seed = 0;
  /// Diamond-square only: values at world samples (0,0), (L,0), (0,L), (L,L)
  /// instead of random draws. Not with wrap.
  std::optional<std::array<double, 4>> corners;
  /// Periodic world with period L on both axes (tileable terrain).
  bool wrap = false;
  /// Distance between samples in world units; stored in the grid.
  double cellSpacing = 1.0;
};

/// The part of the world to produce: samples [x0, x0 + width) × [y0, y0 + height)
/// in world lattice coordinates (one unit = one sample).
struct Window {
  std::int64_t x0 = 0;
  std::int64_t y0 = 0;
  std::int64_t width = 0;
  std::int64_t height = 0;
};

/// Smallest n such that a lattice of 2^n + 1 samples (wrap: 2^n) covers `size`.
int coveringLatticeLog2(std::int64_t size, bool wrap);

/// Throws Error(kInput) naming the offending parameter if params or window are
/// outside the documented ranges (see docs/STABILITY.md).
void validate(const TerrainParams& params, const Window& window);

/// Peak bytes generate() allocates for this window (output + level buffers).
std::uint64_t estimateMemory(const TerrainParams& params, const Window& window);

/// Generates the window. The returned grid has the window's size, cell spacing
/// params.cellSpacing and origin (x0, y0) · cellSpacing; out(x, y) is the height
/// of world sample (x0 + x, y0 + y). Validates, checks memory against the
/// limit, then runs parallel within each level on the caller's TBB arena.
/// Stats: time "terrain", counts "samples", "computed" (all levels, margins
/// included) and "levels".
Grid<float> generate(const TerrainParams& params, const Window& window, Stats* stats = nullptr,
                     ProgressSink* progress = nullptr);

/// Scratch memory for the coarser levels (about a third of the output),
/// kept between calls so that generating many windows in a loop does not pay
/// the page faults of fresh allocations each time.
class Workspace {
 public:
  float* reserve(int slot, std::size_t floats);

 private:
  std::unique_ptr<float[]> buffers_[2];
  std::size_t sizes_[2] = {0, 0};
};

/// The same into a caller's buffer of exactly window.width × window.height,
/// with the level buffers taken from `workspace` (a temporary one if null).
void generateInto(const TerrainParams& params, const Window& window, GridView<float> out,
                  Workspace* workspace = nullptr, Stats* stats = nullptr, ProgressSink* progress = nullptr);

}  // namespace proc::terrain
