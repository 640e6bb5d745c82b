// Improved Perlin noise (Perlin 2002, "Improving Noise") in 2D, 3D and 4D,
// with analytic gradients and periodic (tileable) variants.
//
// Construction (3D is Perlin's reference exactly): the lattice point
// (X, Y, Z) takes the gradient h & 15 of the 12 cube edges (4 repeated),
// h = p[p[p[X] + Y] + Z] with p the 256-entry permutation doubled; the
// corner contributions g · (point − corner) are blended with the quintic
// fade 6t⁵ − 15t⁴ + 10t³ (C² continuous). 2D is the z = 0 slice of 3D,
// evaluated on 4 corners: noise2(x, y) == noise3(x, y, 0) exactly. 4D shifts
// the X lattice by p[W] − p[0] and adds a w component ±1 from bit 4 of the
// hash, so noise4(x, y, z, n) == noise3(x + p[n mod 256] − p[0], y, z) at
// every integer n (in particular noise4(x, y, z, 0) == noise3(x, y, z)).
//
// Coordinates are double all the way to the lattice split: floor(x) and the
// fraction x − floor(x) are exact for every finite double, and the lattice
// index is reduced mod 256 (or mod the period) with fmod, also exact, so the
// noise is defined, finite and continuous for any finite input — 1e9, 1e12,
// beyond 2^63 — with no integer overflow. Non-finite input gives 0.
//
// Value range: noise3 ∈ [−kBound3, kBound3] (see bounds below); it is 0 at
// every lattice point and has period 256 on every axis (or the given period).
#pragma once

#include <cstdint>

#include "proc/noise/permutation.hpp"

namespace proc::noise {

/// Guaranteed bounds of |noise| per dimension, from a measured maximum (a
/// dense search refined by gradient ascent, bench/noise_bounds.cpp) plus a
/// margin: measured maxima 1.000 (2D), 1.0358 (3D, as the literature's ≈1.036)
/// and 1.294 (4D) over 10^7 starts (docs/PERFORMANCE.md, noise bounds).
inline constexpr double kBound2 = 1.01;
inline constexpr double kBound3 = 1.05;
inline constexpr double kBound4 = 1.40;

/// Analytic bound of |∂noise/∂x| (any one axis) of perlin2 and perlin3, per
/// lattice unit. In a cell, n = Σ W_c · c_c with fade-product weights W_c
/// (Σ W_c = 1) and corner terms c_c = g_c · (p − corner), |c_c| ≤ 2 (two
/// unit components of g, each fraction within [−1, 1]); ∂n/∂x =
/// fade′(fx) · Σ_yz ω_yz (c_1yz − c_0yz) + Σ W_c g_cx, so |∂n/∂x| ≤
/// max fade′ · 4 + 1 = 1.875 · 4 + 1. (The measured maximum is far lower,
/// bench/noise_bounds.cpp; this is the guaranteed one.)
inline constexpr double kSlopeBound = 8.5;

/// Integer period per axis for tileable noise; 0 = not periodic (period
/// 256 of the permutation). Periods must be ≥ 1.
struct Period {
  std::int64_t x = 0, y = 0, z = 0, w = 0;
};

struct Noise2 {
  double value;
  double dx, dy;
};
struct Noise3 {
  double value;
  double dx, dy, dz;
};
struct Noise4 {
  double value;
  double dx, dy, dz, dw;
};

double perlin2(const Permutation& p, double x, double y, const Period& period = {});
double perlin3(const Permutation& p, double x, double y, double z, const Period& period = {});
double perlin4(const Permutation& p, double x, double y, double z, double w, const Period& period = {});

/// Value and analytic gradient (∂/∂x, ∂/∂y, …) in one pass.
Noise2 perlin2Grad(const Permutation& p, double x, double y, const Period& period = {});
Noise3 perlin3Grad(const Permutation& p, double x, double y, double z, const Period& period = {});
Noise4 perlin4Grad(const Permutation& p, double x, double y, double z, double w, const Period& period = {});

/// The quintic fade and its derivative.
constexpr double fade(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }
constexpr double fadeDerivative(double t) { return 30.0 * t * t * (t * (t - 2.0) + 1.0); }

}  // namespace proc::noise
