// Noise throughput: a 2048² slice (z = 0.5) of 3D noise, one octave and fBm
// with 8 octaves, at a smooth frequency (0.01 per sample) and a busy one
// (1.37 per sample, offset half a sample so samples avoid lattice points).
// Ours — the scalar double path (Fractal::value, the reference) and the SIMD
// path (noise::fill) — beside stb_perlin (Perlin 2002 in float) and
// libnoise's Perlin module, in the same binary.
//
// BM_PathAtOrigin: the error-vs-time study of the path choice — `proc noise`'s
// default fBm (8 octaves, frequency 4, 1024², extent 1, pixel centres) at
// origins 0 … 1e15 on the SIMD path (forced, whatever the magnitude) and on
// the double path, one thread; the counter max_deviation is the exact maximum
// |value − double path| over every sample (FillOptions::exactDeviation),
// bound the analytic bound the run reports.
//
//   build/release/bench/bench_noise --benchmark_filter=PathAtOrigin --benchmark_repetitions=7
//     --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true  (one line)
//
//   build/release/bench/bench_noise --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include <libnoise/noise.h>
#include <tbb/task_arena.h>

#define STB_PERLIN_IMPLEMENTATION
#include <stb/stb_perlin.h>

#include "proc/core/simd.hpp"
#include "proc/noise/grid_fill.hpp"

