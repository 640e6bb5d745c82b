// Slow cases: Fig. 1.24a at n = 11 (122,070,311 modules) within the default limits.
#include <gtest/gtest.h>

#include "proc/lsystem/derivation.hpp"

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

}  // namespace
}  // namespace proc::lsystem
