#include "proc/lsystem/lint.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "proc/core/format.hpp"

namespace proc::lsystem {

std::vector<std::string> lint(const Grammar& g) {
  struct Finding {
    FileLoc where;
    std::string text;
  };
  std::vector<Finding> found;
  const std::size_t n = g.symbols.size();

  // Symbols that can occur in the derivation: the axiom's, closed under the
  // successors of productions and decompositions of occurring predecessors.
  std::vector<bool> occurs(n, false);
  for (const auto& m : g.axiom) occurs[m.symbol] = true;
  for (bool grew = true; grew;) {
    grew = false;
    for (const Rule& r : g.rules) {
      if (r.section == Section::kInterpretation || !occurs[r.predecessor.symbol]) continue;
      for (const auto& t : r.successor)
        if (!occurs[t.symbol]) occurs[t.symbol] = grew = true;
    }
  }

  // Interpretation rules apply recursively to the derived string: what they
  // can see is `occurs` closed under interpretation successors.
  std::vector<bool> drawn = occurs;
  for (bool grew = true; grew;) {
    grew = false;
    for (const Rule& r : g.rules) {
      if (r.section != Section::kInterpretation || !drawn[r.predecessor.symbol]) continue;
      for (const auto& t : r.successor)
        if (!drawn[t.symbol]) drawn[t.symbol] = grew = true;
    }
  }

  std::vector<bool> rewritten(n, false);
  for (const Rule& r : g.rules) rewritten[r.predecessor.symbol] = true;

  for (std::size_t i = 0; i < g.rules.size(); ++i) {
    const Rule& r = g.rules[i];
    const std::string& pred = g.name(r.predecessor.symbol);
    const bool interpretation = r.section == Section::kInterpretation;
    if (!(interpretation ? drawn : occurs)[r.predecessor.symbol]) {
      found.push_back(
          {r.where, cat("rule '", r.text, "' can never apply: '", pred, "' never occurs in the derivation",
                        interpretation ? " or its interpretation" : "")});
      continue;
    }
    // Shadowed: an earlier rule of the same section, predecessor and arity
    // without condition, context or weight always applies first.
    for (std::size_t j = 0; j < i; ++j) {
      const Rule& e = g.rules[j];
      if (e.section == r.section && e.predecessor.symbol == r.predecessor.symbol &&
          e.predecessor.names.size() == r.predecessor.names.size() && !e.condition && !e.contextual() &&
          e.weight == 0) {
        found.push_back({r.where, cat("rule '", r.text, "' can never apply: the rule at ", e.where.str(),
                                      " always applies to '", pred, "' first")});
        break;
      }
    }
    for (const auto* ctx : {&r.left, &r.right})
      for (const auto& m : *ctx) {
        if (!occurs[m.symbol])
          found.push_back(
              {m.where, cat("context '", g.name(m.symbol), "' never occurs in the derivation: rule '", r.text,
                            "' can never match")});
        else if (m.symbol < g.ignored.size() && g.ignored[m.symbol])
          found.push_back({m.where, cat("context '", g.name(m.symbol),
                                        "' is in 'ignore:', so matching always skips it: rule '", r.text,
                                        "' can never match")});
      }
  }

  // Stochastic groups: weights per (section, predecessor, arity).
  std::map<std::tuple<int, SymbolId, std::size_t>, std::pair<double, FileLoc>> weights;
  for (const Rule& r : g.rules)
    if (r.weight > 0) {
      auto& w = weights[{int(r.section), r.predecessor.symbol, r.predecessor.names.size()}];
      if (w.first == 0) w.second = r.where;
      w.first += r.weight;
    }
  for (const auto& [key, w] : weights)
    if (std::fabs(w.first - 1.0) > 1e-9)
      found.push_back({w.second, cat("the weights of '", g.name(std::get<1>(key)), "' sum to ",
                                     shortest(w.first), ", not 1 (they are normalised)")});

  for (SymbolId s = 0; s < n; ++s)
    if (occurs[s] && !rewritten[s] && !g.symbols[s].turtle)
      found.push_back({g.symbols[s].firstUse,
                       cat("'", g.name(s), "' occurs but nothing rewrites, interprets or draws it")});

  std::stable_sort(found.begin(), found.end(), [](const Finding& a, const Finding& b) {
    return a.where.line != b.where.line ? a.where.line < b.where.line : a.where.column < b.where.column;
  });
  std::vector<std::string> out;
  for (const Finding& f : found) out.push_back(cat(f.where.str(), ": warning: ", f.text));
  return out;
}

}  // namespace proc::lsystem
