// Error against run time for terrain decimation: one 1025² diamond-square
// terrain (H = 0.8, amplitude 100 m, 1 m cells, seed 7) decimated to a range
// of vertical tolerances. For each: triangles kept, the max and RMS vertical
// error measured independently over all 1,050,625 grid points, and the time.
//
//   build/release/bench/decimation_study [size]
//
// Prints a Markdown table (for docs/PERFORMANCE.md).
#include <cstdio>
#include <cstdlib>

#include "proc/core/stats.hpp"
#include "proc/mesh/decimate.hpp"
#include "proc/mesh/heightfield_mesh.hpp"
#include "proc/terrain/diamond_square.hpp"

int main(int argc, char** argv) {
  const std::int64_t size = argc > 1 ? std::atoll(argv[1]) : 1025;
  proc::terrain::TerrainParams p;
  p.latticeLog2 = proc::terrain::coveringLatticeLog2(size, false);
  p.seed = 7;
  const proc::Grid<float> h = proc::terrain::generate(p, {0, 0, size, size});
  const proc::mesh::TriMesh full = proc::mesh::heightfieldToMesh(h);
  std::printf("| tolerance (m) | triangles | kept | max error (m) | RMS error (m) | time (s) |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|\n");
  for (double tol : {0.05, 0.1, 0.25, 0.5, 1.0, 2.0, 5.0}) {
    proc::Timer t;
    const proc::mesh::TriMesh d = proc::mesh::decimateHeightfield(full, 1.0, tol);
    const double seconds = t.seconds();
    const proc::mesh::VerticalError e = proc::mesh::measureVerticalError(h, 1.0, d);
    std::printf("| %.2f | %zu | %.1f%% | %.4f | %.4f | %.1f |\n", tol, d.triangleCount(),
                100.0 * double(d.triangleCount()) / double(full.triangleCount()), e.max, e.rms, seconds);
    std::fflush(stdout);
    if (e.uncovered != 0) std::printf("  (uncovered points: %lld)\n", static_cast<long long>(e.uncovered));
  }
}
