#include "proc/lsystem/derivation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "proc/core/format.hpp"
#include "proc/core/memory.hpp"
#include "proc/core/rng.hpp"

namespace proc::lsystem {

namespace {

using std::int64_t;
using std::uint32_t;
using std::uint64_t;

constexpr int64_t kChunk = 1 << 15;             // fixed: results never depend on the thread count
constexpr uint64_t kChoiceLevel = 0x43484F53;   // "CHOS"
constexpr uint32_t kConditionDraws = 1u << 20;  // conditions draw from their own range
constexpr int kMaxBound = 64;

uint64_t satAdd(uint64_t a, uint64_t b) { return addSat(a, b); }
uint64_t satMul(uint64_t a, uint64_t b) { return mulSat(a, b); }

// ---- the rule set of one section, indexed by symbol -------------------------

// A successor ready to copy: its words, and per parameter either a formal
// parameter to copy, a constant, or an expression to evaluate.
struct FastParam {
  int parameter = -1;  // ≥ 0: copy bound[parameter]
  double constant = 0;
  const Expression* expression = nullptr;  // general case
};
struct Successor {
  std::vector<uint32_t> words;
  std::vector<uint32_t> counts;  // parameters per module
  std::vector<FastParam> params;
  uint32_t paramCount = 0;
};

struct Compiled {
  const Grammar* g;
  std::vector<Successor> successors;  // per rule index (all sections)
  Section section;
  std::vector<std::vector<int>> bySymbol;  // rule indices into g->rules, file order
  bool parametric = false;
  bool contextual = false;
  bool stochastic = false;
  bool conditional = false;
  bool any = false;
  // Per symbol: the rule that always applies when it is the only candidate
  // (no condition, context or weight), else −1; −2 if the symbol has no rule.
  std::vector<int> always;
  // Plain fast path: per symbol the successor words (identity if no rule).
  bool plain = false;
  std::vector<uint32_t> flat;
  std::vector<uint32_t> flatStart, flatLen;