namespace {

constexpr std::int64_t kSize = 2048;
constexpr double kZ = 0.5;

double frequencyOf(benchmark::State& s) { return s.range(0) == 0 ? 0.01 : 1.37; }
int octavesOf(benchmark::State& s) { return int(s.range(1)); }

void counters(benchmark::State& state) {
  state.counters["ns_per_sample"] =
      benchmark::Counter(double(kSize * kSize) * 1e-9,
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

proc::noise::Fractal fractal(int octaves) {
  proc::noise::FractalParams p;
  p.type = octaves == 1 ? proc::noise::FractalType::kPerlin : proc::noise::FractalType::kFbm;
  p.octaves = octaves;
  p.frequency = 1.0;
  p.dimensions = 3;
  return proc::noise::Fractal(p);
}

// Sample (i, j) at ((i + ½)·f, (j + ½)·f, z).
proc::noise::Sampling sampling(double f) { return {0.5 * f, 0.5 * f, f, f, kZ, 0}; }

// The scalar double path as `--simd scalar` runs it: noise::fill, one thread.
void BM_OursScalarDouble(benchmark::State& state) {
  const double f = frequencyOf(state);
  const auto fr = fractal(octavesOf(state));
  proc::Grid<float> out(kSize, kSize, 0.0f, 1.0);
  tbb::task_arena arena(1);
  proc::setSimdMode(proc::SimdMode::kScalar);
  for (auto _ : state) {
    arena.execute([&] { proc::noise::fill(fr, sampling(f), out.view()); });
    benchmark::DoNotOptimize(out.data());
  }
  proc::setSimdMode(proc::SimdMode::kAuto);
  counters(state);
}

void BM_OursSimd(benchmark::State& state) {
  const double f = frequencyOf(state);
  const auto fr = fractal(octavesOf(state));
  proc::Grid<float> out(kSize, kSize, 0.0f, 1.0);
  tbb::task_arena arena(int(state.range(2)));
  for (auto _ : state) {
    arena.execute([&] { proc::noise::fill(fr, sampling(f), out.view()); });
    benchmark::DoNotOptimize(out.data());
  }
  counters(state);
}

void BM_StbPerlin(benchmark::State& state) {
  const float f = float(frequencyOf(state));
  const int octaves = octavesOf(state);
  std::vector<float> out(std::size_t(kSize * kSize));
  for (auto _ : state) {
    for (std::int64_t j = 0; j < kSize; ++j) {
      const float y = (float(j) + 0.5f) * f;
      for (std::int64_t i = 0; i < kSize; ++i) {
        const float x = (float(i) + 0.5f) * f;
        out[std::size_t(j * kSize + i)] = octaves == 1
                                              ? stb_perlin_noise3(x, y, float(kZ), 0, 0, 0)
                                              : stb_perlin_fbm_noise3(x, y, float(kZ), 2.0f, 0.5f, octaves);
      }
    }
    benchmark::DoNotOptimize(out.data());
  }
  counters(state);
}

void BM_Libnoise(benchmark::State& state) {
  const double f = frequencyOf(state);
  noise::module::Perlin perlin;
  perlin.SetOctaveCount(octavesOf(state));
  perlin.SetFrequency(1.0);
  perlin.SetLacunarity(2.0);
  perlin.SetPersistence(0.5);
  std::vector<float> out(std::size_t(kSize * kSize));
  for (auto _ : state) {
    for (std::int64_t j = 0; j < kSize; ++j) {
      const double y = (double(j) + 0.5) * f;
      for (std::int64_t i = 0; i < kSize; ++i)
        out[std::size_t(j * kSize + i)] = float(perlin.GetValue((double(i) + 0.5) * f, y, kZ));
    }
    benchmark::DoNotOptimize(out.data());
  }
  counters(state);
}

// range(0): origin exponent (−1 = origin 0); range(1): 0 SIMD path, 1 double path.
void BM_PathAtOrigin(benchmark::State& state) {
  constexpr std::int64_t kWidth = 1024;
  const double origin = state.range(0) < 0 ? 0.0 : std::pow(10.0, double(state.range(0)));
  const bool doublePath = state.range(1) == 1;
  proc::noise::FractalParams p;
  p.octaves = 8;
  p.frequency = 4;
  const proc::noise::Fractal fr(p);
  const double step = 1.0 / double(kWidth);
  const proc::noise::Sampling s{origin + 0.5 * step, origin + 0.5 * step, step, step, 0, 0};
  proc::Grid<float> out(kWidth, kWidth, 0.0f, step);
  proc::noise::FillOptions options;
  options.forceSimd = !doublePath;
  tbb::task_arena arena(1);
  if (doublePath) proc::setSimdMode(proc::SimdMode::kScalar);
  proc::Stats stats;
  proc::noise::FillOptions measure = options;
  measure.exactDeviation = true;
  arena.execute([&] { proc::noise::fill(fr, s, out.view(), &stats, nullptr, measure); });
  for (auto _ : state) {
    arena.execute([&] { proc::noise::fill(fr, s, out.view(), nullptr, nullptr, options); });
    benchmark::DoNotOptimize(out.data());
  }
  proc::setSimdMode(proc::SimdMode::kAuto);
  state.counters["max_deviation"] = stats.metric("simd_max_deviation");
  state.counters["bound"] = stats.metric("simd_deviation_bound");
  state.counters["simd_samples"] = double(stats.count("simd_samples"));
}
void originCases(benchmark::internal::Benchmark* b) {
  for (int e : {-1, 6, 8, 10, 12, 14, 15})
    for (int path : {0, 1}) b->Args({e, path});
  b->ArgNames({"origin_exp", "double"})->Unit(benchmark::kMillisecond)->UseRealTime();
}

// The limit's check: one octave of perlin3 at frequency 1, 512 × 64 samples
// 1e-3 apart (not a power of two: the double path's coordinates round),
// origin 2^e, on the forced SIMD path; max_deviation against the double path
// over every sample. Below 2^26 cells it stays at the float floor; above,
// it grows with the magnitude.
void BM_SimdDeviationAtMagnitude(benchmark::State& state) {
  proc::noise::FractalParams p;
  p.type = proc::noise::FractalType::kPerlin;
  p.octaves = 1;
  const proc::noise::Fractal fr(p);
  const double origin = std::ldexp(1.0, int(state.range(0))) / 2;  // |x0| + |x| ≈ 2^e
  const proc::noise::Sampling s{origin + 0.37e-3, 0.25, 1e-3, 1e-3, 0.5, 0};
  proc::Grid<float> out(512, 64, 0.0f, 1e-3);
  proc::noise::FillOptions options;
  options.forceSimd = true;
  options.exactDeviation = true;
  proc::Stats stats;
  for (auto _ : state) proc::noise::fill(fr, s, out.view(), &stats, nullptr, options);
  state.counters["max_deviation"] = stats.metric("simd_max_deviation");
  state.counters["bound"] = stats.metric("simd_deviation_bound");
}

void cases(benchmark::internal::Benchmark* b) {
  for (int freq : {0, 1})
    for (int octaves : {1, 8}) b->Args({freq, octaves});
  b->ArgNames({"busy", "octaves"})->Unit(benchmark::kMillisecond)->UseRealTime();
}
void simdCases(benchmark::internal::Benchmark* b) {
  for (int freq : {0, 1})
    for (int octaves : {1, 8})
      for (int threads : {1, 2}) b->Args({freq, octaves, threads});
  b->ArgNames({"busy", "octaves", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();
}

BENCHMARK(BM_OursScalarDouble)->Apply(cases);
BENCHMARK(BM_OursSimd)->Apply(simdCases);
BENCHMARK(BM_StbPerlin)->Apply(cases);
BENCHMARK(BM_Libnoise)->Apply(cases);
BENCHMARK(BM_PathAtOrigin)->Apply(originCases);
BENCHMARK(BM_SimdDeviationAtMagnitude)->DenseRange(20, 40, 2)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
