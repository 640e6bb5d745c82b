#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "../test_util.hpp"
#include "proc/lsystem/derivation.hpp"
#include "proc/lsystem/lint.hpp"

namespace proc::lsystem {
namespace {

using test::grammarPath;

TEST(LsystemLint, FindsTheUsualMistakes) {
  const Grammar g = parseGrammar(
      "axiom: A\n"
      "ignore: F\n"
      "A -> F[B]X\n"
      "A -> C\n"      // shadowed by the rule above
      "Q -> A\n"      // Q never occurs
      "F < B -> G\n"  // F is ignored: never matches
      "B ->(0.5) B\n"
      "B ->(0.4) BB\n",  // weights sum to 0.9
      "lint.lsys");
  const auto w = lint(g);
  auto has = [&](const std::string& text) {
    return std::any_of(w.begin(), w.end(),
                       [&](const std::string& s) { return s.find(text) != std::string::npos; });
  };
  EXPECT_TRUE(has("lint.lsys:4:1: warning: rule 'A -> C' can never apply: the rule at lint.lsys:3:1"));
  EXPECT_TRUE(has("lint.lsys:5:1: warning: rule 'Q -> A' can never apply: 'Q' never occurs"));
  EXPECT_TRUE(has("context 'F' is in 'ignore:'"));
  EXPECT_TRUE(has("the weights of 'B' sum to 0.9"));
  EXPECT_TRUE(has("'X' occurs but nothing rewrites, interprets or draws it"));
  EXPECT_TRUE(lint(loadGrammar(grammarPath("abop-1.24a"))).empty());
  // Interpretation rules see what other interpretation rules produce.
  const auto interp =
      lint(parseGrammar("axiom: A\nA -> AL\ninterpret:\nL -> [P]\nP -> F\nQ -> F\n", "i.lsys"));
  ASSERT_EQ(interp.size(), 1u);
  EXPECT_NE(interp[0].find("'Q -> F' can never apply"), std::string::npos) << interp[0];
  // Every grammar we ship lints clean.
  for (const auto& e : std::filesystem::directory_iterator(PROC_GRAMMARS)) {
    if (!e.is_regular_file() || e.path().extension() != ".lsys") continue;  // grammars/ifs/ holds IFS files
    EXPECT_TRUE(lint(loadGrammar(e.path().string())).empty()) << e.path();
  }
}

}  // namespace
}  // namespace proc::lsystem
