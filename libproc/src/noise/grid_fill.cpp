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
constexpr int64_t kCheckStride = 509;  // SIMD self-check: one sample in 509 (prime: no pattern)
constexpr double kMaxSimdStep = 1e5;   // cells per sample; beyond it the float offsets lose the lattice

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

// The scalar double path for one row, with each octave's y and z work
// hoisted out of the x loop into corner tables. Bit-identical to
// Fractal::value: the same coordinates, the same arithmetic (perlin_impl.hpp),
// the same sum order.
void scalarRow(const Fractal& f, const Sampling& s, int64_t j, float* out, std::vector<double>& acc,
               std::vector<double>& signal, CornerTables& t) {
  const FractalParams& p = f.params();
  const bool threeD = p.dimensions == 3;
  const int64_t width = int64_t(acc.size());
  std::fill(acc.begin(), acc.end(), 0.0);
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
    const double xFirst = s.x0 * o.scale[0] + o.offset[0];
    const double xLast = (s.x0 + double(width - 1) * s.dx) * o.scale[0] + o.offset[0];
    const double span = std::fabs(xLast - xFirst);
    int count = 0;
    if (!(span < 250) || !std::isfinite(span)) {
      for (int X = 0; X < 256; ++X) indices[count++] = X;
    } else {
      bool seen[256] = {};
      const double lo = std::floor(std::min(xFirst, xLast));
      for (int c = 0; c <= int(span) + 2; ++c) {
        const detail::Axis a = detail::split(lo + double(c) + 0.5, o.period.x);
        for (int X : {a.i0, a.i1})
          if (!seen[X]) seen[X] = true, indices[count++] = X;
      }
    }
    buildCornerTables(f.permutation(), ay, az, threeD, indices, count, t);
    const double v = fade(ay.f), w = fade(az.f);
    for (int64_t i = 0; i < width; ++i) {
      const double X = (s.x0 + double(i) * s.dx) * o.scale[0] + o.offset[0];
      double n = 0.0;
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
          n = detail::lerp(w, layer0,
                           detail::lerp(v, detail::lerp(u, c001, c101), detail::lerp(u, c011, c111)));
        } else {
          n = layer0;
        }
      }
      acc[std::size_t(i)] +=
          o.amplitude * term(p.type, n, p.ridgeOffset, p.ridgeGain, k, signal[std::size_t(i)]);
    }
  }
  for (int64_t i = 0; i < width; ++i) out[i] = float(acc[std::size_t(i)]);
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

void fill(const Fractal& f, const Sampling& s, GridView<float> out, Stats* stats, ProgressSink* sink) {
  StageTimer timer(stats, "noise");
  Progress progress(sink, "noise", out.width() * out.height());
  const FractalParams& p = f.params();
  const bool simd = simdApplies(f, s);
  const int64_t width = out.width();
  std::atomic<std::uint64_t> worstBits{0};  // bit pattern of a non-negative double: ordered like the value

  if (!simd && rowKernelApplies(p)) {
    struct Rows {
      std::vector<double> acc, signal;
      CornerTables tables;
    };
    tbb::enumerable_thread_specific<Rows> rows;
    forRows(out.height(), progress, width, [&](int64_t j) {
      Rows& r = rows.local();
      r.acc.resize(std::size_t(width));
      r.signal.resize(std::size_t(width));
      scalarRow(f, s, j, out.row(j), r.acc, r.signal, r.tables);
    });
  } else if (!simd) {
    forRows(out.height(), progress, width, [&](int64_t j) {
      float* row = out.row(j);
      const double y = s.y0 + double(j) * s.dy;
      for (int64_t i = 0; i < width; ++i) row[i] = float(f.value(s.x0 + double(i) * s.dx, y, s.z, s.w));
    });
  } else {
    const int lanes = detail::perlinLanes();
    const bool hasCoded = detail::perlinHasCodedPath();
    // Large images: precompute, per octave, the gradient codes of its z slice
    // on the whole 256 × 256 (y, x) lattice (h & 15 of the z0 and z1 corners in
    // two bytes), so that busy rows read codes instead of hashing.
    std::vector<std::vector<std::uint16_t>> planes;
    if (hasCoded && width * out.height() >= (int64_t{1} << 18)) {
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
    tbb::enumerable_thread_specific<RowScratch> scratch;
    forRows(out.height(), progress, width, [&](int64_t j) {
      RowScratch& rs = scratch.local();
      rs.octave.resize(std::size_t(width));
      rs.acc.resize(std::size_t(width));
      rs.signal.resize(std::size_t(width));
      float* dst = out.row(j);
      // A single plain octave goes straight to the output row.
      const bool direct =
          f.octaves().size() == 1 && (p.type == FractalType::kPerlin || p.type == FractalType::kFbm);
      const double y = s.y0 + double(j) * s.dy;
      const auto& octaves = f.octaves();
      for (std::size_t k = 0; k < octaves.size(); ++k) {
        const Fractal::Octave& o = octaves[k];
        const std::int64_t per[3] = {o.period.x, o.period.y, o.period.z};
        const double* scale = o.scale;
        const Split sy = splitCoord(y * scale[1] + o.offset[1]);
        const Split sz = splitCoord(p.dimensions == 3 ? s.z * scale[2] + o.offset[2] : 0.0);
        const int64_t yi = reduce(sy.cell, per[1]), zi = reduce(sz.cell, p.dimensions == 3 ? per[2] : 0);
        const int64_t ys[2] = {yi & 255, (per[1] > 0 ? (yi + 1) % per[1] : yi + 1) & 255};
        const int64_t zs[2] = {zi & 255,
                               ((p.dimensions == 3 && per[2] > 0) ? (zi + 1) % per[2] : zi + 1) & 255};

        // The row's x lattice: start cell, and the table layout.
        const double xs = scale[0] * s.dx;
        const Split sx0 = splitCoord(s.x0 * scale[0] + o.offset[0]);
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
              packedOf[b][c][h] = detail::packCorner(
                  detail::gradX(h), detail::gradYZ(h, dy[b], p.dimensions == 3 ? dz[c] : 0.0));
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
        const int64_t visits =
            masked ? std::min<int64_t>(cellsInRow + detail::kTablePadding, 256) : tableSize;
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
      // Self-check against the double path on a sparse, fixed pattern.
      for (int64_t i = (j * 7) % kCheckStride; i < width; i += kCheckStride) {
        const double ref = f.value(s.x0 + double(i) * s.dx, y, s.z, s.w);
        const double dev = std::fabs(double(dst[i]) - ref);
        std::uint64_t bits;
        std::memcpy(&bits, &dev, sizeof bits);
        std::uint64_t seen = worstBits.load(std::memory_order_relaxed);
        while (bits > seen && !worstBits.compare_exchange_weak(seen, bits)) {
        }
      }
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
    stats->setCount("samples", width * out.height());
    stats->setCount("octaves", f.octavesUsed());
    stats->setCount("simd", simd ? 1 : 0);
    stats->setMetric("value_min", lo);
    stats->setMetric("value_max", hi);
    if (simd) {
      const std::uint64_t bits = worstBits.load();
      double dev;
      std::memcpy(&dev, &bits, sizeof dev);
      stats->setMetric("simd_max_deviation", dev, "(vs double path)");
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
