// Diamond-square throughput beside a plain memory pass over the same grid.
//
//   build/release/bench/bench_terrain --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true      (one line)
//
// Both write every sample of an already touched W×W float grid with the same
// number of TBB threads; the counter ns_per_sample is wall time / samples.
// The ratio of the two medians is what docs/PERFORMANCE.md records.
#include <benchmark/benchmark.h>

#include <algorithm>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "proc/terrain/diamond_square.hpp"

namespace {

using proc::Grid;

void setCounters(benchmark::State& state, std::int64_t samples) {
  state.counters["ns_per_sample"] = benchmark::Counter(
      double(samples) * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void terrain(benchmark::State& state, proc::terrain::Method method) {
  const std::int64_t size = state.range(0);
  tbb::task_arena arena(int(state.range(1)));
  proc::terrain::TerrainParams p;
  p.method = method;
  p.latticeLog2 = proc::terrain::coveringLatticeLog2(size, false);
  p.seed = 7;
  Grid<float> out(size, size, 0.0f, 1.0);  // touched once, reused
  proc::terrain::Workspace workspace;      // level buffers, reused likewise
  for (auto _ : state) {
    arena.execute([&] { proc::terrain::generateInto(p, {0, 0, size, size}, out.view(), &workspace); });
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  setCounters(state, size * size);
}

void BM_DiamondSquare(benchmark::State& state) { terrain(state, proc::terrain::Method::kDiamondSquare); }
void BM_SquareSquare(benchmark::State& state) { terrain(state, proc::terrain::Method::kSquareSquare); }

void BM_MemoryPass(benchmark::State& state) {
  const std::int64_t size = state.range(0);
  tbb::task_arena arena(int(state.range(1)));
  Grid<float> out(size, size, 0.0f, 1.0);
  float value = 0.0f;
  for (auto _ : state) {
    value += 1.0f;
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, size, 32), [&](const auto& r) {
        std::fill(out.row(r.begin()), out.row(r.begin()) + (r.end() - r.begin()) * size, value);
      });
    });
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  setCounters(state, size * size);
}

void sizes(benchmark::internal::Benchmark* b) {
  for (std::int64_t size : {1025, 4097, 8193})
    for (std::int64_t threads : {1, 2}) b->Args({size, threads});
  b->ArgNames({"size", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();
}

BENCHMARK(BM_MemoryPass)->Apply(sizes);
BENCHMARK(BM_DiamondSquare)->Apply(sizes);
BENCHMARK(BM_SquareSquare)->Apply(sizes);

}  // namespace

BENCHMARK_MAIN();
