#include "proc/terrain/diamond_square.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "proc/core/enum_names.hpp"
#include "proc/core/memory.hpp"
#include "proc/core/rng.hpp"
#include "subdivision_kernels.hpp"

namespace proc::terrain {

namespace {

using std::int64_t;
using std::uint64_t;

constexpr double kMaxAmplitude = 1e30;
constexpr double kMinAmplitude = 1e-30;
constexpr int64_t kRowGrain = 32;

// Inclusive index range on one axis of one level.
struct Range {
  int64_t lo = 0;
  int64_t hi = -1;
  int64_t size() const { return hi - lo + 1; }
};

// One level of the subdivision: values for lattice indices [x.lo, x.hi] × [y.lo, y.hi].
struct Level {
  Range x, y;
  float* data = nullptr;
  int64_t stride = 0;
  float at(int64_t i, int64_t j) const { return data[(j - y.lo) * stride + (i - x.lo)]; }
  float* rowPtr(int64_t j) const { return data + (j - y.lo) * stride; }
};

int64_t floorHalf(int64_t v) { return v >> 1; }  // arithmetic shift: floor(v / 2) in C++20
int64_t ceilHalf(int64_t v) { return -((-v) >> 1); }

// Index range of level k-1 that level k's range depends on.
Range parentRange(Method method, Range child) {
  if (method == Method::kDiamondSquare) return {floorHalf(child.lo - 2), ceilHalf(child.hi + 2)};
  return {floorHalf(child.lo), floorHalf(child.hi) + 1};
}

struct Plan {
  std::vector<Range> xs, ys;  // per level 0..n
};

Plan makePlan(const TerrainParams& p, const Window& w) {
  const int n = p.latticeLog2;
  Plan plan;
  plan.xs.resize(n + 1);
  plan.ys.resize(n + 1);
  plan.xs[n] = {w.x0, w.x0 + w.width - 1};
  plan.ys[n] = {w.y0, w.y0 + w.height - 1};
  for (int k = n; k > 0; --k) {
    plan.xs[k - 1] = parentRange(p.method, plan.xs[k]);
    plan.ys[k - 1] = parentRange(p.method, plan.ys[k]);
  }
  return plan;
}

// Index mask for the periodic world: level k has period 2^k indices.
uint64_t periodMask(const TerrainParams& p, int level) {
  return p.wrap ? (uint64_t{1} << level) - 1 : ~uint64_t{0};
}
int64_t wrapIndex(int64_t i, uint64_t mask) { return static_cast<int64_t>(static_cast<uint64_t>(i) & mask); }

// Hash stream state for the samples x0, x0 + 2, … of one row at one level.
// A periodic world masks indices (period ≤ 2^30); an unbounded one splits a
// run where the high 32 bits of the index change, so no row ever repeats.
struct RowHasher {
  uint64_t rowKey;
  uint64_t mask;
  bool wrap;