  Compiled(const Grammar& grammar, Section s) : g(&grammar), section(s), bySymbol(grammar.symbols.size()) {
    successors.resize(grammar.rules.size());
    for (int i = 0; i < int(grammar.rules.size()); ++i) {
      const Rule& r = grammar.rules[std::size_t(i)];
      if (r.section != s) continue;
      Successor& succ = successors[std::size_t(i)];
      for (const ModuleTemplate& t : r.successor) {
        succ.words.push_back(ModuleString::word(t.symbol, int(t.params.size())));
        succ.counts.push_back(uint32_t(t.params.size()));
        for (const Expression& e : t.params) {
          FastParam f;
          if (e.asParameter() >= 0)
            f.parameter = e.asParameter();
          else if (e.isConstant())
            f.constant = e.constantValue();
          else
            f.expression = &e;
          succ.params.push_back(f);
        }
      }
      succ.paramCount = uint32_t(succ.params.size());
      any = true;
      bySymbol[r.predecessor.symbol].push_back(i);
      contextual |= r.contextual();
      stochastic |= r.weight > 0;
      conditional |= r.condition.has_value();
      if (r.boundParams > kMaxBound)
        throw Error(ErrorKind::kInput, r.where, cat("a rule binds at most ", kMaxBound, " parameters"));
    }
    parametric = grammar.hasParameters();
    plain = !parametric && !contextual && !stochastic && !conditional;
    always.assign(grammar.symbols.size(), -1);
    for (SymbolId sym = 0; sym < grammar.symbols.size(); ++sym) {
      const auto& c = bySymbol[sym];
      if (c.empty()) {
        always[sym] = -2;
      } else if (c.size() == 1) {
        const Rule& r = grammar.rules[std::size_t(c[0])];
        if (!r.condition && !r.contextual() && r.weight == 0) always[sym] = c[0];
      }
    }
    if (plain) {
      flatStart.resize(grammar.symbols.size());
      flatLen.resize(grammar.symbols.size());
      for (SymbolId sym = 0; sym < grammar.symbols.size(); ++sym) {
        flatStart[sym] = uint32_t(flat.size());
        if (bySymbol[sym].empty()) {
          flat.push_back(ModuleString::word(sym, 0));
        } else {
          for (const ModuleTemplate& t : grammar.rules[std::size_t(bySymbol[sym][0])].successor)
            flat.push_back(ModuleString::word(t.symbol, 0));
        }
        flatLen[sym] = uint32_t(flat.size()) - flatStart[sym];
      }
    }
  }
};

// Bracket match table of a string (only built when contexts need it).
std::vector<int64_t> bracketTable(const Grammar& g, const ModuleString& s) {
  std::vector<int64_t> match(s.size(), -1);
  std::vector<int64_t> stack;
  for (int64_t i = 0; i < int64_t(s.size()); ++i) {
    const SymbolId sym = s.symbol(std::size_t(i));
    if (sym == g.bracketOpen) {
      stack.push_back(i);
    } else if (sym == g.bracketClose && !stack.empty()) {
      match[std::size_t(i)] = stack.back();
      match[std::size_t(stack.back())] = i;
      stack.pop_back();
    }
  }
  return match;
}

struct StepContext {
  const Compiled* rules;
  const ModuleString* in;
  const std::vector<int64_t>* match;  // bracket table, or null
  uint64_t seed;
  uint64_t step;
};

// The bound values of rule r at module i (predecessor params, then contexts);
// false if a context does not match.
bool bindRule(const StepContext& c, const Rule& r, int64_t i, double* bound) {
  const ModuleString& s = *c.in;
  const Grammar& g = *c.rules->g;
  int k = 0;
  const int n = s.count(std::size_t(i));
  if (n != int(r.predecessor.names.size())) return false;
  if (n) std::copy_n(s.paramsOf(std::size_t(i)), n, bound + k), k += n;
  // Left context, matched right to left.
  if (!r.left.empty()) {
    int64_t j = i - 1;
    // Bound slots of the left context, filled from its last module backwards.
    int leftSlots = 0;
    for (const auto& m : r.left) leftSlots += int(m.names.size());
    int slot = k + leftSlots;
    for (int p = int(r.left.size()) - 1; p >= 0; --p) {
      const PatternModule& want = r.left[std::size_t(p)];
      for (;;) {
        if (j < 0) return false;
        const SymbolId sym = s.symbol(std::size_t(j));
        if (sym == g.bracketClose && want.symbol != g.bracketClose) {
          j = (*c.match)[std::size_t(j)] - 1;  // skip the whole preceding branch
          if (j < -1) return false;
          continue;
        }
        if (sym == g.bracketOpen && want.symbol != g.bracketOpen) {
          --j;  // step out of the branch to its parent
          continue;
        }
        if (g.ignored[sym] && sym != want.symbol) {
          --j;
          continue;
        }
        break;
      }
      if (s.symbol(std::size_t(j)) != want.symbol || s.count(std::size_t(j)) != int(want.names.size()))
        return false;
      slot -= int(want.names.size());
      if (!want.names.empty()) std::copy_n(s.paramsOf(std::size_t(j)), want.names.size(), bound + slot);
      --j;
    }
    k += leftSlots;
  }
  if (!r.right.empty()) {
    int64_t j = i + 1;
    const int64_t size = int64_t(s.size());
    for (const PatternModule& want : r.right) {
      for (;;) {
        if (j >= size) return false;
        const SymbolId sym = s.symbol(std::size_t(j));
        if (sym == g.bracketOpen && want.symbol != g.bracketOpen) {
          j = (*c.match)[std::size_t(j)] + 1;  // skip a branch we do not expect
          if (j <= 0) return false;
          continue;
        }
        if (sym == g.bracketClose && want.symbol != g.bracketClose) return false;  // end of our branch
        if (g.ignored[sym] && sym != want.symbol) {
          ++j;
          continue;
        }
        break;
      }
      if (s.symbol(std::size_t(j)) != want.symbol || s.count(std::size_t(j)) != int(want.names.size()))
        return false;
      if (!want.names.empty()) std::copy_n(s.paramsOf(std::size_t(j)), want.names.size(), bound + k);
      k += int(want.names.size());
      ++j;
    }
  }
  return true;
}

// Bound values for rule r at module i: the module's own parameters when the
// rule has no context (no copy), else a filled copy in `storage`.
inline bool bindFor(const StepContext& c, const Rule& r, int64_t i, double* storage, const double*& bound) {
  if (!r.contextual()) {
    if (c.in->count(std::size_t(i)) != int(r.predecessor.names.size())) return false;
    bound = c.in->parametric() ? c.in->paramsOf(std::size_t(i)) : storage;
    return true;
  }
  bound = storage;
  return bindRule(c, r, i, storage);
}

[[noreturn]] void ruleError(const StepContext& c, const Rule& r, int64_t i, const Error& e) {
  const Grammar& g = *c.rules->g;
  const ModuleString& s = *c.in;
  std::string module = g.name(s.symbol(std::size_t(i)));
  if (s.count(std::size_t(i))) {
    module += "(";
    for (int p = 0; p < s.count(std::size_t(i)); ++p) {
      if (p) module += ',';
      module += shortest(s.paramsOf(std::size_t(i))[p]);
    }
    module += ')';
  }
  const FileLoc where = e.location() ? *e.location() : r.where;
  throw Error(ErrorKind::kInput, where,
              cat(e.message(), " in rule '", r.text, "' (step ", c.step, ", module ", i, " '", module, "')"));
}

inline bool conditionHolds(const StepContext& c, const Rule& r, int64_t i, const double* bound) {
  if (!r.condition) return true;
  try {
    const RandomSource random{c.seed, c.step, i, kConditionDraws};
    return r.condition->fast(bound, random) != 0;
  } catch (const Error& e) {
    ruleError(c, r, i, e);
  }
}

// The rule applying to module i, or −1 (identity).
int choose(const StepContext& c, int64_t i) {
  const Compiled& rules = *c.rules;
  const Grammar& g = *rules.g;
  const auto& candidates = rules.bySymbol[c.in->symbol(std::size_t(i))];
  double storage[kMaxBound];
  const double* bound = storage;
  for (std::size_t n = 0; n < candidates.size(); ++n) {
    const Rule& r = g.rules[std::size_t(candidates[n])];
    if (!bindFor(c, r, i, storage, bound) || !conditionHolds(c, r, i, bound)) continue;
    if (r.weight == 0) return candidates[n];
    // A stochastic group: every matching weighted alternative for this symbol.
    int picks[64];
    double weights[64];
    int count = 0;
    double total = 0;
    for (std::size_t m = n; m < candidates.size() && count < 64; ++m) {
      const Rule& alt = g.rules[std::size_t(candidates[m])];
      if (alt.weight == 0) continue;
      if (m != n && (!bindFor(c, alt, i, storage, bound) || !conditionHolds(c, alt, i, bound))) continue;
      picks[count] = candidates[m];
      weights[count] = alt.weight;
      total += alt.weight;
      ++count;
    }
    const double u = rng::uniform(c.seed, i, int64_t(c.step), kChoiceLevel) * total;
    double acc = 0;
    for (int q = 0; q < count; ++q) {
      acc += weights[q];
      if (u < acc) return picks[q];
    }
    return picks[count - 1];
  }
  return -1;
}

// Writes the successor of rule r (or the module itself) for module i.
void apply(const StepContext& c, int rule, int64_t i, uint32_t* words, uint32_t* starts, double* params,
           uint32_t paramBase) {
  const ModuleString& s = *c.in;
  if (rule < 0) {
    *words = s.words[std::size_t(i)];
    if (starts) {
      *starts = paramBase;
      const int n = s.count(std::size_t(i));
      std::copy_n(s.paramsOf(std::size_t(i)), n, params);
    }
    return;
  }
  const Successor& succ = c.rules->successors[std::size_t(rule)];
  std::copy(succ.words.begin(), succ.words.end(), words);
  if (!starts) return;
  for (uint32_t count : succ.counts) {
    *starts++ = paramBase;
    paramBase += count;
  }
  if (succ.paramCount == 0) return;
  const Rule& r = c.rules->g->rules[std::size_t(rule)];
  double storage[kMaxBound];
  const double* bound = storage;
  bindFor(c, r, i, storage, bound);
  const RandomSource random{c.seed, c.step, i, 0};
  for (const FastParam& f : succ.params) {
    if (f.parameter >= 0) {
      *params++ = bound[f.parameter];
    } else if (!f.expression) {
      *params++ = f.constant;
    } else {
      try {
        *params++ = f.expression->fast(bound, random);
      } catch (const Error& e) {
        ruleError(c, r, i, e);
      }
    }
  }
}

// Buffers reused from step to step (double buffering: no fresh pages, no
// zeroing once the strings stop growing).
struct Workspace {
  ModuleString spare;
  PodVector<int> chosen;
  std::vector<int64_t> match;
};

// One parallel rewriting pass with `rules` over `in` into `out` (its storage
// reused); returns whether any rule applied.
bool rewrite(const Compiled& rules, const ModuleString& in, ModuleString& out, Workspace& ws, uint64_t seed,
             uint64_t step, uint64_t maxModules, const char* what, int iteration, uint64_t& peakBytes) {
  const int64_t n = int64_t(in.size());
  const bool parametric = in.parametric() || rules.parametric;
  std::vector<int64_t>& match = ws.match;
  PodVector<int>& chosen = ws.chosen;
  // Buffers too small for this step are let go before their successors are
  // allocated, never held beside them.
  std::vector<int64_t>().swap(match);
  if (!rules.plain && chosen.capacity() < std::size_t(n)) PodVector<int>().swap(chosen);
  // What pass 1 holds (the input, rule choices, bracket table) is checked
  // before it is allocated; the spare output buffer and the block cache are
  // given back first when keeping them would not fit.
  const uint64_t passOne =
      satAdd(in.capacityBytes(), uint64_t(n) * ((rules.plain ? 0 : 4) + (rules.contextual ? 8 : 0)));
  if (satAdd(passOne, out.capacityBytes()) > memoryLimit()) out.releaseSmallerThan(SIZE_MAX, SIZE_MAX);
  if (satAdd(passOne, out.capacityBytes()) + detail::cachedLargeBytes() > memoryLimit())
    detail::releaseLargeCache();
  try {
    checkMemory(satAdd(passOne, out.capacityBytes()), cat(what, " ", iteration, " (", n, " modules in)"));
  } catch (const Error& e) {
    throw Error(ErrorKind::kLimit, e.message());
  }
  if (rules.contextual) match = bracketTable(*rules.g, in);
  const StepContext c{&rules, &in, rules.contextual ? &match : nullptr, seed, step};
  const int64_t chunks = (n + kChunk - 1) / kChunk;
  std::vector<uint64_t> chunkWords(std::size_t(chunks) + 1, 0), chunkParams(std::size_t(chunks) + 1, 0);
  if (!rules.plain) {
    chosen.clear();
    chosen.resize(std::size_t(n));
  }
  std::vector<char> chunkChanged(std::size_t(chunks), 0);

  // Pass 1: choose and count.
  tbb::parallel_for(int64_t{0}, chunks, [&](int64_t k) {
    const int64_t b = k * kChunk, e = std::min(n, b + kChunk);
    uint64_t words = 0, params = 0;
    bool changed = false;
    if (rules.plain) {
      for (int64_t i = b; i < e; ++i) words += rules.flatLen[in.symbol(std::size_t(i))];
      for (int64_t i = b; i < e && !changed; ++i)
        changed = !rules.bySymbol[in.symbol(std::size_t(i))].empty();
    } else {
      for (int64_t i = b; i < e; ++i) {
        const std::uint32_t w = in.words[std::size_t(i)];
        const int quick = rules.always[ModuleString::symbolOf(w)];
        int r;
        if (quick == -2)
          r = -1;  // no rule for this symbol
        else if (quick >= 0)
          r = ModuleString::countOf(w) == int(rules.g->rules[std::size_t(quick)].predecessor.names.size())
                  ? quick
                  : -1;
        else
          r = choose(c, i);
        chosen[std::size_t(i)] = r;
        if (r < 0) {
          ++words;
          params += uint64_t(in.count(std::size_t(i)));
        } else {
          const Successor& succ = rules.successors[std::size_t(r)];
          words += succ.words.size();
          params += succ.paramCount;
          changed = true;
        }
      }
    }
    chunkWords[std::size_t(k) + 1] = words;
    chunkParams[std::size_t(k) + 1] = params;
    chunkChanged[std::size_t(k)] = changed;
  });
  const bool changed = std::any_of(chunkChanged.begin(), chunkChanged.end(), [](char x) { return x != 0; });
  for (int64_t k = 0; k < chunks; ++k) {
    chunkWords[std::size_t(k) + 1] = satAdd(chunkWords[std::size_t(k) + 1], chunkWords[std::size_t(k)]);
    chunkParams[std::size_t(k) + 1] = satAdd(chunkParams[std::size_t(k) + 1], chunkParams[std::size_t(k)]);
  }
  const uint64_t total = chunkWords.back(), totalParams = chunkParams.back();
  if (total > maxModules)
    throw Error(ErrorKind::kLimit,
                cat(what, " ", iteration, " would produce ", total, " modules, more than the limit of ",
                    maxModules, " (--max-modules); stopped before allocating it"));
  if (totalParams >= (uint64_t{1} << 32))
    throw Error(ErrorKind::kLimit, cat(what, " ", iteration, " would produce ", totalParams,
                                       " parameters, more than 2^32; stopped before allocating it"));
  const uint64_t bytes = satAdd(satMul(total, parametric ? 8 : 4), satMul(totalParams, 8));
  // Everything held while the step runs: the input (its capacity, which an
  // earlier longer step may have left larger than its size), the output, the
  // per-module rule choices and the bracket table.
  const uint64_t live = satAdd(std::max(bytes, out.capacityBytes()),
                               in.capacityBytes() + (rules.plain ? 0 : uint64_t(chosen.capacity()) * 4) +
                                   uint64_t(match.capacity()) * 8);
  try {
    checkMemory(live, cat(what, " ", iteration, " (", total, " modules)"));
  } catch (const Error& e) {
    throw Error(ErrorKind::kLimit, e.message());
  }
  peakBytes = std::max(peakBytes, live);

  // Pass 2: write. A buffer too small is released first (and the block cache
  // with it when both would not fit), so its old storage and the new one are
  // never held together; clear() first: growing must not copy the stale
  // contents.
  out.releaseSmallerThan(std::size_t(total), parametric ? std::size_t(totalParams) : 0);
  if (satAdd(live, detail::cachedLargeBytes()) > memoryLimit()) detail::releaseLargeCache();
  out.words.clear();
  out.words.resize(std::size_t(total));
  if (parametric) {
    out.paramStart.clear();
    out.paramStart.resize(std::size_t(total));
    out.params.clear();
    out.params.resize(std::size_t(totalParams));
  } else {
    out.paramStart.clear();
    out.params.clear();
  }
  tbb::parallel_for(int64_t{0}, chunks, [&](int64_t k) {
    const int64_t b = k * kChunk, e = std::min(n, b + kChunk);
    uint32_t* words = out.words.data() + chunkWords[std::size_t(k)];
    if (rules.plain) {
      const uint32_t* flat = rules.flat.data();
      for (int64_t i = b; i < e; ++i) {
        const SymbolId sym = in.symbol(std::size_t(i));
        const uint32_t len = rules.flatLen[sym];
        const uint32_t* src = flat + rules.flatStart[sym];
        for (uint32_t q = 0; q < len; ++q) words[q] = src[q];
        words += len;
      }
      return;
    }
    uint32_t* starts = parametric ? out.paramStart.data() + chunkWords[std::size_t(k)] : nullptr;
    double* params = parametric ? out.params.data() + chunkParams[std::size_t(k)] : nullptr;
    auto paramBase = uint32_t(chunkParams[std::size_t(k)]);
    for (int64_t i = b; i < e; ++i) {
      const int r = chosen[std::size_t(i)];
      apply(c, r, i, words, starts, params, paramBase);
      const int64_t produced = r < 0 ? 1 : int64_t(rules.successors[std::size_t(r)].words.size());
      const int64_t paramsProduced =
          r < 0 ? in.count(std::size_t(i)) : rules.successors[std::size_t(r)].paramCount;
      words += produced;
      if (starts) starts += produced, params += paramsProduced, paramBase += uint32_t(paramsProduced);
    }
  });
  return changed;
}

// '%' removes the rest of its branch (up to, not including, the ']' closing it).
bool usesCut(const Grammar& g) {
  for (const auto& m : g.axiom)
    if (m.symbol == g.cut) return true;
  for (const Rule& r : g.rules)
    for (const auto& m : r.successor)
      if (m.symbol == g.cut) return true;
  return false;
}

ModuleString applyCut(const Grammar& g, const ModuleString& in) {
  ModuleString out;
  const bool parametric = in.parametric();
  out.words.reserve(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    const SymbolId sym = in.symbol(i);
    if (sym == g.cut) {
      int depth = 0;
      std::size_t j = i + 1;
      for (; j < in.size(); ++j) {
        const SymbolId t = in.symbol(j);
        if (t == g.bracketOpen) ++depth;
        if (t == g.bracketClose && depth-- == 0) break;
      }
      i = j - 1;  // continue at the closing ']' (kept) or the end
      continue;
    }
    out.words.push_back(in.words[i]);
    if (parametric) {
      out.paramStart.push_back(uint32_t(out.params.size()));
      out.params.insert(out.params.end(), in.paramsOf(i), in.paramsOf(i) + in.count(i));
    }
  }
  return out;
}

ModuleString axiomString(const Grammar& g) {
  ModuleString s;
  const bool parametric = g.hasParameters();
  for (const ModuleTemplate& t : g.axiom) {
    s.words.push_back(ModuleString::word(t.symbol, int(t.params.size())));
    if (parametric) {
      s.paramStart.push_back(uint32_t(s.params.size()));
      for (const Expression& e : t.params) s.params.push_back(e.evaluate(nullptr, RandomSource{}));
    }
  }
  return s;
}

// Applies `rules` until nothing changes, at most maxDepth passes.
void exhaust(const Compiled& rules, ModuleString& s, Workspace& ws, uint64_t seed, uint64_t stepBase,
             int maxDepth, uint64_t maxModules, int iteration, const char* what,
             std::vector<std::string>* warnings, uint64_t& peakBytes) {
  if (!rules.any) return;
  for (int depth = 0;; ++depth) {
    const bool changed = rewrite(rules, s, ws.spare, ws, seed, stepBase + uint64_t(depth) * 0x100000001ull,
                                 maxModules, what, iteration, peakBytes);
    if (!changed) return;
    std::swap(s, ws.spare);
    if (depth + 1 >= maxDepth) {
      // Name the first rule that would still apply.
      std::vector<int64_t> match;
      if (rules.contextual) match = bracketTable(*rules.g, s);
      const StepContext c{&rules, &s, rules.contextual ? &match : nullptr, seed, stepBase};
      for (int64_t i = 0; i < int64_t(s.size()); ++i) {
        const int r = choose(c, i);
        if (r >= 0) {
          const Rule& rule = rules.g->rules[std::size_t(r)];
          if (warnings)
            warnings->push_back(cat(rule.where.str(), ": warning: ", what, " rule '", rule.text,
                                    "' still applies after ", maxDepth,
                                    " passes; stopped at the maximum depth (", what, ": depth N)"));
          break;
        }
      }
      return;
    }
  }
}

}  // namespace

GrowthPrediction predictGrowth(const Grammar& g, int iterations) {
  const Compiled rules(g, Section::kProductions);
  const Compiled decomposition(g, Section::kDecomposition);
  GrowthPrediction p;
  p.exact = rules.plain && !decomposition.any && !usesCut(g) && !rules.contextual && !rules.stochastic &&
            !rules.conditional;
  const std::size_t n = g.symbols.size();
  // Growth matrix, sparse (a row per symbol: what one module of it produces;
  // for a bound, the most over its alternatives, identity included when a
  // condition or context may fail), so its size follows the grammar's text
  // and not the square of its symbol count.
  std::vector<std::vector<std::pair<SymbolId, uint64_t>>> produce(n);
  std::vector<uint64_t> best(n, 0);
  std::vector<SymbolId> touched;
  for (SymbolId s = 0; s < n; ++s) {
    const auto& cands = rules.bySymbol[s];
    bool mayKeep = cands.empty();
    touched.clear();
    for (int ri : cands) {
      const Rule& r = g.rules[std::size_t(ri)];
      std::vector<std::pair<SymbolId, uint64_t>> counts;
      for (const auto& t : r.successor) counts.push_back({t.symbol, 1});
      std::sort(counts.begin(), counts.end());
      for (std::size_t i = 0; i < counts.size();) {
        std::size_t j = i;
        while (j < counts.size() && counts[j].first == counts[i].first) ++j;
        const SymbolId k = counts[i].first;
        if (best[k] == 0) touched.push_back(k);
        best[k] = std::max<uint64_t>(best[k], j - i);
        i = j;
      }
      if (r.condition || r.contextual()) mayKeep = true;
      if (p.exact) break;  // the first rule always applies
    }
    if (mayKeep) {
      if (best[s] == 0) touched.push_back(s);
      best[s] = std::max<uint64_t>(best[s], 1);
    }
    for (SymbolId k : touched) {
      produce[s].push_back({k, best[k]});
      best[k] = 0;
    }
  }
  // Parikh vector, with the list of symbols present, so a step costs what the
  // present symbols produce rather than the size of the alphabet.
  std::vector<uint64_t> counts(n, 0), next(n, 0);
  std::vector<SymbolId> present, nextPresent;
  for (const auto& m : g.axiom) {
    if (counts[m.symbol]++ == 0) present.push_back(m.symbol);
  }
  auto total = [&] {
    uint64_t t = 0;
    for (SymbolId s : present) t = satAdd(t, counts[s]);
    return t;
  };
  p.modules.push_back(total());
  for (int step = 0; step < iterations; ++step) {
    nextPresent.clear();
    for (SymbolId s : present)
      for (const auto& [k, c] : produce[s]) {
        if (next[k] == 0) nextPresent.push_back(k);
        next[k] = satAdd(next[k], satMul(counts[s], c));
      }
    for (SymbolId s : present) counts[s] = 0;
    std::swap(counts, next);
    std::swap(present, nextPresent);
    p.modules.push_back(total());
    // Past 2^64 modules: any limit is exceeded by now, and derive() refuses at
    // the first step over its limit, so later steps are reported at the
    // ceiling instead of computed.
    if (p.modules.back() == std::numeric_limits<uint64_t>::max()) {
      p.modules.resize(std::size_t(iterations) + 1, p.modules.back());
      break;
    }
  }
  return p;
}

Derivation derive(const Grammar& g, const DeriveOptions& options, Stats* stats, ProgressSink* progressSink) {
  StageTimer timer(stats, "derive");
  const int iterations = options.iterations.value_or(g.iterations);
  if (iterations < 0 || iterations > 100000)
    throwInput("iterations must be in [0, 100000], got ", iterations);
  const uint64_t seed = options.seed.value_or(g.seed);
  const Compiled productions(g, Section::kProductions);
  const Compiled decomposition(g, Section::kDecomposition);
  const bool cut = usesCut(g);

  // Exact prediction up front where the grammar allows it.
  const GrowthPrediction prediction = predictGrowth(g, iterations);
  if (prediction.exact)
    for (int k = 0; k <= iterations; ++k)
      if (prediction.modules[std::size_t(k)] > options.maxModules)
        throw Error(ErrorKind::kLimit,
                    cat("step ", k, " would produce ", prediction.modules[std::size_t(k)],
                        " modules (exact, from the Parikh vectors), more than the limit of ",
                        options.maxModules, " (--max-modules); nothing was derived"));

  Derivation d;
  Progress progress(progressSink, "derive", iterations);
  Workspace ws;
  ModuleString s = axiomString(g);
  exhaust(decomposition, s, ws, seed, 0xDEC0000000ull, g.decompositionDepth, options.maxModules, 0,
          "decomposition", &d.warnings, d.peakBytes);
  if (cut) s = applyCut(g, s);
  d.modulesPerStep.push_back(s.size());
  if (options.trace && options.traceSteps >= 0) options.trace(0, s);
  for (int k = 1; k <= iterations; ++k) {
    rewrite(productions, s, ws.spare, ws, seed, uint64_t(k), options.maxModules, "step", k, d.peakBytes);
    std::swap(s, ws.spare);
    if (decomposition.any)
      exhaust(decomposition, s, ws, seed, 0xDEC0000000ull + uint64_t(k) * 0x1000, g.decompositionDepth,
              options.maxModules, k, "decomposition", &d.warnings, d.peakBytes);
    if (cut) s = applyCut(g, s);
    d.modulesPerStep.push_back(s.size());
    if (options.trace && k <= options.traceSteps) options.trace(k, s);
    progress.advance(1);
  }
  d.peakBytes = std::max(d.peakBytes, s.bytes());
  d.string = std::move(s);
  if (stats) {
    stats->setCount("modules", int64_t(d.string.size()));
    stats->setCount("steps", iterations);
    stats->setCount("peak_bytes", int64_t(d.peakBytes));
  }
  return d;
}

ModuleString interpret(const Grammar& g, const ModuleString& s, uint64_t seed,
                       std::vector<std::string>* warnings, uint64_t maxModules) {
  const Compiled rules(g, Section::kInterpretation);
  if (!rules.any) return s;
  uint64_t peak = 0;
  Workspace ws;
  ModuleString out = s;
  exhaust(rules, out, ws, seed, 0x1A7E000000ull, g.interpretationDepth, maxModules, 0, "interpretation",
          warnings, peak);
  return out;
}

}  // namespace proc::lsystem
