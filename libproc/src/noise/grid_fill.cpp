#include "proc/noise/grid_fill.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "perlin_impl.hpp"
#include "perlin_rows.hpp"
#include "proc/core/simd.hpp"

namespace proc::noise {

namespace {

using std::int64_t;

constexpr int64_t kRowGrain = 8;
constexpr double kMaxSimdStep = 1e5;  // cells per sample; beyond it the float offsets lose the lattice

template <class F>
void forRows(int64_t height, Progress& progress, int64_t width, F&& f) {
  tbb::parallel_for(tbb::blocked_range<int64_t>(0, height, kRowGrain),
                    [&](const tbb::blocked_range<int64_t>& r) {
                      for (int64_t j = r.begin(); j < r.end(); ++j) f(j);
                      progress.advance((r.end() - r.begin()) * width);
                    });
}

// Lattice split of one coordinate on one octave, in double (as perlin.cpp).
struct Split {
  double cell;  // floor, as a double (exact)
  double frac;
};
Split splitCoord(double x) {
  const double c = std::floor(x);
  return {c, x - c};
}
int64_t reduce(double cell, int64_t period) {
  const double p = period > 0 ? double(period) : 256.0;
  double m = std::fmod(cell, p);
  if (m < 0) m += p;
  return int64_t(m);
}

// Per-thread buffers of the SIMD path.
struct RowScratch {
  std::vector<std::uint32_t> tables[2][2];
  std::vector<std::uint32_t> codes;
  std::uint32_t coefficients[64];
  std::vector<detail::Chunk> chunks;
  std::vector<float> octave, acc, signal;
};

double fadeF(double t) { return fade(t); }

// The first octave (amplitude 1) turned into its term in place.
void firstOctave(FractalType type, const FractalParams& params, float* acc, float* signal, int64_t count) {
  switch (type) {
    case FractalType::kTurbulence:
      for (int64_t i = 0; i < count; ++i) acc[i] = std::fabs(acc[i]);
      break;
    case FractalType::kBillow:
      for (int64_t i = 0; i < count; ++i) acc[i] = 2.0f * std::fabs(acc[i]) - 1.0f;
      break;
    case FractalType::kRidged: {
      const float offset = float(params.ridgeOffset);
      for (int64_t i = 0; i < count; ++i) {
        const float r = offset - std::fabs(acc[i]);
        signal[i] = r * r;
        acc[i] = signal[i];
      }
      break;
    }
    default: break;
  }
}

void combine(FractalType type, const FractalParams& params, std::size_t k, double amplitude, const float* n,
             float* acc, float* signal, int64_t count) {
  const float a = float(amplitude);
  switch (type) {
    case FractalType::kPerlin:
    case FractalType::kFbm:
      for (int64_t i = 0; i < count; ++i) acc[i] += a * n[i];
      break;
    case FractalType::kTurbulence:
      for (int64_t i = 0; i < count; ++i) acc[i] += a * std::fabs(n[i]);
      break;
    case FractalType::kBillow:
      for (int64_t i = 0; i < count; ++i) acc[i] += a * (2.0f * std::fabs(n[i]) - 1.0f);
      break;
    case FractalType::kRidged: {
      const float offset = float(params.ridgeOffset), gain = float(params.ridgeGain);
      for (int64_t i = 0; i < count; ++i) {
        const float weight = k == 0 ? 1.0f : std::clamp(signal[i] * gain, 0.0f, 1.0f);
        const float r = offset - std::fabs(n[i]);
        signal[i] = r * r * weight;
        acc[i] += a * signal[i];
      }
      break;
    }
    case FractalType::kCellular: break;
  }
}

// Types the row kernels (scalar double and SIMD) cover.
bool rowKernelApplies(const FractalParams& p) {
  return p.type != FractalType::kCellular && p.dimensions <= 3 && p.warp == 0;
}

// One octave's term from its noise value (as Fractal::unwarpedValue).
inline double term(FractalType type, double n, double ridgeOffset, double ridgeGain, std::size_t k,
                   double& signal) {
  switch (type) {
    case FractalType::kTurbulence: return std::fabs(n);
    case FractalType::kBillow: return 2 * std::fabs(n) - 1;
    case FractalType::kRidged: {
      const double weight = k > 0 ? std::clamp(signal * ridgeGain, 0.0, 1.0) : 1.0;
      const double r = ridgeOffset - std::fabs(n);
      signal = r * r * weight;
      return signal;
    }
    default: return n;
  }
}

// Per-row tables of the scalar double path: for the y corner b and z corner
// c, and the 8-bit x lattice index X of a cell corner, the corner's gradient
// x component and the y/z part of its dot product, g_x and g_y·dy_b + g_z·dz_c.
struct CornerTables {
  double gx[2][2][256];
  double yz[2][2][256];
};

void buildCornerTables(const Permutation& perm, const detail::Axis& ay, const detail::Axis& az, bool threeD,
                       const int* indices, int count, CornerTables& t) {
  const int ys[2] = {ay.i0, ay.i1}, zs[2] = {az.i0, az.i1};
  const double dy[2] = {ay.f, ay.f - 1}, dz[2] = {az.f, az.f - 1};
  for (int n = 0; n < count; ++n) {
    const int X = indices[n];
    const int px = perm[X];
    for (int b = 0; b < 2; ++b) {
      const int q = perm[px + ys[b]];
      for (int c = 0; c < (threeD ? 2 : 1); ++c) {
        const int h = perm[q + zs[c]];
        t.gx[b][c][X] = detail::gradX(h);
        t.yz[b][c][X] = detail::gradYZ(h, dy[b], threeD ? dz[c] : 0.0);
      }
    }
  }
}

// The scalar double path for the columns [c0, c1) of one row (out points at
// column c0), with each octave's y and z work hoisted out of the x loop into
// corner tables. Bit-identical to Fractal::value: the same coordinates, the
// same arithmetic (perlin_impl.hpp), the same sum order. The double values
// stay in acc[0 … c1 − c0).
void scalarRow(const Fractal& f, const Sampling& s, int64_t j, int64_t c0, int64_t c1, float* out,
               std::vector<double>& acc, std::vector<double>& signal, CornerTables& t) {
  const FractalParams& p = f.params();
  const bool threeD = p.dimensions == 3;
  const int64_t count = c1 - c0;
  if (int64_t(acc.size()) < count) acc.resize(std::size_t(count)), signal.resize(std::size_t(count));
  std::fill(acc.begin(), acc.begin() + count, 0.0);
  const double y = s.y0 + double(j) * s.dy;
  const auto& octaves = f.octaves();
  int indices[256];
  for (std::size_t k = 0; k < octaves.size(); ++k) {
    const Fractal::Octave& o = octaves[k];
    const double Y = y * o.scale[1] + o.offset[1];
    const double Z = threeD ? s.z * o.scale[2] + o.offset[2] : 0.0;
    const bool rowFinite = std::isfinite(Y) && std::isfinite(Z);
    const detail::Axis ay = detail::split(rowFinite ? Y : 0.0, o.period.y);
    const detail::Axis az = detail::split(rowFinite ? Z : 0.0, threeD ? o.period.z : 0);
    // The x lattice indices this row touches (all 256 if it spans that many).
    const double xFirst = (s.x0 + double(c0) * s.dx) * o.scale[0] + o.offset[0];
    const double xLast = (s.x0 + double(c1 - 1) * s.dx) * o.scale[0] + o.offset[0];
    const double span = std::fabs(xLast - xFirst);
    int n = 0;
    // From 2^51 on, lo + c + 0.5 below no longer steps through consecutive
    // cells: take every index there too.
    if (!(span < 250) || !std::isfinite(span) || !(std::fabs(xFirst) < 0x1p51 && std::fabs(xLast) < 0x1p51)) {
      for (int X = 0; X < 256; ++X) indices[n++] = X;
    } else {
      bool seen[256] = {};
      const double lo = std::floor(std::min(xFirst, xLast));
      for (int c = 0; c <= int(span) + 2; ++c) {
        const detail::Axis a = detail::split(lo + double(c) + 0.5, o.period.x);
        for (int X : {a.i0, a.i1})
          if (!seen[X]) seen[X] = true, indices[n++] = X;
      }
    }
    buildCornerTables(f.permutation(), ay, az, threeD, indices, n, t);
    const double v = fade(ay.f), w = fade(az.f);
    for (int64_t i = c0; i < c1; ++i) {
      const double X = (s.x0 + double(i) * s.dx) * o.scale[0] + o.offset[0];
      double nv = 0.0;
      if (rowFinite && (std::fabs(X) < 0x1p52 || std::isfinite(X))) {
        const detail::Axis ax = detail::split(X, o.period.x);
        const double fx = ax.f, fx1 = ax.f - 1, u = fade(fx);
        const int x0 = ax.i0, x1 = ax.i1;
        const double c000 = t.gx[0][0][x0] * fx + t.yz[0][0][x0],
                     c100 = t.gx[0][0][x1] * fx1 + t.yz[0][0][x1];
        const double c010 = t.gx[1][0][x0] * fx + t.yz[1][0][x0],
                     c110 = t.gx[1][0][x1] * fx1 + t.yz[1][0][x1];
        const double layer0 = detail::lerp(v, detail::lerp(u, c000, c100), detail::lerp(u, c010, c110));
        if (threeD) {
          const double c001 = t.gx[0][1][x0] * fx + t.yz[0][1][x0],
                       c101 = t.gx[0][1][x1] * fx1 + t.yz[0][1][x1];
          const double c011 = t.gx[1][1][x0] * fx + t.yz[1][1][x0],
                       c111 = t.gx[1][1][x1] * fx1 + t.yz[1][1][x1];
          nv = detail::lerp(w, layer0,
                            detail::lerp(v, detail::lerp(u, c001, c101), detail::lerp(u, c011, c111)));
        } else {
          nv = layer0;
        }
      }
      const std::size_t q = std::size_t(i - c0);
      acc[q] += o.amplitude * term(p.type, nv, p.ridgeOffset, p.ridgeGain, k, signal[q]);
    }
  }
  for (int64_t q = 0; q < count; ++q) out[q] = float(acc[std::size_t(q)]);
}

// Per-octave code planes of the SIMD path (see fill).
using CodePlanes = std::vector<std::vector<std::uint16_t>>;

// The SIMD path for the columns [c0, c1) of row j, into out (column c0). The
// segment's origin is x_c0 = x0 + c0·dx as the double path computes it; its
// lattice split is done in double, then every vector-sized chunk's base cell
// and fraction, so float only sees fractions. A whole row (c0 = 0) is what
// this path always computed.
void simdRow(const Fractal& f, const Sampling& s, int64_t j, int64_t c0, int64_t c1, const CodePlanes& planes,
             RowScratch& rs, float* dst) {
  const FractalParams& p = f.params();
  const int lanes = detail::perlinLanes();
  const bool hasCoded = detail::perlinHasCodedPath();
  const int64_t width = c1 - c0;
  rs.octave.resize(std::size_t(width));
  rs.acc.resize(std::size_t(width));
  rs.signal.resize(std::size_t(width));
  // A single plain octave goes straight to the output row.
  const bool direct =
      f.octaves().size() == 1 && (p.type == FractalType::kPerlin || p.type == FractalType::kFbm);
  const double y = s.y0 + double(j) * s.dy;
  const double xOrigin = s.x0 + double(c0) * s.dx;
  const auto& octaves = f.octaves();
  for (std::size_t k = 0; k < octaves.size(); ++k) {
    const Fractal::Octave& o = octaves[k];
    const std::int64_t per[3] = {o.period.x, o.period.y, o.period.z};
    const double* scale = o.scale;
    const Split sy = splitCoord(y * scale[1] + o.offset[1]);
    const Split sz = splitCoord(p.dimensions == 3 ? s.z * scale[2] + o.offset[2] : 0.0);
    const int64_t yi = reduce(sy.cell, per[1]), zi = reduce(sz.cell, p.dimensions == 3 ? per[2] : 0);
    const int64_t ys[2] = {yi & 255, (per[1] > 0 ? (yi + 1) % per[1] : yi + 1) & 255};
    const int64_t zs[2] = {zi & 255, ((p.dimensions == 3 && per[2] > 0) ? (zi + 1) % per[2] : zi + 1) & 255};

    // The row's x lattice: start cell, and the table layout.
    const double xs = scale[0] * s.dx;
    const Split sx0 = splitCoord(xOrigin * scale[0] + o.offset[0]);
    const int64_t x0i = reduce(sx0.cell, per[0]);
    const bool masked = per[0] == 0;
    // The last chunk evaluates whole vectors: its idle lanes reach up to a
    // vector beyond the row's end, so the tables cover that too.
    const int64_t cellsInRow = int64_t(std::ceil(sx0.frac + double(width + lanes) * xs)) + 2;
    const int64_t tableSize = masked ? 512 : cellsInRow + 2;
    const Permutation& perm = f.permutation();
    const double dy[2] = {sy.frac, sy.frac - 1}, dz[2] = {sz.frac, sz.frac - 1};
    // The packed coefficient depends on the hash only through h & 15:
    // tabulate the 16 per (b, c) once per row.
    std::uint32_t packedOf[2][2][16];
    for (int b = 0; b < 2; ++b)
      for (int c = 0; c < 2; ++c)
        for (int h = 0; h < 16; ++h)
          packedOf[b][c][h] =
              detail::packCorner(detail::gradX(h), detail::gradYZ(h, dy[b], p.dimensions == 3 ? dz[c] : 0.0));
    // Busy octaves (a vector spans more than 30 cells) take the coded layout
    // where the target has it; the others take per-corner tables, padded so
    // a chunk's contiguous reads never wrap.
    const bool coded = hasCoded && double(lanes - 1) * xs + 1.0 > 30.0;
    const int64_t entries = (masked ? 256 : tableSize) + detail::kTablePadding;
    if (coded) {
      rs.codes.resize(std::size_t(entries));
      for (int b = 0; b < 2; ++b)
        for (int c = 0; c < 2; ++c)
          for (int h = 0; h < 16; ++h) rs.coefficients[16 * (2 * b + c) + h] = packedOf[b][c][h];
    } else {
      for (int b = 0; b < 2; ++b)
        for (int c = 0; c < 2; ++c) rs.tables[b][c].resize(std::size_t(entries));
    }
    // Masked rows visit only the 8-bit indices they touch (all for busy rows).
    const int64_t visits = masked ? std::min<int64_t>(cellsInRow + detail::kTablePadding, 256) : tableSize;
    const std::uint16_t* plane = coded && !planes.empty() ? planes[k].data() : nullptr;
    for (int64_t t = 0; t < visits; ++t) {
      const int64_t xi = masked ? (x0i + t) & 255 : (x0i + t) % per[0];
      const std::size_t slot = std::size_t(masked ? xi : t);
      if (plane) {
        // Precomputed codes of this octave's slice: two rows of the plane.
        rs.codes[slot] = std::uint32_t(plane[std::size_t(ys[0]) * 256 + std::size_t(xi & 255)]) |
                         (std::uint32_t(plane[std::size_t(ys[1]) * 256 + std::size_t(xi & 255)]) << 16);
        continue;
      }
      const int px = perm[int(xi & 255)];
      std::uint32_t code = 0;
      for (int b = 0; b < 2; ++b) {
        const int q = perm[px + int(ys[b])];
        for (int c = 0; c < 2; ++c) {
          const int h = perm[q + int(zs[c])] & 15;
          if (coded)
            code |= std::uint32_t(h) << (8 * (2 * b + c));
          else
            rs.tables[b][c][slot] = packedOf[b][c][h];
        }
      }
      if (coded) rs.codes[slot] = code;
    }
    if (masked) {
      if (coded)
        std::copy(rs.codes.begin(), rs.codes.begin() + detail::kTablePadding, rs.codes.begin() + 256);
      else
        for (int b = 0; b < 2; ++b)
          for (int c = 0; c < 2; ++c)
            std::copy(rs.tables[b][c].begin(), rs.tables[b][c].begin() + detail::kTablePadding,
                      rs.tables[b][c].begin() + 256);
    }

    // Chunks of one vector: base cell and fraction recomputed in double.
    rs.chunks.clear();
    for (int64_t i = 0; i < width; i += lanes) {
      const double rel = sx0.frac + double(i) * xs;  // ≥ 0, small: exact enough
      const double kc = std::floor(rel);
      detail::Chunk ch;
      ch.base = masked ? std::int32_t((x0i + int64_t(kc)) & 255) : std::int32_t(kc);
      ch.frac = float(rel - kc);
      ch.step = float(xs);
      ch.count = int(std::min<int64_t>(lanes, width - i));
      // Single cell if the last lane (idle ones included) stays below 1,
      // with a margin for float rounding.
      const double reach = double(ch.frac) + double(lanes - 1) * double(ch.step);
      ch.singleCell = reach < 1.0 - 1e-6 ? 1 : 0;
      ch.span = reach < 1e6 ? int(reach) + 1 : 1 << 30;
      rs.chunks.push_back(ch);
    }
    detail::PerlinRow row;
    for (int b = 0; b < 2; ++b)
      for (int c = 0; c < 2; ++c) row.corner[b][c] = coded ? nullptr : rs.tables[b][c].data();
    row.codes = coded ? rs.codes.data() : nullptr;
    row.coefficients = coded ? rs.coefficients : nullptr;
    row.indexMask = masked ? 255u : 0xFFFFFFFFu;
    row.layers = p.dimensions == 3 ? 2 : 1;
    row.v = float(fadeF(sy.frac));
    row.w = float(fadeF(sz.frac));
    if (direct) {
      detail::perlinRow(row, rs.chunks.data(), int(rs.chunks.size()), dst);
    } else {
      detail::perlinRow(row, rs.chunks.data(), int(rs.chunks.size()),
                        k == 0 ? rs.acc.data() : rs.octave.data());
      if (k == 0)
        firstOctave(p.type, p, rs.acc.data(), rs.signal.data(), width);
      else
        combine(p.type, p, k, o.amplitude, rs.octave.data(), rs.acc.data(), rs.signal.data(), width);
    }
  }
  if (!direct) std::copy(rs.acc.begin(), rs.acc.end(), dst);
}

// ---- Where the float path may stand in for the double path -------------
//
// Both paths split the lattice in double, but not at the same points: the
// double path samples X_d = fl(fl(fl(x0 + fl(i·dx))·f) + offset), rounding
// at the magnitude of the coordinate, while the SIMD path splits the
// segment origin once and adds i·dx·f to a fraction. Counting every rounding
// of both (unit roundoff u = 2^-53, first order; |i·dx| ≤ |x0| + |x_i|):
// double path 4, SIMD origin 4, SIMD offsets 6 roundings of magnitudes ≤
// M = f·(|x0| + max|x|) + |offset|, so the two sample points differ by at
// most 16·u·(M + 1) = 2^-49 (M + 1) lattice cells (we use 2^-48: a 2× margin
// for second-order terms). The float kernel resolves a fraction to 2^-24, so
// below M = 2^26 the disagreement (≤ 2^-22 by the bound, ≈ 5·2^-27 < 2^-24
// in a typical rounding count) is below what the float path resolves anyway,
// and the value error it adds, ≤ kSlopeBound × that, is of the order of the
// kernel's own float arithmetic (a few 2^-24). Above it the disagreement
// grows as M·2^-53: 0.04 cells at M = 4e14 (origin 1e14, frequency 4), and
// the default fBm there was 0.20 off (docs/PERFORMANCE.md). Checked by
// bench_noise's BM_SimdDeviationAtMagnitude: the measured deviation stays at
// the float floor (≈1.5e-7) through 2^28 and grows as M·2^-53 from 2^32 on,
// so the limit has a margin of about 16. So a column takes the SIMD path when every
// octave's lattice magnitude, weighted by its amplitude a_k (its share of
// the value error; octave 0 has a_0 = 1), is at most kLatticeMagnitudeLimit:
// with fBm's usual gain = 1/lacunarity every octave weighs the same, with a
// larger gain the highest-frequency octave decides.
constexpr double kLatticeMagnitudeLimit = 0x1p26;
// Float evaluation of one cell, value error (perlin_rows.cpp): packed corner
// coefficient 7·2^-24 (float rounding + the 2 low mantissa bits given to g_x)
// + its multiply-add 2·2^-24; fade ≤ 12·2^-24; an x lerp adds 4 (difference)
// + 48 (fade error × |b − a| ≤ 4) + 2 (rounding); the y and z lerps 8 each:
// 79·2^-24, taken as 80.
constexpr double kCellFloatError = 80 * 0x1p-24;
// Lanes the bound assumes at least (AVX-512): the path choice then does not
// depend on the machine's vector width.
constexpr int kBoundLanes = 16;

// Largest |x| for which every octave's weighted lattice magnitude
// a_k·(f_k·(|x0| + |x|) + |offset_k|) stays within the limit; negative: none.
double simdLimitX(const Fractal& f, double x0) {
  double limit = std::numeric_limits<double>::infinity();
  for (const Fractal::Octave& o : f.octaves()) {
    if (!(o.amplitude > 0)) continue;
    const double budget = kLatticeMagnitudeLimit / o.amplitude - std::fabs(o.offset[0]);
    if (!(budget > 0)) return -1;
    if (o.scale[0] > 0) limit = std::min(limit, budget / o.scale[0] - std::fabs(x0));
  }
  return limit;
}

}  // namespace

bool simdApplies(const Fractal& f, const Sampling& s) {
  const FractalParams& p = f.params();
  if (simdMode() == SimdMode::kScalar) return false;
  if (!rowKernelApplies(p)) return false;
  if (!(s.dx >= 0) || !std::isfinite(s.x0) || !std::isfinite(s.y0) || !std::isfinite(s.z)) return false;
  for (const auto& o : f.octaves()) {
    if (s.dx * o.scale[0] > kMaxSimdStep) return false;
  }
  return true;
}

double simdDeviationBound(const Fractal& f, const Sampling& s, double xFirst, double xLast, int lanes) {
  const FractalParams& p = f.params();
  const double u = 0x1p-24;  // float unit roundoff
  const double B = f.baseBound();
  const double mx = std::max(std::fabs(xFirst), std::fabs(xLast));
  const double lanesM1 = double(std::max(lanes, 1) - 1);
  const double ridge = std::max(std::fabs(p.ridgeOffset), std::fabs(p.ridgeOffset - B));
  double total = 0, partial = 0, previous = 0;  // previous: error of the ridged signal
  const auto& octaves = f.octaves();
  for (std::size_t k = 0; k < octaves.size(); ++k) {
    const Fractal::Octave& o = octaves[k];
    const double f0 = o.scale[0];
    const double magnitude = f0 * (std::fabs(s.x0) + mx) + std::fabs(o.offset[0]);
    const double xs = f0 * s.dx;
    // Lattice-coordinate disagreement (cells): double rounding at the
    // magnitude, and the float chunk coordinate t = frac + lane·step.
    const double dx = 0x1p-48 * (magnitude + 1) + u * (2 + 3 * lanesM1 * xs);
    const double dn = kSlopeBound * dx + kCellFloatError;  // one octave's noise value
    double termBound = B, termError = dn;
    switch (p.type) {
      case FractalType::kBillow:
        termBound = std::max(1.0, 2 * B - 1);
        termError = 2 * dn + 2 * u * termBound;
        break;
      case FractalType::kRidged: {
        // r = offset − |n|, s_k = r²·w_k, w_k = clamp(s_{k−1}·gain, 0, 1).
        const double dr = dn + u * (std::fabs(p.ridgeOffset) + ridge);
        const double dr2 = 2 * ridge * dr + dr * dr + u * ridge * ridge;
        const double dw = k == 0 ? 0.0 : std::min(1.0, p.ridgeGain * previous * (1 + u) + 2 * u);
        termBound = ridge * ridge;
        termError = dr2 + termBound * dw + u * termBound;
        previous = termError;
        break;
      }
      default: break;
    }
    // acc += float(a)·term in float: the amplitude's rounding, the product's
    // and the sum's.
    partial += o.amplitude * termBound;
    total += o.amplitude * termError + u * (2 * o.amplitude * termBound + partial);
  }
  // The double path's own arithmetic (it is the reference, not exact math).
  return total + 0x1p-40 * partial;
}

FillPlan planFill(const Fractal& f, const Sampling& s, std::int64_t width, const FillOptions& options) {
  FillPlan plan;
  plan.roundingBound = 0x1p-24 * std::max(std::fabs(f.boundMin()), std::fabs(f.boundMax()));
  if (width <= 0 || !simdApplies(f, s)) return plan;
  auto xAt = [&](int64_t i) { return s.x0 + double(i) * s.dx; };  // as the double path
  int64_t lo = 0, hi = width;
  if (!options.forceSimd) {
    const double limit = simdLimitX(f, s.x0);
    auto ok = [&](int64_t i) { return std::fabs(xAt(i)) <= limit; };
    // x_i is non-decreasing (dx ≥ 0), so |x_i| falls then rises: the passing
    // columns are one range. z = the first column with x ≥ 0.
    int64_t a = 0, b = width;
    while (a < b) {
      const int64_t m = a + (b - a) / 2;
      if (xAt(m) >= 0)
        b = m;
      else
        a = m + 1;
    }
    const int64_t z = a;
    // Left of z, |x| decreases: the first passing column.
    a = 0, b = z;
    while (a < b) {
      const int64_t m = a + (b - a) / 2;
      if (ok(m))
        b = m;
      else
        a = m + 1;
    }
    const int64_t leftFirst = a;  // z if none passes left of z
    // From z on, |x| increases: one past the last passing column.
    a = z, b = width;
    while (a < b) {
      const int64_t m = a + (b - a) / 2;
      if (ok(m))
        a = m + 1;
      else
        b = m;
    }
    const int64_t rightEnd = a;  // z if none passes from z on
    if (leftFirst < z) {
      lo = leftFirst, hi = rightEnd;  // the left run ends at z − 1; the right run (if any) starts at z
    } else {
      lo = z, hi = rightEnd;
    }
  }
  if (lo >= hi) return plan;
  plan.simdBegin = lo, plan.simdEnd = hi;
  plan.simdBound =
      simdDeviationBound(f, s, xAt(lo), xAt(hi - 1), std::max(kBoundLanes, detail::perlinLanes()));
  return plan;
}

void fill(const Fractal& f, const Sampling& s, GridView<float> out, Stats* stats, ProgressSink* sink,
          const FillOptions& options) {
  StageTimer timer(stats, "noise");
  Progress progress(sink, "noise", out.width() * out.height());
  const FractalParams& p = f.params();
  const int64_t width = out.width(), height = out.height();
  const FillPlan plan = planFill(f, s, width, options);
  const int64_t simdBegin = plan.simdBegin, simdEnd = plan.simdEnd;
  const bool simd = simdEnd > simdBegin;
  const bool exact = options.exactDeviation;
  std::atomic<std::uint64_t> worstBits{0};  // bit pattern of a non-negative double: ordered like the value
  auto noteDeviation = [&](double dev) {
    std::uint64_t bits;
    std::memcpy(&bits, &dev, sizeof bits);
    std::uint64_t seen = worstBits.load(std::memory_order_relaxed);
    while (bits > seen && !worstBits.compare_exchange_weak(seen, bits)) {
    }
  };

  if (!rowKernelApplies(p)) {
    forRows(height, progress, width, [&](int64_t j) {
      float* row = out.row(j);
      const double y = s.y0 + double(j) * s.dy;
      double worst = 0;
      for (int64_t i = 0; i < width; ++i) {
        const double v = f.value(s.x0 + double(i) * s.dx, y, s.z, s.w);
        row[i] = float(v);
        if (exact) worst = std::max(worst, std::fabs(double(row[i]) - v));
      }
      if (exact) noteDeviation(worst);
    });
  } else {
    // Large images: precompute, per octave, the gradient codes of its z slice
    // on the whole 256 × 256 (y, x) lattice (h & 15 of the z0 and z1 corners in
    // two bytes), so that busy rows read codes instead of hashing.
    CodePlanes planes;
    if (simd && detail::perlinHasCodedPath() && (simdEnd - simdBegin) * height >= (int64_t{1} << 18)) {
      const auto& octs = f.octaves();
      planes.resize(octs.size());
      tbb::parallel_for(std::size_t{0}, octs.size(), [&](std::size_t k) {
        const Fractal::Octave& o = octs[k];
        const Split sz = splitCoord(p.dimensions == 3 ? s.z * o.scale[2] + o.offset[2] : 0.0);
        const int64_t zi = reduce(sz.cell, p.dimensions == 3 ? o.period.z : 0);
        const int64_t zs[2] = {
            zi & 255, ((p.dimensions == 3 && o.period.z > 0) ? (zi + 1) % o.period.z : zi + 1) & 255};
        const Permutation& perm = f.permutation();
        auto& plane = planes[k];
        plane.resize(256 * 256);
        for (int y = 0; y < 256; ++y)
          for (int x = 0; x < 256; ++x) {
            const int q = perm[perm[x] + y];
            plane[std::size_t(y) * 256 + std::size_t(x)] =
                std::uint16_t((perm[q + int(zs[0])] & 15) | ((perm[q + int(zs[1])] & 15) << 8));
          }
      });
    }
    struct Rows {
      std::vector<double> acc, signal;
      CornerTables tables;
      std::vector<float> check;
    };
    tbb::enumerable_thread_specific<Rows> rows;
    tbb::enumerable_thread_specific<RowScratch> scratch;
    forRows(height, progress, width, [&](int64_t j) {
      float* dst = out.row(j);
      Rows& r = rows.local();
      double worst = 0;
      // Deviation of out[c0 … c1) from the double values left in r.acc.
      auto compare = [&](int64_t c0, int64_t c1, const float* values) {
        for (int64_t i = c0; i < c1; ++i)
          worst = std::max(worst, std::fabs(double(values[i - c0]) - r.acc[std::size_t(i - c0)]));
      };
      if (simd) {
        simdRow(f, s, j, simdBegin, simdEnd, planes, scratch.local(), dst + simdBegin);
        if (exact) {
          r.check.resize(std::size_t(simdEnd - simdBegin));
          scalarRow(f, s, j, simdBegin, simdEnd, r.check.data(), r.acc, r.signal, r.tables);
          compare(simdBegin, simdEnd, dst + simdBegin);
        }
      }
      for (const auto& [c0, c1] : {std::pair(int64_t{0}, simdBegin), std::pair(simdEnd, width)}) {
        if (c0 >= c1) continue;
        scalarRow(f, s, j, c0, c1, dst + c0, r.acc, r.signal, r.tables);
        if (exact) compare(c0, c1, dst + c0);
      }
      if (exact) noteDeviation(worst);
    });
  }
  if (stats) {
    using MinMax = std::pair<float, float>;
    const MinMax range = tbb::parallel_reduce(
        tbb::blocked_range<int64_t>(0, out.height(), 16),
        MinMax{std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity()},
        [&](const tbb::blocked_range<int64_t>& r, MinMax m) {
          for (int64_t j = r.begin(); j < r.end(); ++j) {
            const float* row = out.row(j);
            for (int64_t i = 0; i < width; ++i)
              m.first = std::min(m.first, row[i]), m.second = std::max(m.second, row[i]);
          }
          return m;
        },
        [](MinMax a, MinMax b) {
          return MinMax{std::min(a.first, b.first), std::max(a.second, b.second)};
        });
    const double lo = range.first, hi = range.second;
    const int64_t simdColumns = simdEnd - simdBegin;
    const int64_t doublePieces = width <= 0 ? 0 : (simd ? int(simdBegin > 0) + int(simdEnd < width) : 1);
    stats->setCount("samples", width * height);
    stats->setCount("octaves", f.octavesUsed());
    stats->setCount("simd", simd ? 1 : 0);
    stats->setCount("simd_samples", simdColumns * height);
    stats->setCount("double_samples", (width - simdColumns) * height);
    stats->setCount("simd_segments", simd ? height : 0);
    stats->setCount("double_segments", doublePieces * height);
    stats->setCount("simd_deviation_measured", exact ? 1 : 0);
    stats->setMetric("value_min", lo);
    stats->setMetric("value_max", hi);
    // The bound over every sample: the SIMD columns' analytic bound, and the
    // float rounding of the double columns.
    const double bound = std::max(simd ? plan.simdBound : 0.0, doublePieces > 0 ? plan.roundingBound : 0.0);
    if (exact) {
      const std::uint64_t bits = worstBits.load();
      double dev;
      std::memcpy(&dev, &bits, sizeof dev);
      stats->setMetric("simd_max_deviation", dev, "measured over every sample, vs double path");
      stats->setMetric("simd_deviation_bound", bound, "analytic bound, vs double path");
    } else {
      stats->setMetric("simd_max_deviation", bound, "analytic bound over every sample, vs double path");
    }
  }
}

void fillWithGradient(const Fractal& f, const Sampling& s, GridView<float> values, GridView<vec2> gradient,
                      Stats* stats, ProgressSink* sink) {
  StageTimer timer(stats, "noise");
  Progress progress(sink, "noise", values.width() * values.height());
  forRows(values.height(), progress, values.width(), [&](int64_t j) {
    const double y = s.y0 + double(j) * s.dy;
    float* v = values.row(j);
    vec2* g = gradient.row(j);
    for (int64_t i = 0; i < values.width(); ++i) {
      const Sample smp = f.sample(s.x0 + double(i) * s.dx, y, s.z, s.w);
      v[i] = float(smp.value);
      g[i] = vec2(float(smp.gradient[0]), float(smp.gradient[1]));
    }
  });
  if (stats) {
    stats->setCount("samples", values.width() * values.height());
    stats->setCount("octaves", f.octavesUsed());
    stats->setCount("simd", 0);
  }
}

void fillTexture(const Texture& texture, const Sampling& s, GridView<float> values, Grid<vec2>* gradient,
                 Stats* stats, ProgressSink* sink) {
  StageTimer timer(stats, "texture");
  Progress progress(sink, "texture", values.width() * values.height());
  forRows(values.height(), progress, values.width(), [&](int64_t j) {
    const double y = s.y0 + double(j) * s.dy;
    float* v = values.row(j);
    for (int64_t i = 0; i < values.width(); ++i) {
      const Sample smp = texture.pattern(s.x0 + double(i) * s.dx, y, s.z);
      v[i] = float(smp.value);
      if (gradient) (*gradient)(i, j) = vec2(float(smp.gradient[0]), float(smp.gradient[1]));
    }
  });
  if (stats) stats->setCount("samples", values.width() * values.height());
}

}  // namespace proc::noise
