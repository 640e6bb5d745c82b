// Internal pieces of improved Perlin noise shared by the point functions
// (perlin.cpp) and the row-oriented scalar path (grid_fill.cpp), so both
// compute the same bits.
#pragma once

#include <cmath>
#include <cstdint>

#include "proc/noise/perlin.hpp"

namespace proc::noise::detail {

// Perlin's reference grad(hash, x, y, z), term for term.
constexpr double grad3(int hash, double x, double y, double z) {
  const int h = hash & 15;
  const double u = h < 8 ? x : y;
  const double v = h < 4 ? y : (h == 12 || h == 14 ? x : z);
  return ((h & 1) == 0 ? u : -u) + ((h & 2) == 0 ? v : -v);
}

// The gradient vectors grad3 dots with: the 12 cube edges, with (1,1,0),
// (0,−1,1), (−1,1,0), (0,−1,−1) repeated — read off grad3 itself.
struct GradTable {
  signed char g[16][3];
};
constexpr GradTable makeGradTable() {
  GradTable t{};
  for (int h = 0; h < 16; ++h) {
    t.g[h][0] = static_cast<signed char>(grad3(h, 1, 0, 0));
    t.g[h][1] = static_cast<signed char>(grad3(h, 0, 1, 0));
    t.g[h][2] = static_cast<signed char>(grad3(h, 0, 0, 1));
  }
  return t;
}
inline constexpr GradTable kGradTable = makeGradTable();
inline constexpr auto& kGrad3 = kGradTable.g;
static_assert(kGrad3[13][0] == 0 && kGrad3[13][1] == -1 && kGrad3[13][2] == 1);

// One axis of the lattice split: the cell's two corner indices (already
// reduced mod the period and to the 256-entry table) and the fraction.
struct Axis {
  int i0, i1;
  double f;
};

inline Axis split(double x, std::int64_t period) {
  if (std::fabs(x) < 0x1p52) {
    // Fast exact path (no libm floor, which the x86-64 baseline lacks as an
    // instruction): truncate, step down for negatives; the cell fits an
    // int64, and two's complement & 255 reduces negative cells mod 256 too.
    std::int64_t c = static_cast<std::int64_t>(x);
    if (double(c) > x) --c;
    const double f = x - double(c);  // exact
    if (period <= 0) return {int(c & 255), int((c + 1) & 255), f};
    std::int64_t i = c % period;
    if (i < 0) i += period;
    const std::int64_t j = i + 1 == period ? 0 : i + 1;
    return {int(i & 255), int(j & 255), f};
  }
  // |x| ≥ 2^52: x is an integer; reduce it exactly with fmod.
  const double fl = std::floor(x);
  const double f = x - fl;
  const double p = period > 0 ? double(period) : 256.0;
  double m = std::fmod(fl, p);  // exact
  if (m < 0) m += p;
  const auto i = static_cast<std::int64_t>(m);
  const std::int64_t j = i + 1 == std::int64_t(p) ? 0 : i + 1;
  return {int(i & 255), int(j & 255), f};
}

// grad3 through the table: g · (x, y, z) with g ∈ {−1, 0, 1}³ is exact and
// equal to the reference's ±u ± v (up to the sign of a zero), without branches.
struct GradTableD {
  double g[16][4];
};
constexpr GradTableD makeGradTableD() {
  GradTableD t{};
  for (int h = 0; h < 16; ++h)
    for (int i = 0; i < 3; ++i) t.g[h][i] = kGrad3[h][i];
  return t;
}
inline constexpr GradTableD kGradD = makeGradTableD();  // as doubles: no int → double conversions

// Every gradient has exactly one zero component, so this association gives
// the same bits as the reference's ±u ± v (up to the sign of a zero); it is
// written x-last-added so that the y and z part can be tabulated per row.
inline double gradYZ(int h, double y, double z) {
  const double* g = kGradD.g[h & 15];
  return g[1] * y + g[2] * z;
}
inline double gradX(int h) { return kGradD.g[h & 15][0]; }
inline double gradDot(int h, double x, double y, double z) { return gradX(h) * x + gradYZ(h, y, z); }

inline double lerp(double t, double a, double b) { return a + t * (b - a); }

// The 3D cell evaluation, straight-line as Perlin's reference.
inline double perlin3Cell(const Permutation& p, const Axis& ax, const Axis& ay, const Axis& az) {
  const double fx = ax.f, fy = ay.f, fz = az.f;
  const double u = fade(fx), v = fade(fy), w = fade(fz);
  const int px0 = p[ax.i0], px1 = p[ax.i1];
  const int a0 = p[px0 + ay.i0], a1 = p[px0 + ay.i1];  // x0: y0, y1
  const int b0 = p[px1 + ay.i0], b1 = p[px1 + ay.i1];  // x1: y0, y1
  const double c000 = gradDot(p[a0 + az.i0], fx, fy, fz), c100 = gradDot(p[b0 + az.i0], fx - 1, fy, fz);
  const double c010 = gradDot(p[a1 + az.i0], fx, fy - 1, fz),
               c110 = gradDot(p[b1 + az.i0], fx - 1, fy - 1, fz);
  const double c001 = gradDot(p[a0 + az.i1], fx, fy, fz - 1),
               c101 = gradDot(p[b0 + az.i1], fx - 1, fy, fz - 1);
  const double c011 = gradDot(p[a1 + az.i1], fx, fy - 1, fz - 1),
               c111 = gradDot(p[b1 + az.i1], fx - 1, fy - 1, fz - 1);
  return lerp(w, lerp(v, lerp(u, c000, c100), lerp(u, c010, c110)),
              lerp(v, lerp(u, c001, c101), lerp(u, c011, c111)));
}

// The 2D cell (the z = 0 slice of 3D).
inline double perlin2Cell(const Permutation& p, const Axis& ax, const Axis& ay) {
  const double fx = ax.f, fy = ay.f;
  const double u = fade(fx), v = fade(fy);
  const int px0 = p[ax.i0], px1 = p[ax.i1];
  const double c00 = gradDot(p[p[px0 + ay.i0]], fx, fy, 0.0),
               c10 = gradDot(p[p[px1 + ay.i0]], fx - 1, fy, 0.0);
  const double c01 = gradDot(p[p[px0 + ay.i1]], fx, fy - 1, 0.0),
               c11 = gradDot(p[p[px1 + ay.i1]], fx - 1, fy - 1, 0.0);
  return lerp(v, lerp(u, c00, c10), lerp(u, c01, c11));
}

}  // namespace proc::noise::detail
