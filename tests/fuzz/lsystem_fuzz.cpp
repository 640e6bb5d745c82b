// libFuzzer target for the L-system grammar parser, a short derivation (at
// most 4 steps and 20,000 modules), the turtle and the plant mesh. Anything may throw proc::Error;
// nothing may crash, hang, leak or read out of bounds.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "proc/core/error.hpp"
#include "proc/core/memory.hpp"
#include "proc/lsystem/derivation.hpp"
#include "proc/lsystem/lint.hpp"
#include "proc/lsystem/plant.hpp"
#include "proc/lsystem/turtle.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool limited = [] {
    proc::setMemoryLimit(256u << 20);
    return true;
  }();
  (void)limited;
  try {
    const proc::lsystem::Grammar g =
        proc::lsystem::parseGrammar(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.lsys");
    (void)proc::lsystem::lint(g);
    proc::lsystem::DeriveOptions o;
    o.iterations = std::min(g.iterations, 4);
    o.maxModules = 20000;
    const auto d = proc::lsystem::derive(g, o);
    const auto drawn = proc::lsystem::interpret(g, d.string, 0, nullptr, 20000);
    const auto settings = proc::lsystem::TurtleSettings::from(g);
    const auto turtle = proc::lsystem::interpretTurtle(g, drawn, settings);
    proc::lsystem::PlantMeshOptions mo;
    mo.sides = 3;
    (void)proc::lsystem::plantMesh(turtle, settings, mo);
    (void)proc::lsystem::toString(g, d.string);
  } catch (const proc::Error&) {
  }
  return 0;
}