  // Calls fn(tBegin, tEnd, noise) for the segments of t ∈ [0, n) of x0 + 2t.
  template <class F>
  void forSegments(int64_t x0, int64_t n, float sigma, F&& fn) const {
    int64_t t = 0;
    while (t < n) {
      const int64_t x = x0 + 2 * t;
      int64_t end = n;
      uint32_t high = 0;
      if (!wrap) {
        high = uint32_t(uint64_t(x) >> 32);
        const int64_t nextBoundary = int64_t((uint64_t(x) | 0xFFFFFFFFull) + 1);  // next multiple of 2^32
        end = std::min(n, t + (nextBoundary - x + 1) / 2);
      }
      const detail::RowNoise noise{rng::rowStream(rowKey, high), uint32_t(mask), uint32_t(uint64_t(x)),
                                   sigma};
      fn(t, end, noise);
      t = end;
    }
  }
};

RowHasher rowHasher(const TerrainParams& p, uint64_t levelKey, uint64_t mask, int64_t j) {
  return {rng::rowKey(levelKey, wrapIndex(j, mask)), mask, p.wrap};
}

void fillCoarse(const TerrainParams& p, const Level& level) {
  const uint64_t key = rng::levelKey(p.seed, 0);
  const uint64_t mask = periodMask(p, 0);
  const float sigma = float(p.amplitude * rng::kSaupeScale);
  for (int64_t j = level.y.lo; j <= level.y.hi; ++j) {
    float* out = level.rowPtr(j);
    const RowHasher hasher = rowHasher(p, key, mask, j);
    for (int64_t i = level.x.lo; i <= level.x.hi; ++i) {
      float v = 0.0f;
      hasher.forSegments(
          i, 1, sigma, [&](int64_t, int64_t, const detail::RowNoise& n) { v = detail::displacement(n, 0); });
      if (p.corners && (i == 0 || i == 1) && (j == 0 || j == 1)) v = float((*p.corners)[j * 2 + i]);
      out[i - level.x.lo] = v;
    }
  }
}

// Index bookkeeping for one child row: compact arrays of the even and odd
// indices in [lo, hi], and of the odd indices in [lo − 1, hi + 1] (diamonds).
struct RowLayout {
  int64_t lo, hi;
  int64_t evenStart, evenCount;
  int64_t oddStart, oddCount;
  int64_t diamondStart, diamondCount;

  explicit RowLayout(Range x) : lo(x.lo), hi(x.hi) {
    evenStart = lo + (lo & 1);
    evenCount = hi >= evenStart ? (hi - evenStart) / 2 + 1 : 0;
    oddStart = lo | 1;
    oddCount = hi >= oddStart ? (hi - oddStart) / 2 + 1 : 0;
    diamondStart = (lo - 1) | 1;
    const int64_t diamondEnd = ((hi + 1) & 1) ? hi + 1 : hi;
    diamondCount = (diamondEnd - diamondStart) / 2 + 1;
  }
};

// out[i − lo] for i in [lo, hi] from the compact even and odd arrays.
void writeInterleaved(const RowLayout& l, const float* even, const float* odd, float* out) {
  int64_t evens = l.evenCount, odds = l.oddCount;
  if (l.lo & 1) {
    *out++ = *odd++;
    --odds;
  }
  const int64_t pairs = std::min(evens, odds);
  detail::interleaveRow(even, odd, pairs, out);
  if (evens > pairs) out[2 * pairs] = even[pairs];
}

// ---- diamond-square ----------------------------------------------------------
//
// Level k has spacing s = L / 2^k. A level-k index (i, j) is
//   even, even → the parent's point (i/2, j/2);
//   odd, odd   → a diamond centre: mean of the 4 diagonal parents + σ_d·g;
//   mixed      → a square-step point: mean of 2 parents along the even axis and
//                2 diamond centres along the odd axis + σ_s·g.
// Saupe's law: σ is multiplied by 2^(−H/2) at each half step, so the diamond
// displacement at level k is amplitude·2^(−(k−½)H) (parent distance s·√2) and
// the square displacement amplitude·2^(−kH) (parent distance s). g is Saupe's
// Gauss(), the normalised sum of four uniforms.
//
// Rows are produced in blocks; each block keeps a rolling pair of diamond rows
// (odd j) so every diamond value is computed once per block, and the finest
// level is written straight into the output.

struct DsLevelKernel {
  const TerrainParams* params;
  const Level* parent;
  const Level* child;
  uint64_t key;
  uint64_t mask;
  float sigmaDiamond;  // × kSaupeScale
  float sigmaSquare;

  // Diamond centres of odd row j, compact over the layout's diamond range.
  void diamondRow(const RowLayout& l, int64_t j, float* d) const {
    const Level& P = *parent;
    const float* up = P.rowPtr(floorHalf(j - 1)) + (floorHalf(l.diamondStart - 1) - P.x.lo);
    const float* down = P.rowPtr(floorHalf(j + 1)) + (floorHalf(l.diamondStart - 1) - P.x.lo);
    rowHasher(*params, key, mask, j)
        .forSegments(l.diamondStart, l.diamondCount, sigmaDiamond,
                     [&](int64_t t0, int64_t t1, const detail::RowNoise& n) {
                       detail::midpointRow(up + t0, down + t0, down + t0, 1, t1 - t0, n, d + t0);
                     });
  }

