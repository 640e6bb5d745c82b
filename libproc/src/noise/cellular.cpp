#include "proc/noise/cellular.hpp"

#include <algorithm>
#include <cmath>

#include "proc/core/enum_names.hpp"
#include "proc/core/rng.hpp"

namespace proc::noise {

namespace {

constexpr std::uint64_t kCellLevel = 0x43454C4C;  // "CELL"
constexpr double kMaxCell = 0x1p52;               // beyond this a double is an integer anyway

// Cell index of x, reduced so that it fits an int64 (exact: fmod).
std::int64_t cellIndex(double fl, std::int64_t period) {
  if (period > 0) {
    double m = std::fmod(fl, double(period));
    if (m < 0) m += double(period);
    return std::int64_t(m);
  }
  return std::int64_t(std::fmod(fl, kMaxCell));
}

std::int64_t wrapCell(std::int64_t c, std::int64_t period) {
  if (period <= 0) return c;
  c %= period;
  return c < 0 ? c + period : c;
}

double metricOf(Distance m, const double* d, int n) {
  double r = 0;
  switch (m) {
    case Distance::kEuclidean:
      for (int i = 0; i < n; ++i) r += d[i] * d[i];
      return std::sqrt(r);
    case Distance::kManhattan:
      for (int i = 0; i < n; ++i) r += std::fabs(d[i]);
      return r;
    case Distance::kChebyshev:
      for (int i = 0; i < n; ++i) r = std::max(r, std::fabs(d[i]));
      return r;
  }
  return r;
}

// ∂distance/∂sample for offset d = sample − feature.
void metricGradient(Distance m, const double* d, int n, double dist, double* g) {
  for (int i = 0; i < n; ++i) g[i] = 0;
  if (dist <= 0) return;
  switch (m) {
    case Distance::kEuclidean:
      for (int i = 0; i < n; ++i) g[i] = d[i] / dist;
      break;
    case Distance::kManhattan:
      for (int i = 0; i < n; ++i) g[i] = d[i] > 0 ? 1.0 : d[i] < 0 ? -1.0 : 0.0;
      break;
    case Distance::kChebyshev: {
      int k = 0;
      for (int i = 1; i < n; ++i)
        if (std::fabs(d[i]) > std::fabs(d[k])) k = i;
      g[k] = d[k] > 0 ? 1.0 : -1.0;
      break;
    }
  }
}

template <int N>
Cellular search(std::uint64_t seed, const double* x, Distance metric, const std::int64_t* period) {
  Cellular r;
  for (int i = 0; i < N; ++i)
    if (!std::isfinite(x[i])) return r;
  double fl[N], f[N];
  std::int64_t cell[N];
  for (int i = 0; i < N; ++i) {
    fl[i] = std::floor(x[i]);
    f[i] = x[i] - fl[i];
    cell[i] = cellIndex(fl[i], period[i]);
  }
  double best1 = 1e300, best2 = 1e300;
  double d1[N] = {}, d2[N] = {};
  // Visit offsets −2…2 per axis; skip a cell whose box is farther than F2.
  int off[N];
  for (int i = 0; i < N; ++i) off[i] = -2;
  for (;;) {
    double gap[N];
    for (int i = 0; i < N; ++i)
      gap[i] = off[i] > 0 ? double(off[i]) - f[i] : off[i] < 0 ? f[i] - double(off[i] + 1) : 0.0;
    if (metricOf(metric, gap, N) < best2) {
      std::int64_t c[N];
      for (int i = 0; i < N; ++i) c[i] = wrapCell(cell[i] + off[i], period[i]);
      const std::uint64_t h =
          rng::hash(seed, c[0], N > 1 ? c[1] : 0,
                    kCellLevel + (N > 2 ? std::uint64_t(c[2]) * 0x9E3779B97F4A7C15ull : 0));
      double d[N];
      for (int i = 0; i < N; ++i) {
        const double jitter = rng::toUniform(rng::mix64(h + std::uint64_t(i) * rng::kGolden));
        d[i] = f[i] - (double(off[i]) + jitter);
      }
      const double dist = metricOf(metric, d, N);
      if (dist < best1) {
        best2 = best1;
        std::copy(d1, d1 + N, d2);
        best1 = dist;
        std::copy(d, d + N, d1);
      } else if (dist < best2) {
        best2 = dist;
        std::copy(d, d + N, d2);
      }
    }
    int k = 0;
    while (k < N && ++off[k] > 2) off[k++] = -2;
    if (k == N) break;
  }
  r.f1 = best1;
  r.f2 = best2;
  metricGradient(metric, d1, N, best1, r.g1);
  metricGradient(metric, d2, N, best2, r.g2);
  return r;
}

}  // namespace

namespace {
constexpr auto kDistanceNames = enumNames<Distance>({{Distance::kEuclidean, "euclidean"},
                                                     {Distance::kManhattan, "manhattan"},
                                                     {Distance::kChebyshev, "chebyshev"}});
}  // namespace

std::optional<Distance> parseDistance(std::string_view name) { return kDistanceNames.parse(name); }

namespace {
constexpr auto kCellularReturnNames = enumNames<CellularReturn>(
    {{CellularReturn::kF1, "f1"}, {CellularReturn::kF2, "f2"}, {CellularReturn::kF2MinusF1, "f2-f1"}});
}  // namespace

std::optional<CellularReturn> parseCellularReturn(std::string_view name) {
  return kCellularReturnNames.parse(name);
}

Cellular cellular2(std::uint64_t seed, double x, double y, Distance metric, const Period& period) {
  const double p[2] = {x, y};
  const std::int64_t per[2] = {period.x, period.y};
  return search<2>(seed, p, metric, per);
}

Cellular cellular3(std::uint64_t seed, double x, double y, double z, Distance metric, const Period& period) {
  const double p[3] = {x, y, z};
  const std::int64_t per[3] = {period.x, period.y, period.z};
  return search<3>(seed, p, metric, per);
}

double cellularBound(int dimensions, Distance metric, CellularReturn what) {
  const bool three = dimensions >= 3;
  double f1 = 0, f2 = 0;
  switch (metric) {
    case Distance::kEuclidean:
      f1 = three ? std::sqrt(3.0) : std::sqrt(2.0);
      f2 = three ? std::sqrt(6.0) : std::sqrt(5.0);
      break;
    case Distance::kManhattan:
      f1 = three ? 3.0 : 2.0;
      f2 = three ? 4.0 : 3.0;
      break;
    case Distance::kChebyshev:
      f1 = 1.0;
      f2 = 2.0;
      break;
  }
  return what == CellularReturn::kF1 ? f1 : f2;
}

}  // namespace proc::noise
