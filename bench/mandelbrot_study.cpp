// Two studies (not tests), one run each:
//   1. the area of the Mandelbrot set by pixel counting (pixels whose centre
//      is inside, times the pixel area) as resolution and the iteration cap
//      grow, against the best published estimate 1.50659;
//   2. the iteration cap against misclassified pixels (counted inside at cap
//      N but outside at a 100× higher cap) against time.
//   3. solid guessing (Mariani–Silver) against the exact render: pixels that
//      differ, pixels guessed, time, on the full view and two deeper ones.
//   build/release/bench/mandelbrot_study
#include <chrono>
#include <cstdio>

#include "proc/fractal/escape_time.hpp"

using namespace proc::fractal;

namespace {
struct Run {
  std::int64_t inside = 0;
  double seconds = 0;
  EscapeImage image;
};
Run count(std::int64_t side, int iterations) {
  View v;
  v.cx = -0.75, v.cy = 0.0, v.radius = 1.5, v.width = side, v.height = side;  // [−2.25, 0.75] × [−1.5, 1.5]
  EscapeParams p;
  p.maxIterations = iterations;
  p.smooth = false;
  const auto t0 = std::chrono::steady_clock::now();
  Run r;
  r.image = renderEscape(v, p);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (std::int64_t i = 0; i < r.image.count.size(); ++i) r.inside += r.image.count.data()[i] < 0;
  return r;
}
}  // namespace

int main() {
  std::printf(
      "## Area by pixel counting (reference 1.50659)\n\n| pixels | iterations | area | error | time (s) "
      "|\n|---:|---:|---:|---:|---:|\n");
  for (std::int64_t side : {512, 1024, 2048, 4096})
    for (int it : {1000, 10000, 100000}) {
      if (side == 4096 && it == 100000) continue;
      const Run r = count(side, it);
      const double area = double(r.inside) * 9.0 / double(side * side);
      std::printf("| %lld² | %d | %.5f | %+.5f | %.2f |\n", (long long)side, it, area, area - 1.50659,
                  r.seconds);
    }
  std::printf(
      "\n## Iteration cap against misclassified pixels (1024², against a cap of 1,000,000)\n\n"
      "| cap | misclassified (inside at the cap, outside later) | share of pixels | time (s) "
      "|\n|---:|---:|---:|---:|\n");
  const Run truth = count(1024, 1000000);
  for (int it : {100, 300, 1000, 3000, 10000, 100000}) {
    const Run r = count(1024, it);
    std::int64_t wrong = 0;
    for (std::int64_t i = 0; i < r.image.count.size(); ++i)
      wrong += (r.image.count.data()[i] < 0) != (truth.image.count.data()[i] < 0);
    std::printf("| %d | %lld | %.4f%% | %.3f |\n", it, (long long)wrong,
                100.0 * double(wrong) / double(1024 * 1024), r.seconds);
  }
  std::printf("| 1000000 | (reference) | | %.3f |\n", truth.seconds);

  std::printf(
      "\n## Solid guessing against the exact render (1920x1080, 1000 iterations)\n\n"
      "| view | exact (SIMD) s | guessing s | guessed | pixels that differ |\n|---|---:|---:|---:|---:|\n");
  struct Case {
    const char* name;
    double cx, cy, r;
  };
  for (const Case& c : {Case{"full set", -0.5, 0, 1.25}, Case{"seahorse valley", -0.7436, 0.1318, 0.01},
                        Case{"mini-brot at -1.7687", -1.76877, 0.0, 0.002}}) {
    View v;
    v.cx = c.cx, v.cy = c.cy, v.radius = c.r, v.width = 1920, v.height = 1080;
    EscapeParams p;
    p.maxIterations = 1000;
    p.smooth = false;
    auto t0 = std::chrono::steady_clock::now();
    const EscapeImage exact = renderEscape(v, p);
    const double te = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    p.guess = true;
    t0 = std::chrono::steady_clock::now();
    const EscapeImage g = renderEscape(v, p);
    const double tg = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::int64_t differ = 0;
    for (std::int64_t i = 0; i < g.count.size(); ++i) differ += g.count.data()[i] != exact.count.data()[i];
    std::printf("| %s | %.3f | %.3f | %lld (%.1f%%) | %lld (%.3f%%) |\n", c.name, te, tg,
                (long long)g.guessed, 100.0 * double(g.guessed) / (1920.0 * 1080), (long long)differ,
                100.0 * double(differ) / (1920.0 * 1080));
  }
  return 0;
}
