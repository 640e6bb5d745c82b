#include <gtest/gtest.h>

#include "../test_util.hpp"
#include "proc/core/error.hpp"
#include "proc/lsystem/derivation.hpp"

namespace proc::lsystem {
namespace {

using test::run;

TEST(LsystemParametric, ConditionsDefinesAndFunctions) {
  const Grammar g = parseGrammar(
      "define: k = 2\n"
      "axiom: A(5)\n"
      "A(x) : x > 0 -> A(x - 1)B(max(x, k) ^ 2)\n"
      "A(x) : x <= 0 -> C(-2^2, atan2(1, 1), floor(-0.5))\n",
      "p.lsys");
  EXPECT_EQ(toString(g, run(g, 2).string), "A(3)B(16)B(25)");
  EXPECT_EQ(toString(g, run(g, 6).string), "C(-4,45,-1)B(4)B(4)B(9)B(16)B(25)");
}

TEST(LsystemRandom, RandDrawsAreDeterministicPerSeed) {
  const Grammar g = parseGrammar("axiom: A(0)A(0)A(0)\nA(x) -> A(rand(10, 20))B(nrand())\n", "r.lsys");
  const std::string a = toString(g, run(g, 1, 5).string), b = toString(g, run(g, 1, 5).string);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, toString(g, run(g, 1, 6).string));
  const Derivation d = run(g, 1, 5);
  for (std::size_t i = 0; i < d.string.size(); i += 2) {
    const double v = d.string.paramsOf(i)[0];
    EXPECT_GE(v, 10);
    EXPECT_LT(v, 20);
  }
}

TEST(LsystemExtremes, NonFiniteExpressionsNameRuleAndModule) {
  const Grammar g = parseGrammar("axiom: A(1)\nA(x) -> A(x * 1e300)\n", "inf.lsys");
  try {
    run(g, 3);
    FAIL();
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("inf.lsys:2:", 0), 0u) << what;
    EXPECT_NE(what.find("expression gives inf"), std::string::npos) << what;
    EXPECT_NE(what.find("rule 'A(x) -> A(x * 1e300)'"), std::string::npos) << what;
    EXPECT_NE(what.find("step 2, module 0 'A(1e+300)'"), std::string::npos) << what;
  }
  const Grammar z = parseGrammar("axiom: A(2)\nA(x) -> A(1 / (x - 1))\n", "zero.lsys");
  try {
    run(z, 3);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("zero.lsys:2:13: division by zero", 0), 0u) << e.what();
  }
  const Grammar nan = parseGrammar("axiom: A(-1)\nA(x) -> A(sqrt(x))\n", "nan.lsys");
  EXPECT_THROW(run(nan, 1), Error);
}

}  // namespace
}  // namespace proc::lsystem
