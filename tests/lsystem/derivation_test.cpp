#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "../test_util.hpp"
#include "proc/core/error.hpp"
#include "proc/core/memory.hpp"
#include "proc/lsystem/derivation.hpp"

namespace proc::lsystem {
namespace {

using test::grammarPath;
using test::run;

std::uint64_t countOf(const Grammar& g, const ModuleString& s, std::initializer_list<const char*> names) {
  const auto counts = parikh(s, g.symbols.size());
  std::uint64_t total = 0;
  for (const char* n : names)
    if (const auto id = g.find(n)) total += counts[*id];
  return total;
}

// Every row of tests/data/lsystem-counts.md (two independent expansions):
// module and F counts at the figure's own n.
TEST(LsystemCounts, MatchTheReferenceTable) {
  int rows = 0;
  for (const test::CountsRow& row : test::lsystemCountsTable()) {
    const std::vector<std::string>& cells = row.cells;
    const std::string& figure = row.figure;
    ASSERT_FALSE(row.grammar.empty()) << figure;
    auto number = [](std::string s) {
      s.erase(std::remove(s.begin(), s.end(), ','), s.end());
      return std::stoull(s);
    };
    const std::uint64_t modules = number(cells[5]), f = number(cells[6]);
    const int n = std::stoi(cells[3]);
    const Grammar g = loadGrammar(grammarPath(row.grammar));
    EXPECT_EQ(g.iterations, n) << figure;
    const Derivation d = run(g);
    EXPECT_EQ(d.string.size(), modules) << figure;
    EXPECT_EQ(countOf(g, d.string, {"F", "Fl", "Fr"}), f) << figure;
    ++rows;
  }
  EXPECT_EQ(rows, 13);
}

TEST(LsystemGrowth, ParikhPredictionIsExactForPlainGrammars) {
  const Grammar g = loadGrammar(grammarPath("abop-1.24a"));
  const GrowthPrediction p = predictGrowth(g, 12);
  EXPECT_TRUE(p.exact);
  for (int n = 0; n <= 12; ++n) {
    std::uint64_t pow5 = 1;
    for (int k = 0; k <= n; ++k) pow5 *= 5;
    EXPECT_EQ(p.modules[std::size_t(n)], (pow5 - 3) / 2) << n;  // (5^(n+1) − 3) / 2
  }
  const Derivation d = run(g, 6);
  for (int n = 0; n <= 6; ++n) EXPECT_EQ(d.modulesPerStep[std::size_t(n)], p.modules[std::size_t(n)]);
  // Parametric, contextual and stochastic grammars get a bound.
  for (const char* name : {"abop-2.6a", "abop-1.31a", "abop-1.27"}) {
    const Grammar h = loadGrammar(grammarPath(name));
    const GrowthPrediction b = predictGrowth(h, h.iterations);
    EXPECT_FALSE(b.exact) << name;
    const Derivation e = run(h);
    for (std::size_t k = 0; k < e.modulesPerStep.size(); ++k)
      EXPECT_LE(e.modulesPerStep[k], b.modules[k]) << name;
  }
}

// Stochastic: the three alternatives of Fig. 1.27 on a single F are chosen
// with probabilities 0.33/0.33/0.34 — within 5 binomial standard deviations
// over 6000 seeds; the same seed gives the same string, others differ.
TEST(LsystemStochastic, FrequenciesSeedsAndDeterminism) {
  const Grammar g = loadGrammar(grammarPath("abop-1.27"));
  std::map<std::size_t, int> bySize;  // successor lengths 11, 7, 7 → tell 2 and 3 apart by text
  int first = 0, second = 0, third = 0;
  const int trials = 6000;
  for (int s = 0; s < trials; ++s) {
    const std::string text = toString(g, run(g, 1, std::uint64_t(s)).string);
    first += text == "F[+F]F[-F]F";
    second += text == "F[+F]F";
    third += text == "F[-F]F";
  }
  EXPECT_EQ(first + second + third, trials);
  auto within = [&](int count, double p) {
    const double sigma = std::sqrt(trials * p * (1 - p));
    return std::fabs(count - trials * p) < 5 * sigma;
  };
  EXPECT_TRUE(within(first, 0.33)) << first;
  EXPECT_TRUE(within(second, 0.33)) << second;
  EXPECT_TRUE(within(third, 0.34)) << third;
  EXPECT_EQ(toString(g, run(g, 5, 42).string), toString(g, run(g, 5, 42).string));
  EXPECT_NE(toString(g, run(g, 5, 42).string), toString(g, run(g, 5, 43).string));
}

TEST(LsystemContext, LpfgBracketSemantics) {
  // Left context skips '[' and whole preceding branches; right context skips
  // branches it does not expect and stops at the ']' closing the branch.
  const Grammar g = parseGrammar(
      "axiom: A[B]C D[E[F]]G [H]I\n"
      "A < C > D -> Y\n"  // C's left: skip the branch [B] → A; C's right: D
      "A < B -> Z\n"      // B's left: skip '[' → A
      "D > G -> W\n"      // D's right: skip [E[F]] → G
      "E > G -> Q\n"      // E's right stops at ']' closing its branch: never G
      "H > I -> R\n",     // H's right: ']' closes the branch → no match
      "ctx.lsys");
  const std::string out = toString(g, run(g, 1).string);
  EXPECT_EQ(out, "A[Z]YW[E[F]]G[H]I");
}

TEST(LsystemContext, IgnoredSymbolsAreSkippedWithParameters) {
  const Grammar g = parseGrammar(
      "axiom: A(1)+-B(2)+C(3)\n"
      "ignore: + -\n"
      "A(a) < B(b) > C(c) : a + c == 4 -> B(a*100+b*10+c)\n",
      "p.lsys");
  EXPECT_EQ(toString(g, run(g, 1).string), "A(1)+-B(123)+C(3)");
}

// Emitted strings read back as an axiom reproduce themselves (shortest
// round-trip numbers).
TEST(LsystemEmit, RoundTripsThroughTheNotation) {
  const Grammar g = loadGrammar(grammarPath("abop-2.6a"));
  const Derivation d = run(g, 3);
  const std::string text = toString(g, d.string);
  const Grammar back = parseGrammar("axiom: " + text + "\n", "round.lsys");
  const Derivation again = run(back, 0);
  EXPECT_EQ(toString(back, again.string), text);
  ASSERT_EQ(again.string.params.size(), d.string.params.size());
  for (std::size_t i = 0; i < d.string.params.size(); ++i)
    EXPECT_EQ(again.string.params[i], d.string.params[i]);
}

TEST(LsystemDecomposition, AndInterpretationAndCut) {
  const Grammar g = parseGrammar(
      "axiom: A\n"
      "A -> B[C%DE]F%G\n"
      "decomposition:\n"
      "B -> bb\n"
      "interpret: F -> ff\n",
      "d.lsys");
  const Derivation d = run(g, 1);
  EXPECT_EQ(toString(g, d.string), "bb[C]F");  // % cuts to the branch end; top-level % to the string end
  EXPECT_EQ(toString(g, interpret(g, d.string, 0)), "bb[C]ff");
}

TEST(LsystemExtremes, NextStepOverTheLimitStopsBeforeAllocating) {
  const Grammar g = loadGrammar(grammarPath("abop-1.24a"));
  DeriveOptions o;
  o.iterations = 9;
  o.maxModules = 1000000;  // step 8 has 976,561; step 9 4,882,811
  try {
    derive(g, o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kLimit);
    EXPECT_NE(std::string(e.what()).find("step 9 would produce 4882811 modules"), std::string::npos)
        << e.what();
  }
  // The same for a non-plain grammar (counted exactly before allocating).
  const Grammar h = loadGrammar(grammarPath("abop-1.27"));
  o.iterations = 12;
  o.maxModules = 5000;
  try {
    derive(h, o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kLimit);
    EXPECT_NE(std::string(e.what()).find("would produce"), std::string::npos) << e.what();
  }
  // And the memory limit.
  const auto saved = memoryLimit();
  setMemoryLimit(1 << 20);
  o.maxModules = 2000000000;
  o.iterations = 9;
  EXPECT_THROW(derive(g, o), Error);
  setMemoryLimit(saved);
}

TEST(LsystemExtremes, BracketDepthOfAHundredThousand) {
  std::string axiom(100000, '[');
  axiom += "AB";
  axiom += std::string(100000, ']');
  axiom += "C";
  const Grammar g = parseGrammar("axiom: X" + axiom + "\nX > C -> Y\nA > B -> Z\n", "deep.lsys");
  const Derivation d = run(g, 1);
  // X's right context skips the whole 10^5-deep branch and finds C.
  const std::string out = toString(g, d.string);
  EXPECT_EQ(out.substr(0, 2), "Y[");
  EXPECT_NE(out.find("ZB]"), std::string::npos);
}

TEST(LsystemExtremes, EndlessDecompositionStopsAtItsDepthWithAWarning) {
  const Grammar g = parseGrammar("axiom: A\ndecomposition: depth 10\nA -> AB\n", "loop.lsys");
  const Derivation d = run(g, 0);
  EXPECT_EQ(d.string.size(), 11u);  // A followed by 10 B
  ASSERT_EQ(d.warnings.size(), 1u);
  EXPECT_NE(d.warnings[0].find(
                "loop.lsys:3:1: warning: decomposition rule 'A -> AB' still applies after 10 passes"),
            std::string::npos)
      << d.warnings[0];
}

}  // namespace
}  // namespace proc::lsystem
