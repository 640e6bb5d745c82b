// Fractal dimensions against their exact values (a study, not a test):
//   1. box counting on the exact geometry of the drawn fractals
//      (checkDimension) by level: estimate, 95 % interval, error against the
//      similarity dimension, fit range, time (median of --repeat runs);
//   2. the same with the minimum over grid shifts and a plain log-log slope,
//      and the old point-sample estimator, to show where the drift came from;
//   3. DLA's mass–radius dimension by particle count over --seeds clusters:
//      each estimate and interval against the accepted 1.71, and how many
//      intervals contain it.
//   build/release/bench/dimension_study [repeat] [seeds] [extra levels] [sizes per period]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "proc/fractal/drawing.hpp"
#include "proc/fractal/geometric.hpp"
#include "proc/fractal/stochastic.hpp"

using namespace proc;
using namespace proc::fractal;

namespace {

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2;
}

void drawn(const char* kind, int lo, int hi, int repeat, const DimensionOptions& o) {
  for (int level = lo; level <= hi; ++level) {
    const Drawing d = *drawGeometric(kind, level);
    std::vector<double> t;
    std::optional<DimensionCheck> c;
    for (int r = 0; r < repeat; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      c = checkDimension(kind, level, d, o);
      t.push_back(seconds(t0));
    }
    if (!c) {
      std::printf("| %s | %d | (no whole period fits) | | | | |\n", kind, level);
      continue;
    }
    const double err = c->boxCounting - c->similarity;
    std::printf("| %s | %d | %.4f ± %.4f | %+.4f | %s | %+.4f | %s | %.3g … %.3g (%d) | %d … %d | %.3f s |\n",
                kind, level, c->boxCounting, c->confidence, err,
                std::abs(err) <= c->confidence ? "yes" : "**no**", c->logLogSlope - c->similarity,
                c->model.c_str(), c->boxMin, c->boxMax, c->scales, c->shiftsMin, c->shiftsMax, median(t));
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int repeat = argc > 1 ? std::atoi(argv[1]) : 5;
  const int seeds = argc > 2 ? std::atoi(argv[2]) : 10;
  const char* header =
      "| kind | level | estimate ± 95 %% | error | within | log-log slope error | model | boxes (sizes) | "
      "shifts | "
      "time (median of %d) |\n"
      "|---|---:|---:|---:|:---:|---:|---|---:|---:|---:|\n";
  std::printf(
      "## Box counting on the exact geometry (defaults: margin 3, largest 1/4, 8 sizes a period, mean of up "
      "to 64 shifts)\n\n");
  std::printf(header, repeat);
  DimensionOptions def;
  if (argc > 4) def.sizesPerPeriod = std::atoi(argv[4]);
  const int top = argc > 3 ? std::atoi(argv[3]) : 0;  // extra levels beyond the quick ones
  drawn("koch", 4, 9 + top, repeat, def);
  drawn("snowflake", 4, 7 + top, repeat, def);
  drawn("carpet", 4, 5 + top, repeat, def);
  drawn("sierpinski", 6, 10 + top, repeat, def);
  drawn("cantor", 5, 7 + top, repeat, def);
  drawn("dragon", 10, 16 + top, repeat, def);
  drawn("levy", 10, 16 + top, repeat, def);
  std::printf("\n## The minimum over shifts instead of the mean (plain log-log slope)\n\n");
  std::printf(header, repeat);
  DimensionOptions least = def;
  least.reduce = GridOffsets::kMinimum;
  drawn("koch", 5, 9, repeat, least);
  drawn("carpet", 4, 6, repeat, least);
  std::printf(
      "\n## The old estimator: sample points, boxes extent/b^k, k = level − 3 … level, aligned grid\n\n");
  std::printf("| kind | level | estimate | error |\n|---|---:|---:|---:|\n");
  for (int level = 5; level <= 9; ++level) {
    const Drawing d = *drawGeometric("koch", level);
    const double e = boxCountingDimension(d.points, 3, level - 3, level).dimension;
    std::printf("| koch | %d | %.4f | %+.4f |\n", level, e, e - std::log(4.0) / std::log(3.0));
  }
  for (int level = 4; level <= 6; ++level) {
    const Drawing d = *drawGeometric("carpet", level);
    const double e = boxCountingDimension(d.points, 3, level - 3, level).dimension;
    std::printf("| carpet | %d | %.4f | %+.4f |\n", level, e, e - std::log(8.0) / std::log(3.0));
  }
  std::printf("\n## DLA mass–radius (accepted 1.71), %d seeds per row\n\n", seeds);
  std::printf(
      "| particles | grid | mean estimate | spread (sd) | median interval | intervals containing 1.71 | "
      "time per cluster (median) |\n|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const std::int64_t n : {2000, 5000, 10000, 20000}) {
    const std::int64_t side = std::int64_t(2.5 * std::pow(double(n), 1 / 1.71)) + 64;
    std::vector<double> d, w, t;
    int hit = 0;
    for (int s = 1; s <= seeds; ++s) {
      const auto t0 = std::chrono::steady_clock::now();
      const Grid<std::uint8_t> g = diffusionLimitedAggregation(n, side, std::uint64_t(s));
      const BoxCount m = *dlaDimension(g);
      t.push_back(seconds(t0));
      d.push_back(m.dimension), w.push_back(m.confidence);
      hit += std::abs(m.dimension - 1.71) <= m.confidence;
    }
    double mean = 0, sd = 0;
    for (double x : d) mean += x;
    mean /= double(d.size());
    for (double x : d) sd += (x - mean) * (x - mean);
    sd = std::sqrt(sd / double(d.size() - 1));
    std::printf("| %lld | %lld | %.4f | %.4f | ± %.4f | %d / %d | %.2f s |\n", (long long)n, (long long)side,
                mean, sd, median(w), hit, seeds, median(t));
  }
  return 0;
}
