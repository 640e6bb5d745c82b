#include "proc/lsystem/grammar.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>
#include <unordered_map>

#include "proc/core/format.hpp"
#include "proc/core/input_file.hpp"
#include "proc/core/memory.hpp"

namespace proc::lsystem {

namespace {

constexpr const char* kTurtleSymbols = "FfGg+-&^\\/|$[]{.}!'~%";
constexpr int kMaxIterations = 100000;
constexpr std::size_t kMaxModuleName = 64;
constexpr std::size_t kMaxGrammarBytes = std::size_t{16} << 20;  // declared (`module:`) names

const std::set<std::string, std::less<>> kSettingKeys = {
    "step", "width", "tropism", "elasticity", "sides", "step-scale", "width-scale", "width-factor"};
const char* const kKeys[] = {
    "axiom",      "iterations",  "n",          "angle",        "seed",          "define", "module", "modules",
    "ignore",     "productions", "interpret",  "homomorphism", "decomposition", "step",   "width",  "tropism",
    "elasticity", "sides",       "step-scale", "width-scale",  "width-factor",  "color"};

std::string didYouMean(const std::string& key) {
  static const std::vector<std::string_view> keys(std::begin(kKeys), std::end(kKeys));
  return proc::didYouMean(key, keys);
}

struct Line {
  int number;
  std::string text;  // comment stripped, not trimmed
};

class Parser {
 public:
  Parser(std::string_view text, const std::string& file) : text_(text) { g_.file = file; }

  Grammar run() {
    g_.bracketOpen = symbol("[", {});
    g_.bracketClose = symbol("]", {});
    g_.cut = symbol("%", {});
    splitLines();
    // `module:` declarations first, wherever they are: tokenising needs them.
    for (const Line& l : lines_) {
      std::size_t b = firstNonSpace(l.text, 0);
      const auto key = keyAt(l.text, b);
      if (key && (key->first == "module" || key->first == "modules")) declareModules(l, key->second);
    }
    std::stable_sort(g_.multiLetter.begin(), g_.multiLetter.end(),
                     [](const std::string& a, const std::string& b) { return a.size() > b.size(); });
    for (const Line& l : lines_) parseLine(l);
    if (!sawAxiom_) fail(FileLoc{g_.file, lastLine_, 1}, "missing 'axiom:' line");
    checkUnknownSymbols();
    g_.ignored.resize(g_.symbols.size(), false);
    return std::move(g_);
  }

 private:
  std::unordered_map<std::uint64_t, std::uint32_t> trieEdges_;
  std::vector<bool> trieEnds_ = {false};  // per trie node: a declared name ends here
  // ---- lines and positions ----
  void splitLines() {
    std::size_t start = 0;
    int number = 0;
    while (start <= text_.size()) {
      const std::size_t nl = text_.find('\n', start);
      std::string line(
          text_.substr(start, nl == std::string_view::npos ? std::string_view::npos : nl - start));
      ++number;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      const std::size_t hash = line.find('#');
      if (hash != std::string::npos) line.erase(hash);
      if (line.find_first_not_of(" \t") != std::string::npos) lines_.push_back({number, line});
      if (nl == std::string_view::npos) {
        lastLine_ = line.empty() && number > 1 ? number - 1 : number;  // no line after a final newline
        break;
      }
      lastLine_ = number;
      start = nl + 1;
    }
  }
  FileLoc at(const Line& l, std::size_t col) const { return FileLoc{g_.file, l.number, int(col) + 1}; }
  [[noreturn]] void fail(const FileLoc& where, const std::string& message) const {
    throw Error(ErrorKind::kInput, where, message);
  }
  static std::size_t firstNonSpace(const std::string& s, std::size_t p) {
    while (p < s.size() && std::isspace(static_cast<unsigned char>(s[p]))) ++p;
    return p;
  }
  static std::size_t trimEnd(const std::string& s, std::size_t end) {
    while (end > 0 && std::isspace(static_cast<unsigned char>(s[end - 1]))) --end;
    return end;
  }
  // "key:" at position b → (key, position after ':'), if the line is a setting.
  static std::optional<std::pair<std::string, std::size_t>> keyAt(const std::string& s, std::size_t b) {
    std::size_t p = b;
    while (p < s.size() && (std::isalnum(static_cast<unsigned char>(s[p])) || s[p] == '-' || s[p] == '_'))
      ++p;
    if (p == b || !std::isalpha(static_cast<unsigned char>(s[b]))) return std::nullopt;
    const std::size_t colon = firstNonSpace(s, p);
    if (colon >= s.size() || s[colon] != ':') return std::nullopt;
    return std::make_pair(s.substr(b, p - b), colon + 1);
  }

