#include "proc/noise/perlin.hpp"

#include "perlin_impl.hpp"

#include <cmath>

namespace proc::noise {

namespace {

using detail::Axis;
using detail::gradDot;
using detail::kGrad3;
using detail::lerp;
using detail::split;

inline bool finite(double a, double b = 0, double c = 0, double d = 0) {
  return std::isfinite(a) && std::isfinite(b) && std::isfinite(c) && std::isfinite(d);
}

// The 8 corners of a 3D cell: hash and contribution, in the reference's order
// c[z][y][x].
struct Cell3 {
  int h[2][2][2];
  double c[2][2][2];
};

inline void corners3(const Permutation& p, const Axis& ax, const Axis& ay, const Axis& az, double wComp,
                     int wSign, Cell3& cell) {
  const int xs[2] = {ax.i0, ax.i1}, ys[2] = {ay.i0, ay.i1}, zs[2] = {az.i0, az.i1};
  const double dx[2] = {ax.f, ax.f - 1}, dy[2] = {ay.f, ay.f - 1}, dz[2] = {az.f, az.f - 1};
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      const int row = p[p[xs[a]] + ys[b]];
      for (int c = 0; c < 2; ++c) {
        const int h = p[row + zs[c]];
        cell.h[c][b][a] = h;
        double v = gradDot(h, dx[a], dy[b], dz[c]);
        if (wSign) v += ((h & 16) ? -1.0 : 1.0) * wComp;
        cell.c[c][b][a] = v;
      }
    }
}

// Reference blend order: lerp(w, lerp(v, lerp(u, …), …), …).
inline double blend3(const double c[2][2][2], double u, double v, double w) {
  return lerp(w, lerp(v, lerp(u, c[0][0][0], c[0][0][1]), lerp(u, c[0][1][0], c[0][1][1])),
              lerp(v, lerp(u, c[1][0][0], c[1][0][1]), lerp(u, c[1][1][0], c[1][1][1])));
}

// Value and gradient of the trilinear blend of corner contributions whose
// own gradients are g (per corner), with fades u, v, w and fade slopes.
struct Grad3 {
  double value, dx, dy, dz;
};

Grad3 blend3Grad(const Cell3& cell, const Axis& ax, const Axis& ay, const Axis& az) {
  const double u = fade(ax.f), v = fade(ay.f), w = fade(az.f);
  const double du = fadeDerivative(ax.f), dv = fadeDerivative(ay.f), dw = fadeDerivative(az.f);
  const auto& c = cell.c;
  Grad3 r{};
  r.value = blend3(c, u, v, w);
  // Σ weight · corner gradient.
  double gx[2][2][2], gy[2][2][2], gz[2][2][2];
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 2; ++x) {
        const auto& g = kGrad3[cell.h[z][y][x] & 15];
        gx[z][y][x] = g[0];
        gy[z][y][x] = g[1];
        gz[z][y][x] = g[2];
      }
  r.dx = blend3(gx, u, v, w);
  r.dy = blend3(gy, u, v, w);
  r.dz = blend3(gz, u, v, w);
  // Plus the fades' slopes times the differences across each axis.
  r.dx += du * lerp(w, lerp(v, c[0][0][1] - c[0][0][0], c[0][1][1] - c[0][1][0]),
                    lerp(v, c[1][0][1] - c[1][0][0], c[1][1][1] - c[1][1][0]));
  r.dy += dv * lerp(w, lerp(u, c[0][1][0] - c[0][0][0], c[0][1][1] - c[0][0][1]),
                    lerp(u, c[1][1][0] - c[1][0][0], c[1][1][1] - c[1][0][1]));
  r.dz += dw * lerp(v, lerp(u, c[1][0][0] - c[0][0][0], c[1][0][1] - c[0][0][1]),
                    lerp(u, c[1][1][0] - c[0][1][0], c[1][1][1] - c[0][1][1]));
  return r;
}

