// The weight a band-limited fractal sum gives an octave (noise::octaveWeight):
// measured here as the best linear estimate of a box-filtered octave from
// the octave's value at the box's centre, ρ(x) = E[n(p)·box_x n(p)] / E[n²]
// for a box x lattice cells wide, 3D improved Perlin noise, 4000 random
// centres × 16² box samples each. Prints x, ρ(x) and the fit
// exp(−(x/0.79)²)... as docs/PERFORMANCE.md quotes it.
//
//   build/release/bench/noise_filter_study
#include <cmath>
#include <cstdio>

#include "proc/core/rng.hpp"
#include "proc/noise/fractal_sum.hpp"

int main() {
  using namespace proc;
  noise::FractalParams p;
  p.type = noise::FractalType::kPerlin;
  const noise::Fractal f(p);
  constexpr int kCentres = 4000, kBox = 16;
  // E|n| for the turbulence term's deviation.
  double meanAbs = 0;
  for (int i = 0; i < 100000; ++i)
    meanAbs += std::fabs(f.value(1000 * rng::uniform(8, i, 0, 0), 1000 * rng::uniform(8, i, 1, 0),
                                 1000 * rng::uniform(8, i, 2, 0)));
  meanAbs /= 100000;
  std::printf("x\trho\trho_abs\tweight\tweight_abs\n");
  for (double x = 0.0; x <= 3.0001; x += 0.1) {
    double cross = 0, self = 0, crossAbs = 0, selfAbs = 0;
    for (int i = 0; i < kCentres; ++i) {
      const double cx = 1000 * rng::uniform(9, i, 0, 0), cy = 1000 * rng::uniform(9, i, 1, 0),
                   cz = 1000 * rng::uniform(9, i, 2, 0);
      const double n = f.value(cx, cy, cz), na = std::fabs(n) - meanAbs;
      double box = 0, boxAbs = 0;
      for (int a = 0; a < kBox; ++a)
        for (int b = 0; b < kBox; ++b) {
          const double v = f.value(cx + x * ((a + 0.5) / kBox - 0.5), cy + x * ((b + 0.5) / kBox - 0.5), cz);
          box += v, boxAbs += std::fabs(v) - meanAbs;
        }
      box /= kBox * kBox, boxAbs /= kBox * kBox;
      cross += n * box, self += n * n;
      crossAbs += na * boxAbs, selfAbs += na * na;
    }
    std::printf("%.2f\t%.4f\t%.4f\t%.4f\t%.4f\n", x, cross / self, crossAbs / selfAbs,
                noise::octaveWeight(1.0, x, false), noise::octaveWeight(1.0, x, true));
  }
}