  // ---- symbols ----
  SymbolId symbol(const std::string& name, const FileLoc& where) {
    const auto it = g_.byName.find(name);
    if (it != g_.byName.end()) return it->second;
    Symbol s;
    s.name = name;
    s.turtle = isTurtleSymbol(name);
    s.firstUse = where;
    g_.symbols.push_back(s);
    const auto id = SymbolId(g_.symbols.size() - 1);
    g_.byName.emplace(name, id);
    return id;
  }
  void useArity(SymbolId id, int count, const FileLoc& where) {
    Symbol& s = g_.symbols[id];
    if (s.turtle) {
      if (count > 1) fail(where, cat("'", s.name, "' takes at most 1 parameter, got ", count));
      return;
    }
    if (s.arity < 0) {
      s.arity = count;
      s.firstUse = where;
    } else if (s.arity != count) {
      fail(where, cat("wrong parameter count: '", s.name, "' has ", s.arity,
                      s.arity == 1 ? " parameter" : " parameters", " (first used so at ", s.firstUse.str(),
                      "), got ", count));
    }
  }

  void declareModules(const Line& l, std::size_t from) {
    std::size_t p = firstNonSpace(l.text, from);
    while (p < l.text.size()) {
      std::size_t e = p;
      while (e < l.text.size() && !std::isspace(static_cast<unsigned char>(l.text[e])) && l.text[e] != ',')
        ++e;
      const std::string name = l.text.substr(p, e - p);
      for (char c : name)
        if (c == '(' || c == ')' || c == '[' || c == ']')
          fail(at(l, p), cat("module name '", name, "' may not contain brackets or parentheses"));
      if (name.size() > kMaxModuleName)
        fail(at(l, p), cat("module name longer than ", kMaxModuleName, " characters"));
      if (!name.empty()) {
        symbol(name, at(l, p));
        if (declare(name)) g_.multiLetter.push_back(name);
      }
      p = e;
      while (p < l.text.size() && (std::isspace(static_cast<unsigned char>(l.text[p])) || l.text[p] == ','))
        ++p;
    }
  }

  // Declared names as a trie (edges keyed by node * 256 + byte), so the
  // tokeniser finds the longest declared name at a position in at most
  // kMaxModuleName steps, however many names there are.
  bool declare(const std::string& name) {
    std::uint32_t node = 0;
    for (const char c : name) {
      const auto [it, added] = trieEdges_.try_emplace(
          std::uint64_t{node} * 256 + static_cast<unsigned char>(c), std::uint32_t(trieEnds_.size()));
      if (added) trieEnds_.push_back(false);
      node = it->second;
    }
    if (trieEnds_[node]) return false;
    trieEnds_[node] = true;
    return true;
  }
  // Length of the longest declared name that starts at s[p] and ends by e (0: none).
  std::size_t longestDeclared(const std::string& s, std::size_t p, std::size_t e) const {
    std::uint32_t node = 0;
    std::size_t best = 0;
    for (std::size_t k = p; k < e && k - p < kMaxModuleName; ++k) {
      const auto it = trieEdges_.find(std::uint64_t{node} * 256 + static_cast<unsigned char>(s[k]));
      if (it == trieEdges_.end()) break;
      node = it->second;
      if (trieEnds_[node]) best = k + 1 - p;
    }
    return best;
  }

  // ---- module strings ----
  struct RawModule {
    std::string name;
    std::size_t pos;
    std::vector<std::pair<std::size_t, std::size_t>> args;  // [begin, end) of each argument
  };