// 4D: the X lattice of layer W is shifted by p[W] − p[0].
inline Axis shifted(const Permutation& p, const Axis& ax, int w) {
  const int s = p[w] - p[0];
  return {(ax.i0 + s) & 255, (ax.i1 + s) & 255, ax.f};
}

}  // namespace

double perlin3(const Permutation& p, double x, double y, double z, const Period& period) {
  // The fast split's range test also rejects NaN; infinities are checked
  // only off the fast path.
  if (!(std::fabs(x) < 0x1p52 && std::fabs(y) < 0x1p52 && std::fabs(z) < 0x1p52) && !finite(x, y, z))
    return 0.0;
  return perlin3Cell(p, split(x, period.x), split(y, period.y), split(z, period.z));
}

double perlin2(const Permutation& p, double x, double y, const Period& period) {
  if (!finite(x, y)) return 0.0;
  return detail::perlin2Cell(p, split(x, period.x), split(y, period.y));
}

double perlin4(const Permutation& p, double x, double y, double z, double w, const Period& period) {
  if (!finite(x, y, z, w)) return 0.0;
  const Axis ax = split(x, period.x), ay = split(y, period.y), az = split(z, period.z),
             aw = split(w, period.w);
  Cell3 lo, hi;
  corners3(p, shifted(p, ax, aw.i0), ay, az, aw.f, 1, lo);
  corners3(p, shifted(p, ax, aw.i1), ay, az, aw.f - 1, 1, hi);
  const double u = fade(ax.f), v = fade(ay.f), t = fade(az.f);
  return lerp(fade(aw.f), blend3(lo.c, u, v, t), blend3(hi.c, u, v, t));
}

Noise3 perlin3Grad(const Permutation& p, double x, double y, double z, const Period& period) {
  if (!finite(x, y, z)) return {0, 0, 0, 0};
  const Axis ax = split(x, period.x), ay = split(y, period.y), az = split(z, period.z);
  Cell3 cell;
  corners3(p, ax, ay, az, 0.0, 0, cell);
  const Grad3 g = blend3Grad(cell, ax, ay, az);
  return {g.value, g.dx, g.dy, g.dz};
}

Noise2 perlin2Grad(const Permutation& p, double x, double y, const Period& period) {
  if (!finite(x, y)) return {0, 0, 0};
  const Noise3 n = perlin3Grad(p, x, y, 0.0, {period.x, period.y, 0, 0});
  return {perlin2(p, x, y, period), n.dx, n.dy};
}

Noise4 perlin4Grad(const Permutation& p, double x, double y, double z, double w, const Period& period) {
  if (!finite(x, y, z, w)) return {0, 0, 0, 0, 0};
  const Axis ax = split(x, period.x), ay = split(y, period.y), az = split(z, period.z),
             aw = split(w, period.w);
  Cell3 lo, hi;
  corners3(p, shifted(p, ax, aw.i0), ay, az, aw.f, 1, lo);
  corners3(p, shifted(p, ax, aw.i1), ay, az, aw.f - 1, 1, hi);
  const Grad3 a = blend3Grad(lo, ax, ay, az), b = blend3Grad(hi, ax, ay, az);
  // Each layer's gradient lacks the w-component of its corner gradients (±1).
  auto wPart = [&](const Cell3& cell) {
    double s[2][2][2];
    for (int zz = 0; zz < 2; ++zz)
      for (int yy = 0; yy < 2; ++yy)
        for (int xx = 0; xx < 2; ++xx) s[zz][yy][xx] = (cell.h[zz][yy][xx] & 16) ? -1.0 : 1.0;
    return blend3(s, fade(ax.f), fade(ay.f), fade(az.f));
  };
  const double t = fade(aw.f), dt = fadeDerivative(aw.f);
  Noise4 r;
  r.value = lerp(t, a.value, b.value);
  r.dx = lerp(t, a.dx, b.dx);
  r.dy = lerp(t, a.dy, b.dy);
  r.dz = lerp(t, a.dz, b.dz);
  r.dw = lerp(t, wPart(lo), wPart(hi)) + dt * (b.value - a.value);
  return r;
}

}  // namespace proc::noise
