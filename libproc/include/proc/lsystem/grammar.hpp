// L-system grammars in the notation of "The Algorithmic Beauty of Plants"
// (ABOP) and cpfg/lpfg; the file format is documented, with an EBNF, in
// docs/FORMATS.md. Example:
//
//   # ABOP Fig. 1.24(a)
//   axiom: F
//   iterations: 5
//   angle: 25.7
//   F -> F[+F]F[-F]F
//
// A grammar is parsed once: symbols get integer ids, module strings become
// templates, and every expression is compiled to bytecode.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "proc/core/error.hpp"
#include "proc/lsystem/expression.hpp"

namespace proc::lsystem {

using SymbolId = std::uint32_t;

/// Symbols the turtle understands; they may appear with 0 or 1 parameter.
bool isTurtleSymbol(std::string_view name);

struct Symbol {
  std::string name;
  int arity = -1;       ///< fixed parameter count; −1 while unknown (turtle symbols: 0 or 1)
  FileLoc firstUse;     ///< where the arity was fixed
  bool turtle = false;  ///< accepts 0 or 1 parameter
};

/// A module of the axiom or of a successor: a symbol and its parameter
/// expressions.
struct ModuleTemplate {
  SymbolId symbol = 0;
  std::vector<Expression> params;
  FileLoc where;
};

/// A module of a predecessor or context pattern: a symbol and the names it
/// binds its parameters to.
struct PatternModule {
  SymbolId symbol = 0;
  std::vector<std::string> names;
  FileLoc where;
};

enum class Section { kProductions, kDecomposition, kInterpretation };

struct Rule {
  FileLoc where;
  Section section = Section::kProductions;
  PatternModule predecessor;
  std::vector<PatternModule> left;   ///< left context, in reading order
  std::vector<PatternModule> right;  ///< right context, in reading order
  std::optional<Expression> condition;
  double weight = 0;  ///< > 0: a stochastic alternative (normalised among its group)
  std::vector<ModuleTemplate> successor;
  std::string text;  ///< the source line, for messages
  /// Parameter slots: predecessor names, then left then right context names.
  int boundParams = 0;
  bool contextual() const { return !left.empty() || !right.empty(); }
};

struct Grammar {
  std::string file;
  std::vector<Symbol> symbols;
  std::map<std::string, SymbolId, std::less<>> byName;
  std::vector<std::string> multiLetter;  ///< `module:` names, longest first

  std::vector<ModuleTemplate> axiom;
  int iterations = 1;
  double angle = 90.0;
  std::uint64_t seed = 0;
  std::vector<std::pair<std::string, double>> defines;
  std::vector<bool> ignored;  ///< per symbol (context matching skips them)
  std::vector<Rule> rules;
  int decompositionDepth = 32;
  int interpretationDepth = 32;
  /// Other `key: value` settings (step, width, tropism, elasticity, …) for
  /// the turtle, with where each was given.
  std::map<std::string, std::pair<std::string, FileLoc>, std::less<>> settings;

  SymbolId bracketOpen = 0, bracketClose = 0, cut = 0;  ///< ids of [ ] %

  std::optional<SymbolId> find(std::string_view name) const;
  const std::string& name(SymbolId s) const { return symbols[s].name; }
  bool hasParameters() const;  ///< any module with parameters anywhere
};

/// Parses grammar text; `file` names it in errors (file:line:col: message).
Grammar parseGrammar(std::string_view text, const std::string& file);
/// Reads and parses a grammar file (Error(kIo) if unreadable).
Grammar loadGrammar(const std::string& path);

}  // namespace proc::lsystem