  // Tokenises s[b, e): modules with optional parenthesised argument lists.
  std::vector<RawModule> modules(const Line& l, std::size_t b, std::size_t e, bool pattern) {
    std::vector<RawModule> out;
    const std::string& s = l.text;
    std::size_t p = b;
    while (true) {
      p = firstNonSpace(s, p);
      if (p >= e) break;
      RawModule m;
      m.pos = p;
      if (const std::size_t length = longestDeclared(s, p, e)) m.name = s.substr(p, length);
      if (m.name.empty()) {
        const char c = s[p];
        if (c == '(' || c == ')' || c == ',')
          fail(at(l, p), cat("unexpected '", c, "' (expected a module name)"));
        if (pattern && (c == '<' || c == '>' || c == ':'))
          fail(at(l, p), cat("unexpected '", c, "' in a pattern"));
        if (static_cast<unsigned char>(c) >= 128)
          fail(at(l, p), "module names are ASCII (declare longer names with 'module:')");
        m.name = std::string(1, c);
      }
      p += m.name.size();
      const std::size_t q = firstNonSpace(s, p);
      if (q < e && s[q] == '(') {
        int depth = 0;
        std::size_t argStart = q + 1;
        std::size_t r = q;
        for (; r < e; ++r) {
          if (s[r] == '(') ++depth;
          if (s[r] == ')' && --depth == 0) break;
          if (s[r] == ',' && depth == 1) {
            m.args.push_back({argStart, r});
            argStart = r + 1;
          }
        }
        if (r >= e) fail(at(l, q), cat("expected ')' to close the parameters of '", m.name, "'"));
        if (firstNonSpace(s, argStart) >= r && m.args.empty())
          fail(at(l, q), cat("empty parameter list: write '", m.name, "' without parentheses"));
        m.args.push_back({argStart, r});
        for (const auto& [ab, ae] : m.args)
          if (firstNonSpace(s, ab) >= ae) fail(at(l, ab), "expected a parameter");
        p = r + 1;
      }
      out.push_back(std::move(m));
    }
    return out;
  }

  std::vector<ModuleTemplate> templates(const Line& l, std::size_t b, std::size_t e,
                                        const ExpressionScope& scope, const char* what) {
    std::vector<ModuleTemplate> out;
    std::vector<FileLoc> open;  // unclosed '[' positions
    for (RawModule& m : modules(l, b, e, false)) {
      ModuleTemplate t;
      t.where = at(l, m.pos);
      t.symbol = symbol(m.name, t.where);
      for (const auto& [ab, ae] : m.args)
        t.params.push_back(compileExpression(l.text, ab, ae, FileLoc{g_.file, l.number, 1}, scope));
      useArity(t.symbol, int(t.params.size()), t.where);
      if (t.symbol == g_.bracketOpen) open.push_back(t.where);
      if (t.symbol == g_.bracketClose) {
        if (open.empty()) fail(t.where, cat("unbalanced brackets: ']' without '[' in the ", what));
        open.pop_back();
      }
      out.push_back(std::move(t));
    }
    if (!open.empty())
      fail(open.back(), cat("unbalanced brackets: ", open.size(), " '[' not closed in the ", what));
    return out;
  }