  void oddRow(const RowLayout& l, int64_t j, const float* d, float* squares, float* out) const {
    const Level& P = *parent;
    const int64_t a = floorHalf(l.evenStart) - P.x.lo;
    const float* up = P.rowPtr(floorHalf(j - 1)) + a;
    const float* down = P.rowPtr(floorHalf(j + 1)) + a;
    const float* left = d + ((l.evenStart - 1 - l.diamondStart) >> 1);
    rowHasher(*params, key, mask, j)
        .forSegments(l.evenStart, l.evenCount, sigmaSquare,
                     [&](int64_t t0, int64_t t1, const detail::RowNoise& n) {
                       detail::midpointRow(left + t0, up + t0, down + t0, 0, t1 - t0, n, squares + t0);
                     });
    writeInterleaved(l, squares, d + ((l.oddStart - l.diamondStart) >> 1), out);
  }

  void evenRow(const RowLayout& l, int64_t j, const float* dUp, const float* dDown, float* squares,
               float* out) const {
    const Level& P = *parent;
    const float* same = P.rowPtr(floorHalf(j));
    const float* left = same + (floorHalf(l.oddStart - 1) - P.x.lo);
    const int64_t dOff = (l.oddStart - l.diamondStart) >> 1;
    rowHasher(*params, key, mask, j)
        .forSegments(
            l.oddStart, l.oddCount, sigmaSquare, [&](int64_t t0, int64_t t1, const detail::RowNoise& n) {
              detail::midpointRow(left + t0, dUp + dOff + t0, dDown + dOff + t0, 0, t1 - t0, n, squares + t0);
            });
    writeInterleaved(l, same + (floorHalf(l.evenStart) - P.x.lo), squares, out);
  }

  // Rows [r0, r1) of the child.
  void rows(int64_t r0, int64_t r1) const {
    const RowLayout l(child->x);
    std::vector<float> bufA(std::size_t(l.diamondCount) + 1), bufB(bufA.size()), squares(bufA.size());
    float* prev = bufA.data();
    float* cur = bufB.data();
    const int64_t first = ((r0 - 1) & 1) ? r0 - 1 : r0;  // first odd >= r0 - 1
    const int64_t last = (r1 & 1) ? r1 : r1 - 1;         // last odd <= r1
    diamondRow(l, first, cur);
    if (first >= r0 && first < r1) oddRow(l, first, cur, squares.data(), child->rowPtr(first));
    for (int64_t o = first + 2; o <= last; o += 2) {
      std::swap(prev, cur);
      diamondRow(l, o, cur);
      const int64_t e = o - 1;
      if (e >= r0 && e < r1) evenRow(l, e, prev, cur, squares.data(), child->rowPtr(e));
      if (o < r1) oddRow(l, o, cur, squares.data(), child->rowPtr(o));
    }
  }
};

// ---- square-square -----------------------------------------------------------
//
// Child index c lies between parents ⌊c/2⌋ and ⌊c/2⌋ + 1 at a quarter of the
// parent spacing from the nearer one: weights (¾, ¼) for even c, (¼, ¾) for
// odd c, on each axis (9/16, 3/16, 3/16, 1/16 in 2D). Every level is a new
// lattice, so no line of samples survives from a coarse level: no creases.
// Displacement at level k: amplitude · 2^(−kH).

struct SsLevelKernel {
  const TerrainParams* params;
  const Level* parent;
  const Level* child;
  uint64_t key;
  uint64_t mask;
  float sigma;  // × kSaupeScale

