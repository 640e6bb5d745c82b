// Measures the largest |noise| of perlin2/3/4 (reference permutation and a
// few seeds): a random search over the 256-periodic domain, then gradient
// ascent on |n| from the best starts. The documented kBound2/3/4 constants
// (perlin.hpp) are these maxima rounded up with a margin.
//
//   build/release/bench/noise_bounds [samples]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "proc/core/rng.hpp"
#include "proc/noise/perlin.hpp"

using namespace proc;
using namespace proc::noise;

template <int D>
double eval(const Permutation& p, const double* x, double* g) {
  if constexpr (D == 2) {
    const Noise2 n = perlin2Grad(p, x[0], x[1]);
    g[0] = n.dx, g[1] = n.dy;
    return n.value;
  } else if constexpr (D == 3) {
    const Noise3 n = perlin3Grad(p, x[0], x[1], x[2]);
    g[0] = n.dx, g[1] = n.dy, g[2] = n.dz;
    return n.value;
  } else {
    const Noise4 n = perlin4Grad(p, x[0], x[1], x[2], x[3]);
    g[0] = n.dx, g[1] = n.dy, g[2] = n.dz, g[3] = n.dw;
    return n.value;
  }
}

template <int D>
double search(const Permutation& p, std::uint64_t seed, long samples) {
  struct Start {
    double v;
    double x[4];
  };
  std::vector<Start> best;
  for (long k = 0; k < samples; ++k) {
    Start s{};
    for (int i = 0; i < D; ++i) s.x[i] = rng::uniform(seed, k, i, 7) * 256;
    double g[4];
    s.v = std::fabs(eval<D>(p, s.x, g));
    if (best.size() < 200 || s.v > best.back().v) {
      best.push_back(s);
      std::sort(best.begin(), best.end(), [](const Start& a, const Start& b) { return a.v > b.v; });
      if (best.size() > 200) best.pop_back();
    }
  }
  double top = 0;
  for (Start s : best) {
    double step = 0.01;
    double g[4];
    double v = eval<D>(p, s.x, g);
    const double sign = v < 0 ? -1 : 1;
    for (int it = 0; it < 2000 && step > 1e-12; ++it) {
      double y[4];
      for (int i = 0; i < D; ++i) y[i] = s.x[i] + sign * step * g[i];
      double gy[4];
      const double vy = eval<D>(p, y, gy);
      if (sign * vy > sign * v) {
        std::copy(y, y + D, s.x);
        std::copy(gy, gy + D, g);
        v = vy;
        step *= 1.2;
      } else {
        step *= 0.5;
      }
    }
    top = std::max(top, std::fabs(v));
  }
  return top;
}

int main(int argc, char** argv) {
  const long samples = argc > 1 ? std::atol(argv[1]) : 4000000;
  std::printf("| permutation | max |perlin2| | max |perlin3| | max |perlin4| |\n|---|---:|---:|---:|\n");
  double m2 = 0, m3 = 0, m4 = 0;
  for (int s = -1; s < 3; ++s) {
    const Permutation p = s < 0 ? Permutation::reference() : Permutation(std::uint64_t(s));
    const double a = search<2>(p, 11, samples), b = search<3>(p, 12, samples), c = search<4>(p, 13, samples);
    m2 = std::max(m2, a), m3 = std::max(m3, b), m4 = std::max(m4, c);
    std::printf("| %s | %.6f | %.6f | %.6f |\n", s < 0 ? "reference" : ("seed " + std::to_string(s)).c_str(),
                a, b, c);
  }
  std::printf("| documented bound | %.2f | %.2f | %.2f |\n", kBound2, kBound3, kBound4);
  return m2 <= kBound2 && m3 <= kBound3 && m4 <= kBound4 ? 0 : 1;
}
