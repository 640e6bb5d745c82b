// The full Mandelbrot set at 1920×1080, 1000 iterations, double, every pixel
// computed (no interior checks): the Highway SIMD rows against the plain
// scalar loop, one thread (per core), same binary; then both on 2 threads,
// and solid guessing with interior checks (what `proc fractal --guess` runs).
//   build/release/bench/bench_fractal --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <tbb/task_arena.h>

#include "proc/fractal/escape_time.hpp"

namespace {

using namespace proc::fractal;

View fullView() {
  View v;
  v.cx = -0.5, v.cy = 0.0, v.radius = 1.25, v.width = 1920, v.height = 1080;
  return v;
}

void run(benchmark::State& state, bool simd, int threads, bool checks, bool guess) {
  EscapeParams p;
  p.maxIterations = 1000;
  p.interiorChecks = checks;
  p.guess = guess;
  p.smooth = false;
  tbb::task_arena arena(threads);
  std::int64_t iterations = 0, guessed = 0;
  for (auto _ : state) {
    arena.execute([&] {
      const EscapeImage img = simd ? renderEscape(fullView(), p) : renderEscapeScalar(fullView(), p);
      iterations += img.iterations;
      guessed = img.guessed;
      benchmark::DoNotOptimize(img.count.data());
    });
  }
  state.counters["iterations_per_s"] = benchmark::Counter(double(iterations), benchmark::Counter::kIsRate);
  state.counters["guessed"] = double(guessed);
}

}  // namespace

BENCHMARK_CAPTURE(run, scalar_1thread, false, 1, false, false)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(run, simd_1thread, true, 1, false, false)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(run, scalar_2threads, false, 2, false, false)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(run, simd_2threads, true, 2, false, false)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(run, simd_checks_2threads, true, 2, true, false)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(run, guess_checks_2threads, true, 2, true, true)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
