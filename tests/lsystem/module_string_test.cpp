#include "proc/lsystem/module_string.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <sstream>
#include <string>

#include "proc/lsystem/grammar.hpp"

namespace proc::lsystem {
namespace {

// A string built by hand: A(0.1,-2.5) B A(1e+300) [ B ]
ModuleString handString(const Grammar& g) {
  ModuleString s;
  const SymbolId a = *g.find("A"), b = *g.find("B");
  auto add = [&](SymbolId id, std::initializer_list<double> p) {
    s.words.push_back(ModuleString::word(id, int(p.size())));
    s.paramStart.push_back(std::uint32_t(s.params.size()));
    for (double v : p) s.params.push_back(v);
  };
  add(a, {0.1, -2.5});
  add(b, {});
  add(a, {1e300});
  add(g.bracketOpen, {});
  add(b, {});
  add(g.bracketClose, {});
  return s;
}

TEST(ModuleString, PrintsInTheGrammarsNotationWithShortestNumbers) {
  const Grammar g = parseGrammar("axiom: A(1,2) B\n", "test.lsys");
  const ModuleString s = handString(g);
  ASSERT_EQ(s.size(), 6u);
  EXPECT_EQ(toString(g, s), "A(0.1,-2.5)BA(1e+300)[B]");
  std::ostringstream out;
  writeString(out, g, s);
  EXPECT_EQ(out.str(), toString(g, s));
  EXPECT_EQ(s.bytes(), 6u * 4 + 6u * 4 + 3u * 8);
}

TEST(ModuleString, ParikhCountsEverySymbol) {
  const Grammar g = parseGrammar("axiom: A(1,2) B\n", "test.lsys");
  const std::vector<std::uint64_t> n = parikh(handString(g), g.symbols.size());
  EXPECT_EQ(n[*g.find("A")], 2u);
  EXPECT_EQ(n[*g.find("B")], 2u);
  EXPECT_EQ(n[g.bracketOpen], 1u);
  EXPECT_EQ(n[g.bracketClose], 1u);
  std::uint64_t total = 0;
  for (std::uint64_t c : n) total += c;
  EXPECT_EQ(total, 6u);
}

TEST(ModuleString, WritesLongStringsWhole) {
  // More than the 64 KiB write buffer: every module must come out once.
  const Grammar g = parseGrammar("axiom: B\n", "test.lsys");
  ModuleString s;
  const SymbolId b = *g.find("B");
  for (int i = 0; i < 200000; ++i) s.words.push_back(ModuleString::word(b, 0));
  EXPECT_EQ(toString(g, s), std::string(200000, 'B'));
}

TEST(ModuleString, LargeBlocksAreHugePageAlignedAndKeepTheirContents) {
  // The contract of detail::allocateLarge: blocks of 4 MiB and more are
  // 2 MiB-aligned; freed blocks are reused.
  for (int round = 0; round < 3; ++round) {
    PodVector<std::uint32_t> v;
    v.resize(std::size_t(3) << 20);  // 12 MiB
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data()) % (std::uintptr_t(2) << 20), 0u);
    for (std::size_t i = 0; i < v.size(); i += 4099) v[i] = std::uint32_t(i);
    v.resize(v.size() * 2);  // reallocation copies
    for (std::size_t i = 0; i < (std::size_t(3) << 20); i += 4099) ASSERT_EQ(v[i], std::uint32_t(i));
  }
  PodVector<double> small(10,
                          1.5);  // below 4 MiB: an ordinary allocation, still value-initialised on request
  for (double x : small) EXPECT_EQ(x, 1.5);
}

}  // namespace
}  // namespace proc::lsystem
