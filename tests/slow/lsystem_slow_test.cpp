// Slow cases: Fig. 1.24a at n = 11 (122,070,311 modules) within the default
// limits; a million-segment tree meshed within a 2 GiB memory limit.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "proc/core/memory.hpp"
#include "proc/lsystem/derivation.hpp"
#include "proc/lsystem/plant.hpp"
#include "proc/lsystem/turtle.hpp"
#include "proc/mesh/branch_mesh.hpp"

namespace proc::lsystem {
namespace {

TEST(SlowLsystem, Abop124aAtElevenIterations) {
  const Grammar g = loadGrammar(std::string(PROC_GRAMMARS) + "/abop-1.24a.lsys");
  DeriveOptions o;
  o.iterations = 11;
  const Derivation d = derive(g, o);
  EXPECT_EQ(d.string.size(), 122070311u);
  EXPECT_EQ(parikh(d.string, g.symbols.size())[*g.find("F")], 48828125u);  // 5^11
}

TEST(SlowLsystem, AMillionSegmentsMeshedWithinTheMemoryLimit) {
  const Grammar g = parseGrammar("axiom: !(0.05)A\nangle: 30\nA -> F(0.9)[+A][-A]\n", "million.lsys");
  DeriveOptions o;
  o.iterations = 20;
  const TurtleResult t = interpretTurtle(g, derive(g, o).string, TurtleSettings::from(g));
  ASSERT_EQ(t.segments, (1 << 20) - 1);
  const std::uint64_t saved = memoryLimit();
  setMemoryLimit(std::uint64_t(2) << 30);
  Stats stats;
  PlantMeshOptions options;
  options.sides = 8;
  const PlantMesh p = plantMesh(t, TurtleSettings::from(g), options, &stats);
  setMemoryLimit(saved);
  EXPECT_EQ(p.mesh.triangleCount(), std::size_t(16) * ((1 << 20) - 1));
  EXPECT_EQ(stats.count("tubes"), 1 << 19);  // one per tip
  EXPECT_NO_THROW(mesh::validateMesh(p.mesh));
  std::size_t degenerate = 0;
  for (std::size_t i = 0; i < p.mesh.triangleCount(); ++i) {
    const vec3 a = p.mesh.positions[p.mesh.indices[3 * i]], b = p.mesh.positions[p.mesh.indices[3 * i + 1]],
               c = p.mesh.positions[p.mesh.indices[3 * i + 2]];
    degenerate += !(glm::length(glm::cross(b - a, c - a)) > 0);
  }
  EXPECT_EQ(degenerate, 0u);
}

}  // namespace
}  // namespace proc::lsystem
