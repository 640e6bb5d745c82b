#include <gtest/gtest.h>

#include "../test_util.hpp"
#include "proc/core/error.hpp"
#include "proc/lsystem/derivation.hpp"
#include "proc/lsystem/expression.hpp"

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

// Hostile nesting: the recursive parser stops at kMaxExpressionNesting with
// an input error at the construct that opens the next level, instead of
// overflowing the stack (10^5 levels crashed with signal 11).
std::string repeat(const std::string& s, int n) {
  std::string out;
  out.reserve(s.size() * std::size_t(n));
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

struct Nesting {
  const char* name;
  std::string open, middle, close;  // open^n middle close^n
  std::size_t levelWidth;           // characters per level (the n-th level opens at (n-1) * width)
  std::size_t firstOffset;          // where level 1 opens, relative to the expression
};

const Nesting kNestings[] = {
    {"parentheses", "(", "1", ")", 1, 0},
    {"unary minus", "-", "1", "", 1, 0},
    {"logical not", "!", "1", "", 1, 0},
    {"unary plus and parentheses", "+(", "1", ")", 2, 0},  // two levels per "+("
    {"power chain", "2^", "2", "", 2, 1},                  // level k opens at the k-th '^'
    {"function calls", "sin(", "1", ")", 4, 0},
};

std::string nestedText(const Nesting& c, int n) { return repeat(c.open, n) + c.middle + repeat(c.close, n); }

TEST(LsystemHostile, DeepNestingIsAnInputErrorAtTheConstruct) {
  const int limit = kMaxExpressionNesting;
  for (const Nesting& c : kNestings) {
    const int perOpen = c.name == std::string("unary plus and parentheses") ? 2 : 1;
    const std::string expr = nestedText(c, 100000 / perOpen);
    // The construct opening level limit + 1; "+(" opens two levels, the
    // (limit+1)-th is the '+' of the (limit/2 + 1)-th pair.
    const std::size_t offset = perOpen == 2 ? std::size_t(limit / 2) * c.levelWidth
                                            : c.firstOffset + std::size_t(limit) * c.levelWidth;
    const std::string message = cat("expression nested deeper than ", limit, " levels");
    // In the axiom (line 1, the expression from column 10) …
    try {
      parseGrammar("axiom: F(" + expr + ")\n", "x.lsys");
      ADD_FAILURE() << c.name;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kInput) << c.name;
      EXPECT_EQ(std::string(e.what()), cat("x.lsys:1:", 10 + offset, ": ", message)) << c.name;
    }
    // … in a successor, a condition and a define.
    const std::pair<std::string, std::string> places[] = {
        {"axiom: F\nF -> F(" + expr + ")\n", "x.lsys:2:"},
        {"axiom: A(1)\nA(x) : " + expr + " -> F\n", "x.lsys:2:"},
        {"define: k = " + expr + "\naxiom: F\n", "x.lsys:1:"},
    };
    const std::size_t starts[] = {8, 8, 13};
    for (std::size_t k = 0; k < 3; ++k) {
      try {
        parseGrammar(places[k].first, "x.lsys");
        ADD_FAILURE() << c.name << " " << k;
      } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::kInput);
        EXPECT_EQ(std::string(e.what()), cat(places[k].second, starts[k] + offset, ": ", message))
            << c.name << " " << k;
      }
    }
  }
}

double compileAndEvaluate(const std::string& text, double x) {
  const std::vector<std::string> names = {"x"};
  const Expression e = compileExpression(text, 0, text.size(), FileLoc{"e", 1, 1}, {&names, nullptr});
  return e.evaluate(&x, RandomSource{});
}

TEST(LsystemHostile, NestingAtTheLimitParsesAndEvaluates) {
  const int n = kMaxExpressionNesting;
  // Constants (folded at compile time) and a parameter (evaluated by the
  // bytecode) against the analytic values.
  EXPECT_EQ(compileAndEvaluate(repeat("(", n) + "1" + repeat(")", n), 0), 1);
  EXPECT_EQ(compileAndEvaluate(repeat("(", n) + "x" + repeat(")", n), 7), 7);
  EXPECT_EQ(compileAndEvaluate(repeat("-", n) + "1", 0), 1);  // n even
  EXPECT_EQ(compileAndEvaluate(repeat("-", n - 1) + "1", 0), -1);
  EXPECT_EQ(compileAndEvaluate(repeat("-", n) + "x", 3), 3);
  EXPECT_EQ(compileAndEvaluate(repeat("!", n) + "x", 5), 1);  // !!5 = 1
  EXPECT_EQ(compileAndEvaluate(repeat("1^", n) + "1", 0), 1);
  EXPECT_EQ(compileAndEvaluate(repeat("abs(", n) + "x" + repeat(")", n), -2.5), 2.5);
  EXPECT_EQ(compileAndEvaluate(repeat("+(", n / 2) + "x" + repeat(")", n / 2), 4), 4);
  // One more level is refused; the position counts from the line start.
  EXPECT_THROW(compileAndEvaluate(repeat("(", n + 1) + "1" + repeat(")", n + 1), 0), Error);
  EXPECT_THROW(compileAndEvaluate(repeat("-", n + 1) + "1", 0), Error);
  // Through the grammar: the axiom's module carries the value.
  const Grammar g = parseGrammar("axiom: F(" + repeat("(", n) + "2" + repeat(")", n) + ")\n", "ok.lsys");
  EXPECT_EQ(toString(g, run(g, 0).string), "F(2)");
  // Long but flat expressions are not nested (and compile in linear time).
  EXPECT_EQ(compileAndEvaluate(repeat("1+", 100000) + "x", 1), 100001);
  EXPECT_EQ(compileAndEvaluate(repeat("x+", 100000) + "1", 0), 1);
}

}  // namespace
}  // namespace proc::lsystem