  void rows(int64_t r0, int64_t r1) const {
    const Level& P = *parent;
    const RowLayout l(child->x);
    std::vector<float> even(std::size_t(l.evenCount) + 1), odd(std::size_t(l.oddCount) + 1);
    for (int64_t j = r0; j < r1; ++j) {
      const float wy0 = (j & 1) ? 0.25f : 0.75f;
      const float wy1 = 1.0f - wy0;
      const float* p0 = P.rowPtr(floorHalf(j));
      const float* p1 = P.rowPtr(floorHalf(j) + 1);
      const RowHasher hasher = rowHasher(*params, key, mask, j);
      const int64_t ae = floorHalf(l.evenStart) - P.x.lo, ao = floorHalf(l.oddStart) - P.x.lo;
      hasher.forSegments(l.evenStart, l.evenCount, sigma,
                         [&](int64_t t0, int64_t t1, const detail::RowNoise& n) {
                           detail::weightedRow(p0 + ae + t0, p1 + ae + t0, wy0, wy1, 0.75f, 0.25f, t1 - t0, n,
                                               even.data() + t0);
                         });
      hasher.forSegments(l.oddStart, l.oddCount, sigma,
                         [&](int64_t t0, int64_t t1, const detail::RowNoise& n) {
                           detail::weightedRow(p0 + ao + t0, p1 + ao + t0, wy0, wy1, 0.25f, 0.75f, t1 - t0, n,
                                               odd.data() + t0);
                         });
      writeInterleaved(l, even.data(), odd.data(), child->rowPtr(j));
    }
  }
};

template <class Kernel>
void runLevel(const Kernel& kernel, const Level& child, Progress& progress) {
  tbb::parallel_for(tbb::blocked_range<int64_t>(child.y.lo, child.y.hi + 1, kRowGrain),
                    [&](const tbb::blocked_range<int64_t>& r) {
                      kernel.rows(r.begin(), r.end());
                      progress.advance((r.end() - r.begin()) * child.x.size());
                    });
}

}  // namespace

namespace {
constexpr auto kMethodNames = enumNames<Method>({{Method::kDiamondSquare, "diamond-square"},
                                                 {Method::kSquareSquare, "square-square"},
                                                 {Method::kDiamondSquare, "ds"},
                                                 {Method::kSquareSquare, "ss"}});
}  // namespace

std::optional<Method> parseMethod(std::string_view name) { return kMethodNames.parse(name); }

std::string_view methodName(Method value) { return kMethodNames.name(value); }

int coveringLatticeLog2(std::int64_t size, bool wrap) {
  int n = 1;
  while (n < 62 && ((int64_t{1} << n) + (wrap ? 0 : 1)) < size) ++n;
  return n;
}

void validate(const TerrainParams& p, const Window& w) {
  if (!(p.hurst >= 0.0 && p.hurst <= 1.0))
    throwInput("roughness (Hurst exponent) must be in [0, 1], got ", shortest(p.hurst));
  if (!(p.amplitude == 0.0 || (p.amplitude >= kMinAmplitude && p.amplitude <= kMaxAmplitude)))
    throwInput("amplitude must be 0 or within [1e-30, 1e30], got ", shortest(p.amplitude));
  if (!(p.cellSpacing > 0.0 && std::isfinite(p.cellSpacing) && p.cellSpacing <= 1e12 &&
        p.cellSpacing >= 1e-12))
    throwInput("cell size must be within [1e-12, 1e12], got ", shortest(p.cellSpacing));
  if (p.latticeLog2 < 1 || p.latticeLog2 > 30)
    throwInput("lattice spacing must be 2^1 … 2^30, got 2^", p.latticeLog2);
  if (p.corners) {
    if (p.method != Method::kDiamondSquare)
      throwInput("corner values need the diamond-square method (square-square has no corners)");
    if (p.wrap) throwInput("corner values and wrap exclude each other (a periodic world has one corner)");
    for (double c : *p.corners)
      if (!(std::fabs(c) <= kMaxAmplitude)) throwInput("corner value ", shortest(c), " is out of range");
  }
  if (w.width < 1 || w.height < 1) throwInput("terrain size ", w.width, "x", w.height, " is empty");
  constexpr int64_t kMaxCoordinate = int64_t{1} << 60;
  if (std::llabs(w.x0) > kMaxCoordinate || std::llabs(w.y0) > kMaxCoordinate || w.width > kMaxCoordinate ||
      w.height > kMaxCoordinate)
    throwInput("window coordinates beyond 2^60 are not supported");
}

std::uint64_t estimateMemory(const TerrainParams& p, const Window& w) {
  const Plan plan = makePlan(p, w);
  uint64_t peak = 0;
  // Level k is built from level k-1; both are alive, plus the output at the end.
  for (int k = 1; k <= p.latticeLog2; ++k) {
    const uint64_t child = mulSat(uint64_t(plan.xs[k].size()), uint64_t(plan.ys[k].size()));
    const uint64_t parent = mulSat(uint64_t(plan.xs[k - 1].size()), uint64_t(plan.ys[k - 1].size()));
    peak = std::max(peak, mulSat(addSat(child, parent), sizeof(float)));
  }
  return peak;
}

Grid<float> generate(const TerrainParams& p, const Window& w, Stats* stats, ProgressSink* progressSink) {
  validate(p, w);
  checkMemory(estimateMemory(p, w), cat("a ", w.width, "x", w.height, " terrain"));
  Grid<float> out(w.width, w.height, p.cellSpacing);
  out.setOrigin(dvec2(double(w.x0), double(w.y0)) * p.cellSpacing);
  generateInto(p, w, out.view(), nullptr, stats, progressSink);
  return out;
}

float* Workspace::reserve(int slot, std::size_t floats) {
  if (sizes_[slot] < floats) {
    buffers_[slot].reset(new float[floats]);
    sizes_[slot] = floats;
  }
  return buffers_[slot].get();
}

void generateInto(const TerrainParams& p, const Window& w, GridView<float> out, Workspace* workspace,
                  Stats* stats, ProgressSink* progressSink) {
  validate(p, w);
  PROC_CHECK(out.width() == w.width && out.height() == w.height);
  const uint64_t outBytes = uint64_t(w.width) * uint64_t(w.height) * sizeof(float);
  const uint64_t levelBytes = estimateMemory(p, w);
  checkMemory(levelBytes > outBytes ? levelBytes - outBytes : 0,
              cat("a ", w.width, "x", w.height, " terrain"));
  StageTimer timer(stats, "terrain");

  const int n = p.latticeLog2;
  const Plan plan = makePlan(p, w);
  int64_t total = 0;
  for (int k = 0; k <= n; ++k) total += plan.xs[k].size() * plan.ys[k].size();
  Progress progress(progressSink, "terrain", total);

  Workspace local;
  Workspace& scratch = workspace ? *workspace : local;
  auto makeLevel = [&](int k) {
    Level level{plan.xs[k], plan.ys[k], nullptr, plan.xs[k].size()};
    if (k == n) {
      level.data = out.row(0);
      level.stride = out.stride();
    } else {
      level.data = scratch.reserve(k & 1, std::size_t(level.x.size() * level.y.size()));
    }
    return level;
  };

  Level parent = makeLevel(0);
  fillCoarse(p, parent);
  progress.advance(parent.x.size() * parent.y.size());
  for (int k = 1; k <= n; ++k) {
    Level child = makeLevel(k);
    const uint64_t key = rng::levelKey(p.seed, uint64_t(k));
    const uint64_t mask = periodMask(p, k);
    if (p.method == Method::kDiamondSquare) {
      DsLevelKernel kernel{&p,
                           &parent,
                           &child,
                           key,
                           mask,
                           float(p.amplitude * std::exp2(-(k - 0.5) * p.hurst) * rng::kSaupeScale),
                           float(p.amplitude * std::exp2(-k * p.hurst) * rng::kSaupeScale)};
      runLevel(kernel, child, progress);
    } else {
      SsLevelKernel kernel{&p,  &parent, &child,
                           key, mask,    float(p.amplitude * std::exp2(-k * p.hurst) * rng::kSaupeScale)};
      runLevel(kernel, child, progress);
    }
    parent = child;
  }

  if (stats) {
    stats->setCount("samples", w.width * w.height);
    stats->setCount("computed", total);
    stats->setCount("levels", n + 1);
  }
}

}  // namespace proc::terrain
