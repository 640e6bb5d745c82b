// Turtle interpretation and branch meshing, one thread.
//   Turtle/plain       ABOP Fig. 1.24a at n = 8 (976,561 modules, 390,625 segments)
//   Turtle/parametric  ABOP Fig. 2.6a (Honda) at n = 16 (458,745 modules, 65,535 segments)
//   Turtle/3d          ABOP Fig. 1.25 at n = 7 (bush: rolls, pitches, polygons)
//   BranchMesh/SIDES   the Fig. 2.6a tree at n = 10: meshing time, triangles and
//                      cylinder error (largest distance of the surface from the
//                      ideal cylinder, relative to the radius) per side count
//
//   build/release/bench/bench_turtle --benchmark_repetitions=7 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <tbb/task_arena.h>

#include "proc/lsystem/derivation.hpp"
#include "proc/lsystem/turtle.hpp"
#include "proc/mesh/branch_mesh.hpp"

#ifndef PROC_GRAMMARS_DIR
#error "PROC_GRAMMARS_DIR must name the grammars folder"
#endif

namespace {

using namespace proc;
using namespace proc::lsystem;

struct Case {
  Grammar grammar;
  ModuleString drawn;
};

Case load(const char* name, int n) {
  Case c{loadGrammar(std::string(PROC_GRAMMARS_DIR) + "/" + name + ".lsys"), {}};
  DeriveOptions o;
  o.iterations = n;
  c.drawn = interpret(c.grammar, derive(c.grammar, o).string, c.grammar.seed, nullptr, 2000000000);
  return c;
}

void turtle(benchmark::State& state, const Case& c) {
  const TurtleSettings settings = TurtleSettings::from(c.grammar);
  std::int64_t segments = 0;
  for (auto _ : state) {
    const TurtleResult t = interpretTurtle(c.grammar, c.drawn, settings);
    segments = t.segments;
    benchmark::DoNotOptimize(segments);
  }
  state.counters["modules"] = double(c.drawn.size());
  state.counters["segments"] = double(segments);
  state.counters["modules_per_second"] =
      benchmark::Counter(double(c.drawn.size()), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_TurtlePlain(benchmark::State& state) {
  static const Case c = load("abop-1.24a", 8);
  turtle(state, c);
}
void BM_TurtleParametric(benchmark::State& state) {
  static const Case c = load("abop-2.6a", 16);
  turtle(state, c);
}
void BM_Turtle3d(benchmark::State& state) {
  static const Case c = load("abop-1.25", 7);
  turtle(state, c);
}
BENCHMARK(BM_TurtlePlain)->Name("Turtle/plain")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TurtleParametric)->Name("Turtle/parametric")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Turtle3d)->Name("Turtle/3d")->Unit(benchmark::kMillisecond);

void BM_BranchMesh(benchmark::State& state) {
  static const Case c = load("abop-2.6a", 10);
  static const TurtleResult t = interpretTurtle(c.grammar, c.drawn, TurtleSettings::from(c.grammar));
  const mesh::BranchMeshOptions options{int(state.range(0))};
  tbb::task_arena arena(1);
  std::vector<std::uint32_t> segmentOf;
  mesh::TriMesh m;
  for (auto _ : state) {
    m = mesh::branchMesh(t.skeleton, options, nullptr, &segmentOf);
    benchmark::DoNotOptimize(m.positions.data());
  }
  state.counters["triangles"] = double(m.triangleCount());
  state.counters["cylinder_error"] = mesh::cylinderError(t.skeleton, m, segmentOf);
  state.counters["triangles_per_second"] =
      benchmark::Counter(double(m.triangleCount()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_BranchMesh)
    ->Name("BranchMesh")
    ->Arg(3)
    ->Arg(4)
    ->Arg(6)
    ->Arg(8)
    ->Arg(12)
    ->Arg(16)
    ->Arg(24)
    ->Arg(32)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