  PatternModule pattern(const Line& l, const RawModule& m, std::vector<std::string>& names) {
    PatternModule p;
    p.where = at(l, m.pos);
    p.symbol = symbol(m.name, p.where);
    for (const auto& [ab, ae] : m.args) {
      const std::size_t nb = firstNonSpace(l.text, ab), ne = trimEnd(l.text, ae);
      const std::string name = l.text.substr(nb, ne - nb);
      bool ok = !name.empty() && (std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_');
      for (char c : name) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
      if (!ok) fail(at(l, nb), cat("expected a parameter name, got '", name, "'"));
      if (std::find(names.begin(), names.end(), name) != names.end())
        fail(at(l, nb), cat("parameter '", name, "' is bound twice in this rule"));
      for (const auto& d : g_.defines)
        if (d.first == name) fail(at(l, nb), cat("parameter '", name, "' hides the define of the same name"));
      names.push_back(name);
      p.names.push_back(name);
    }
    useArity(p.symbol, int(p.names.size()), p.where);
    return p;
  }

  // ---- lines ----
  void parseLine(const Line& l) {
    const std::string& s = l.text;
    const std::size_t b = firstNonSpace(s, 0);
    const std::size_t arrow = findArrow(s);
    const auto key = keyAt(s, b);
    if (key && (key->first == "interpret" || key->first == "homomorphism" || key->first == "decomposition" ||
                key->first == "productions")) {
      const Section previous = section_;
      section_ = key->first == "productions"     ? Section::kProductions
                 : key->first == "decomposition" ? Section::kDecomposition
                                                 : Section::kInterpretation;
      const std::size_t rest = firstNonSpace(s, key->second);
      if (arrow != std::string::npos && arrow > key->second) {
        // One-line form "interpret: X -> F+F": this rule only.
        parseRule(l, rest);
        section_ = previous;
        return;
      }
      if (rest < s.size()) {
        // "decomposition: depth 16"
        std::istringstream in(s.substr(rest));
        std::string word;
        long depth = 0;
        if (!(in >> word) || (word != "depth" && word != "maxdepth") || !(in >> depth) || depth < 1 ||
            depth > 100000)
          fail(at(l, rest), cat("expected 'depth N' (1 … 100000) after '", key->first, ":'"));
        (section_ == Section::kDecomposition ? g_.decompositionDepth : g_.interpretationDepth) = int(depth);
      }
      return;
    }
    if (key && arrow == std::string::npos) return setting(l, key->first, key->second);
    if (arrow != std::string::npos) return parseRule(l, b);
    if (key) return setting(l, key->first, key->second);
    fail(at(l, b), "expected 'key: value' or a rule 'predecessor -> successor'");
  }

  static std::size_t findArrow(const std::string& s) {
    int depth = 0;
    for (std::size_t i = 0; i + 1 < s.size(); ++i) {
      if (s[i] == '(') ++depth;
      if (s[i] == ')') --depth;
      if (depth == 0 && s[i] == '-' && s[i + 1] == '>') return i;
    }
    const std::size_t unicode = s.find("\xE2\x86\x92");  // →
    return unicode;
  }

  double number(const Line& l, std::size_t from, const char* what) {
    const std::size_t b = firstNonSpace(l.text, from), e = trimEnd(l.text, l.text.size());
    if (b >= e) fail(at(l, from), cat("expected a number for '", what, "'"));
    ExpressionScope scope{nullptr, &g_.defines};
    const Expression ex = compileExpression(l.text, b, e, FileLoc{g_.file, l.number, 1}, scope);
    if (!ex.isConstant()) fail(at(l, b), cat("'", what, "' must be a constant"));
    return ex.constantValue();
  }

  void setting(const Line& l, const std::string& key, std::size_t from) {
    const std::size_t b = firstNonSpace(l.text, from), e = trimEnd(l.text, l.text.size());
    if (key == "axiom") {
      if (sawAxiom_) fail(at(l, 0), "a second 'axiom:' line");
      sawAxiom_ = true;
      ExpressionScope scope{nullptr, &g_.defines};
      g_.axiom = templates(l, b, e, scope, "axiom");
      if (g_.axiom.empty()) fail(at(l, from), "the axiom is empty");
    } else if (key == "iterations" || key == "n") {
      const double v = number(l, from, "iterations");
      if (!(v >= 0 && v <= kMaxIterations && v == std::floor(v)))
        fail(at(l, b), cat("iterations must be an integer in [0, ", kMaxIterations, "]"));
      g_.iterations = int(v);
    } else if (key == "angle") {
      g_.angle = number(l, from, "angle");
    } else if (key == "seed") {
      const std::string text = l.text.substr(b, e - b);
      char* end = nullptr;
      errno = 0;
      const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
      if (text.empty() || *end != '\0' || errno == ERANGE || text[0] == '-')
        fail(at(l, b), "seed must be an unsigned 64-bit integer");
      g_.seed = v;
    } else if (key == "define") {
      const std::size_t eq = l.text.find('=', b);
      if (eq == std::string::npos) fail(at(l, b), "expected 'define: NAME = VALUE'");
      const std::size_t ne = trimEnd(l.text, eq);
      const std::string name = l.text.substr(b, ne - b);
      bool ok = !name.empty() && std::isalpha(static_cast<unsigned char>(name[0]));
      for (char c : name) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
      if (!ok) fail(at(l, b), cat("'", name, "' is not a valid name (letters, digits, _)"));
      g_.defines.emplace_back(name, number(l, eq + 1, name.c_str()));
    } else if (key == "module" || key == "modules") {
      // declared in the first pass
    } else if (key == "ignore") {
      for (RawModule& m : modules(l, b, e, true)) {
        if (!m.args.empty()) fail(at(l, m.pos), "ignore lists module names without parameters");
        ignoreList_.push_back({m.name, at(l, m.pos)});
      }
    } else if (key == "color" || key == "colour") {
      // color: INDEX R G B — repeatable, one key per index.
      std::size_t i = b;
      while (i < e && std::isdigit(static_cast<unsigned char>(l.text[i]))) ++i;
      if (i == b || i - b > 3 || std::stoi(l.text.substr(b, i - b)) > 255)
        fail(at(l, b), "expected 'color: INDEX R G B' with INDEX 0 … 255 and R G B in 0 … 1");
      g_.settings[cat("color ", std::stoi(l.text.substr(b, i - b)))] = {l.text.substr(i, e - i), at(l, i)};
    } else if (kSettingKeys.count(key)) {
      g_.settings[key] = {l.text.substr(b, e - b), at(l, b)};
    } else {
      fail(at(l, 0), cat("unknown setting '", key, "'", didYouMean(key)));
    }
  }

  void parseRule(const Line& l, std::size_t b) {
    const std::string& s = l.text;
    const std::size_t arrow = findArrow(s);
    const bool unicodeArrow = s.compare(arrow, 3, "\xE2\x86\x92") == 0;
    std::size_t succ = arrow + (unicodeArrow ? 3 : 2);
    Rule r;
    r.where = at(l, b);
    r.section = section_;
    r.text = s.substr(b, trimEnd(s, s.size()) - b);
    // Left side: [lc <] pred [> rc] [: condition]
    std::size_t lhsEnd = trimEnd(s, arrow);
    if (lhsEnd <= b) fail(at(l, b), "expected a predecessor before '->'");
    std::size_t colon = std::string::npos, lt = std::string::npos, gt = std::string::npos;
    int depth = 0;
    for (std::size_t i = b; i < lhsEnd; ++i) {
      if (s[i] == '(') ++depth;
      if (s[i] == ')') --depth;
      if (depth != 0) continue;
      if (s[i] == ':' && colon == std::string::npos) colon = i;
      if (colon == std::string::npos && s[i] == '<' && lt == std::string::npos) lt = i;
      if (colon == std::string::npos && s[i] == '>' && gt == std::string::npos) gt = i;
    }
    const std::size_t patEnd = colon != std::string::npos ? trimEnd(s, colon) : lhsEnd;
    std::vector<std::string> names;
    const std::size_t predBegin = lt != std::string::npos ? lt + 1 : b;
    const std::size_t predEnd = gt != std::string::npos ? gt : patEnd;
    if (gt != std::string::npos && lt != std::string::npos && gt < lt)
      fail(at(l, gt), "'>' before '<' in the context");
    auto pred = modules(l, predBegin, predEnd, true);
    if (pred.size() != 1)
      fail(at(l, predBegin), pred.empty()
                                 ? "expected a predecessor module"
                                 : "the predecessor is one module (put others in '<' or '>' contexts)");
    r.predecessor = pattern(l, pred[0], names);
    auto contextOf = [&](std::size_t cb, std::size_t ce) {
      std::vector<PatternModule> out;
      const std::size_t nb = firstNonSpace(s, cb), ne = trimEnd(s, ce);
      if (ne == nb + 1 && s[nb] == '*') return out;  // ABOP's "any"
      if (nb >= ne) fail(at(l, cb), "expected context modules (or '*')");
      for (RawModule& m : modules(l, cb, ce, true)) out.push_back(pattern(l, m, names));
      return out;
    };
    if (lt != std::string::npos) r.left = contextOf(b, lt);
    if (gt != std::string::npos) r.right = contextOf(gt + 1, patEnd);
    if (r.contextual() && section_ != Section::kProductions)
      fail(at(l, b), "context-sensitive rules are allowed only in productions");
    // Bound parameters: predecessor, then left, then right (rule order).
    std::vector<std::string> ordered = r.predecessor.names;
    for (const auto& m : r.left) ordered.insert(ordered.end(), m.names.begin(), m.names.end());
    for (const auto& m : r.right) ordered.insert(ordered.end(), m.names.begin(), m.names.end());
    r.boundParams = int(ordered.size());
    ExpressionScope scope{&ordered, &g_.defines};
    if (colon != std::string::npos) {
      const std::size_t cb = firstNonSpace(s, colon + 1), ce = lhsEnd;
      if (cb >= ce) fail(at(l, colon + 1), "expected a condition after ':' (or '*')");
      if (!(ce == cb + 1 && s[cb] == '*'))
        r.condition = compileExpression(s, cb, ce, FileLoc{g_.file, l.number, 1}, scope);
    }
    // Weight: ->(w)
    std::size_t p = firstNonSpace(s, succ);
    if (p < s.size() && s[p] == '(') {
      int d = 0;
      std::size_t q = p;
      for (; q < s.size(); ++q) {
        if (s[q] == '(') ++d;
        if (s[q] == ')' && --d == 0) break;
      }
      if (q >= s.size()) fail(at(l, p), "expected ')' after the rule's weight");
      const Expression w = compileExpression(s, p + 1, q, FileLoc{g_.file, l.number, 1}, scope);
      if (!w.isConstant()) fail(at(l, p + 1), "a rule's weight must be a constant");
      if (!(w.constantValue() > 0))
        fail(at(l, p + 1), cat("non-positive weight ", shortest(w.constantValue())));
      r.weight = w.constantValue();
      succ = q + 1;
    }
    r.successor = templates(l, succ, trimEnd(s, s.size()), scope, "successor");
    g_.rules.push_back(std::move(r));
  }

  // Context patterns and ignore lists may only name modules that exist.
  void checkUnknownSymbols() {
    std::vector<bool> occurs(g_.symbols.size(), false);
    for (const auto& m : g_.axiom) occurs[m.symbol] = true;
    for (const Rule& r : g_.rules) {
      occurs[r.predecessor.symbol] = true;
      for (const auto& m : r.successor) occurs[m.symbol] = true;
    }
    for (const std::string& name : g_.multiLetter) occurs[*g_.find(name)] = true;
    for (const Rule& r : g_.rules)
      for (const auto* ctx : {&r.left, &r.right})
        for (const auto& m : *ctx)
          if (!occurs[m.symbol])
            fail(m.where, cat("unknown module '", g_.name(m.symbol),
                              "' in a context (it occurs in no axiom or rule)"));
    g_.ignored.assign(g_.symbols.size() + 1, false);
    for (const auto& [name, where] : ignoreList_) {
      const auto id = g_.find(name);
      if (!id || !occurs[*id]) fail(where, cat("unknown module '", name, "' in 'ignore:'"));
      if (*id == g_.bracketOpen || *id == g_.bracketClose) fail(where, "brackets cannot be ignored");
      g_.ignored[*id] = true;
    }
    g_.ignored.resize(g_.symbols.size());
  }

  std::string_view text_;
  Grammar g_;
  std::vector<Line> lines_;
  int lastLine_ = 0;
  bool sawAxiom_ = false;
  Section section_ = Section::kProductions;
  std::vector<std::pair<std::string, FileLoc>> ignoreList_;
};

}  // namespace

bool isTurtleSymbol(std::string_view name) {
  return name.size() == 1 && std::string_view(kTurtleSymbols).find(name[0]) != std::string_view::npos;
}

std::optional<SymbolId> Grammar::find(std::string_view name) const {
  const auto it = byName.find(name);
  if (it == byName.end()) return std::nullopt;
  return it->second;
}

bool Grammar::hasParameters() const {
  for (const auto& m : axiom)
    if (!m.params.empty()) return true;
  for (const Rule& r : rules) {
    if (!r.predecessor.names.empty()) return true;
    for (const auto& m : r.successor)
      if (!m.params.empty()) return true;
  }
  return false;
}

Grammar parseGrammar(std::string_view text, const std::string& file) {
  // Parsing costs about 150 bytes and 2 µs per module written in the file;
  // past this size a grammar is generated, not written, and its string is
  // better made by a rule.
  if (text.size() > kMaxGrammarBytes)
    throw Error(ErrorKind::kInput, FileLoc{file, 0, 0},
                cat("grammar file of ", formatBytes(text.size()), " is larger than the ",
                    formatBytes(kMaxGrammarBytes), " grammar files may have"));
  checkMemory(mulSat(text.size(), 160), cat(file, ": parsing the grammar"));
  checkTextInput(text, file);
  return Parser(text, file).run();
}

Grammar loadGrammar(const std::string& path) { return parseGrammar(readInputFile(path), path); }

}  // namespace proc::lsystem
