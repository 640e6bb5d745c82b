// L-system derivation throughput, one thread: output modules per second of
// wall time for the whole derivation (the grammar is parsed once, outside).
//   plain       ABOP Fig. 1.24a at n = 8 (976,561 modules)
//   parametric  A(s) : s >= 0 -> F(s)[+A(s/R)][-A(s/R)], F(s) -> F(s*R), n = 16
//   context     ABOP Fig. 1.31a (Hogeweg, context-sensitive) at n = 30
//
//   build/release/bench/bench_lsystem --benchmark_repetitions=7 --benchmark_report_aggregates_only=true
// bench/compare_lindenmayer.sh runs the same cases with the npm package
// `lindenmayer` and prints the ratios.
#include <benchmark/benchmark.h>

#include <tbb/task_arena.h>

#include "proc/lsystem/derivation.hpp"

#ifndef PROC_GRAMMARS_DIR
#error "PROC_GRAMMARS_DIR must name the grammars folder"
#endif

namespace {

using namespace proc::lsystem;

const char* kParametric =
    "define: R = 1.456\n"
    "axiom: A(1)\n"
    "iterations: 16\n"
    "A(s) : s >= 0 -> F(s)[+A(s/R)][-A(s/R)]\n"
    "F(s) -> F(s*R)\n";

void run(benchmark::State& state, const Grammar& g, int n) {
  tbb::task_arena arena(1);
  DeriveOptions o;
  o.iterations = n;
  std::size_t modules = 0;
  for (auto _ : state) {
    arena.execute([&] { modules = derive(g, o).string.size(); });
    benchmark::DoNotOptimize(modules);
  }
  state.counters["modules"] = double(modules);
  state.counters["modules_per_second"] =
      benchmark::Counter(double(modules), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Plain(benchmark::State& state) {
  static const Grammar g = loadGrammar(std::string(PROC_GRAMMARS_DIR) + "/abop-1.24a.lsys");
  run(state, g, 8);
}
void BM_Parametric(benchmark::State& state) {
  static const Grammar g = parseGrammar(kParametric, "parametric.lsys");
  run(state, g, 16);
}
void BM_Context(benchmark::State& state) {
  static const Grammar g = loadGrammar(std::string(PROC_GRAMMARS_DIR) + "/abop-1.31a.lsys");
  run(state, g, 30);
}

BENCHMARK(BM_Plain)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Parametric)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Context)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
