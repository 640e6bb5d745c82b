// Derivation: rewriting the axiom n times with the grammar's productions,
// the way cpfg/lpfg do.
//
// Each step rewrites every module in parallel: the first production (in file
// order) whose predecessor, contexts and condition match is applied; a group
// of stochastic productions (weights) picks one alternative by a hash of
// (seed, step, module position) — the same derivation on every machine and
// for any thread count. Context matching follows lpfg: modules in `ignore:`
// are skipped; the left context skips a '[' and skips a whole preceding
// branch at ']'; the right context skips branches it does not expect and
// stops at the ']' closing the current branch. After each step (and on the
// axiom) decomposition rules are applied until none matches, at most
// decompositionDepth passes; then each '%' cuts the rest of its branch.
//
// Growth is checked before allocation: for a grammar of context-free,
// unconditioned, deterministic productions the sizes of all steps are
// predicted exactly up front from Parikh vectors; otherwise every step first
// counts its output exactly, then allocates. Either way a step that would
// exceed maxModules or the memory limit stops with an error naming the
// iteration and the size, before anything is allocated for it.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "proc/core/progress.hpp"
#include "proc/core/stats.hpp"
#include "proc/lsystem/grammar.hpp"
#include "proc/lsystem/module_string.hpp"

namespace proc::lsystem {

struct DeriveOptions {
  std::optional<int> iterations;      ///< overrides `iterations:`
  std::optional<std::uint64_t> seed;  ///< overrides `seed:`
  std::uint64_t maxModules = 2000000000;
  /// Called with (step, string) after the axiom (step 0) and each of the
  /// first traceSteps steps.
  int traceSteps = 0;
  std::function<void(int, const ModuleString&)> trace;
};

struct Derivation {
  ModuleString string;
  std::vector<std::uint64_t> modulesPerStep;  ///< [0] = axiom after decomposition
  std::vector<std::string> warnings;          ///< "file:line:col: warning: …"
  std::uint64_t peakBytes = 0;
};

/// Growth per step: exact (context-free deterministic productions without
/// conditions, decomposition or cut) or an upper bound; saturates at 2^64−1.
struct GrowthPrediction {
  bool exact = false;
  std::vector<std::uint64_t> modules;  ///< per step, [0] = axiom
};
GrowthPrediction predictGrowth(const Grammar& g, int iterations);

/// Derives; Stats: time "derive", counts "modules", "steps", "peak_bytes".
/// Throws Error(kInput) at the rule for runtime expression errors (division
/// by zero, inf/NaN) naming the iteration and module, Error(kLimit) when a
/// step would exceed the limits.
Derivation derive(const Grammar& g, const DeriveOptions& options = {}, Stats* stats = nullptr,
                  ProgressSink* progress = nullptr);

/// The string the turtle draws: interpretation (homomorphism) rules applied
/// recursively, at most interpretationDepth levels; the derived string is not
/// changed. Warnings for rules still applying at the depth limit.
ModuleString interpret(const Grammar& g, const ModuleString& s, std::uint64_t seed,
                       std::vector<std::string>* warnings = nullptr, std::uint64_t maxModules = 2000000000);

}  // namespace proc::lsystem
