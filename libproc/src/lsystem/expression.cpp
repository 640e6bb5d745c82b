#include "proc/lsystem/expression.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>

#include "proc/core/format.hpp"
#include "proc/core/rng.hpp"

namespace proc::lsystem {

namespace {

using Op = Expression::Op;
constexpr double kDegree = 0.017453292519943295;
constexpr std::uint64_t kRandLevel = 0x4C53524E;  // "LSRN"

struct Function {
  const char* name;
  Op op;
  int arity;
};
constexpr Function kFunctions[] = {
    {"sin", Op::kSin, 1},      {"cos", Op::kCos, 1},   {"tan", Op::kTan, 1},     {"asin", Op::kAsin, 1},
    {"acos", Op::kAcos, 1},    {"atan", Op::kAtan, 1}, {"atan2", Op::kAtan2, 2}, {"sqrt", Op::kSqrt, 1},
    {"exp", Op::kExp, 1},      {"log", Op::kLog, 1},   {"abs", Op::kAbs, 1},     {"floor", Op::kFloor, 1},
    {"ceil", Op::kCeil, 1},    {"min", Op::kMin, 2},   {"max", Op::kMax, 2},     {"rand", Op::kRand0, 0},
    {"nrand", Op::kNrand0, 0},
};

// Pratt parser emitting bytecode; constants are folded as they are emitted.
class Compiler {
 public:
  Compiler(const std::string& text, std::size_t begin, std::size_t end, const FileLoc& lineStart,
           const ExpressionScope& scope)
      : s_(text), pos_(begin), end_(end), line_(lineStart), scope_(scope) {}

  Expression run() {
    out_.where_ = locAt(pos_);
    skip();
    if (pos_ >= end_) fail(pos_, "expected an expression");
    parse(0);
    skip();
    if (pos_ < end_) fail(pos_, cat("unexpected '", s_[pos_], "' after the expression"));
    return std::move(out_);
  }

 private:
  FileLoc locAt(std::size_t p) const { return FileLoc{line_.file, line_.line, line_.column + int(p)}; }
  [[noreturn]] void fail(std::size_t p, const std::string& message) const {
    throw Error(ErrorKind::kInput, locAt(p), message);
  }
  void skip() {
    while (pos_ < end_ && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  bool accept(const char* tok) {
    skip();
    const std::size_t n = std::char_traits<char>::length(tok);
    if (pos_ + n <= end_ && s_.compare(pos_, n, tok) == 0) {
      pos_ += n;
      return true;
    }
    return false;
  }

  void emit(Op op, std::uint32_t index, std::size_t at, int stackDelta) {
    out_.code_.push_back({op, index});
    out_.opLocations_.push_back(locAt(at));
    depth_ += stackDelta;
    out_.maxStack_ = std::max(out_.maxStack_, depth_);
    fold();
  }
  void emitConst(double v, std::size_t at) {
    out_.constants_.push_back(v);
    emit(Op::kConst, std::uint32_t(out_.constants_.size() - 1), at, 1);
  }
  // Fold an operator whose operands are all constants (never rand).
  void fold() {
    auto& c = out_.code_;
    const Op op = c.back().op;
    const int arity =
        op == Op::kNeg || op == Op::kNot || (op >= Op::kSin && op <= Op::kCeil && op != Op::kAtan2) ? 1
        : (op >= Op::kAdd && op <= Op::kOr) || op == Op::kAtan2 || op == Op::kMin || op == Op::kMax ? 2
                                                                                                    : 0;
    if (arity == 0 || c.size() < std::size_t(arity + 1)) return;
    for (int a = 1; a <= arity; ++a)
      if (c[c.size() - 1 - std::size_t(a)].op != Op::kConst) return;
    Expression tmp;
    // Only the operands' constants: copying the whole table made a long
    // expression quadratic.
    tmp.code_.assign(c.end() - arity - 1, c.end());
    for (Expression::Instr& in : tmp.code_)
      if (in.op == Op::kConst) {
        tmp.constants_.push_back(out_.constants_[in.index]);
        in.index = std::uint32_t(tmp.constants_.size() - 1);
      }
    tmp.opLocations_.assign(out_.opLocations_.end() - arity - 1, out_.opLocations_.end());
    tmp.maxStack_ = 4;
    const double v = tmp.evaluate(nullptr, RandomSource{});  // throws at the operator on 1/0
    c.resize(c.size() - std::size_t(arity) - 1);
    out_.opLocations_.resize(c.size());
    depth_ -= arity + 1;
    emitConst(v, pos_);
  }

  static int precedence(const std::string& op) {
    if (op == "||") return 1;
    if (op == "&&") return 2;
    if (op == "==" || op == "!=") return 3;
    if (op == "<" || op == "<=" || op == ">" || op == ">=") return 4;
    if (op == "+" || op == "-") return 5;
    if (op == "*" || op == "/") return 6;
    if (op == "^") return 8;
    return -1;
  }

  std::string peekOperator() {
    skip();
    if (pos_ >= end_) return {};
    for (const char* op : {"||", "&&", "==", "!=", "<=", ">=", "<", ">", "+", "-", "*", "/", "^"}) {
      const std::size_t n = std::char_traits<char>::length(op);
      if (pos_ + n <= end_ && s_.compare(pos_, n, op) == 0) return op;
    }
    return {};
  }

  // Every recursion of the parser goes through nested(): `at` is the
  // construct that opens the level ('(', a unary operator, the operator of a
  // right operand, a function name), named in the error at the limit.
  void nested(std::size_t at, int minPrec) {
    if (nesting_ >= kMaxExpressionNesting)
      fail(at, cat("expression nested deeper than ", kMaxExpressionNesting, " levels"));
    ++nesting_;
    parse(minPrec);
    --nesting_;
  }

  void parse(int minPrec) {
    unary();
    for (;;) {
      const std::string op = peekOperator();
      const int prec = precedence(op);
      if (prec < 0 || prec < minPrec) return;
      const std::size_t at = pos_;
      pos_ += op.size();
      nested(at, op == "^" ? prec : prec + 1);  // ^ is right-associative
      static const std::pair<const char*, Op> kOps[] = {
          {"||", Op::kOr}, {"&&", Op::kAnd}, {"==", Op::kEq}, {"!=", Op::kNe}, {"<=", Op::kLe},
          {">=", Op::kGe}, {"<", Op::kLt},   {">", Op::kGt},  {"+", Op::kAdd}, {"-", Op::kSub},
          {"*", Op::kMul}, {"/", Op::kDiv},  {"^", Op::kPow}};
      for (const auto& [name, code] : kOps)
        if (op == name) emit(code, 0, at, -1);
    }
  }

  void unary() {
    skip();
    const std::size_t at = pos_;
    // Unary operators bind looser than ^: -2^2 = -(2^2) = -4.
    if (accept("-")) {
      nested(at, 7);
      emit(Op::kNeg, 0, at, 0);
      return;
    }
    if (accept("+")) return nested(at, 7);
    if (accept("!")) {
      nested(at, 7);
      emit(Op::kNot, 0, at, 0);
      return;
    }
    primary();
  }

  void primary() {
    skip();
    const std::size_t at = pos_;
    if (pos_ >= end_) fail(pos_, "expected a number, a name or '('");
    const char c = s_[pos_];
    if (c == '(') {
      ++pos_;
      nested(at, 0);
      if (!accept(")")) fail(pos_, "expected ')'");
      return;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
      // Copy only what strtod may read (digits, letters of hex and exponents,
      // '.', a sign after an exponent letter), not the rest of the line.
      std::size_t q = pos_;
      while (q < end_ && (std::isalnum(static_cast<unsigned char>(s_[q])) || s_[q] == '.' ||
                          ((s_[q] == '+' || s_[q] == '-') && q > pos_ &&
                           (s_[q - 1] == 'e' || s_[q - 1] == 'E' || s_[q - 1] == 'p' || s_[q - 1] == 'P'))))
        ++q;
      const std::string rest = s_.substr(pos_, q - pos_);
      char* stop = nullptr;
      const double v = std::strtod(rest.c_str(), &stop);
      if (stop == rest.c_str()) fail(pos_, "expected a number");
      pos_ += std::size_t(stop - rest.c_str());
      if (!std::isfinite(v)) fail(at, "number out of range");
      emitConst(v, at);
      return;
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      std::size_t p = pos_;
      while (p < end_ && (std::isalnum(static_cast<unsigned char>(s_[p])) || s_[p] == '_')) ++p;
      const std::string name = s_.substr(pos_, p - pos_);
      pos_ = p;
      skip();
      if (pos_ < end_ && s_[pos_] == '(') return call(name, at);
      if (scope_.parameters)
        for (std::size_t i = 0; i < scope_.parameters->size(); ++i)
          if ((*scope_.parameters)[i] == name) return emit(Op::kParam, std::uint32_t(i), at, 1);
      if (scope_.defines)
        for (auto it = scope_.defines->rbegin(); it != scope_.defines->rend(); ++it)
          if (it->first == name) return emitConst(it->second, at);
      fail(at, cat("undefined name '", name, "' (not a parameter of this rule or a define)"));
    }
    fail(at, cat("unexpected '", c, "' (expected a number, a name or '(')"));
  }

  void call(const std::string& name, std::size_t at) {
    ++pos_;  // '('
    int args = 0;
    skip();
    if (!accept(")")) {
      for (;;) {
        nested(at, 0);
        ++args;
        if (accept(")")) break;
        if (!accept(",")) fail(pos_, cat("expected ',' or ')' in the arguments of ", name));
      }
    }
    for (const Function& f : kFunctions) {
      if (name != f.name) continue;
      Op op = f.op;
      int arity = f.arity;
      if ((op == Op::kRand0 || op == Op::kNrand0) && args == 2) {
        op = op == Op::kRand0 ? Op::kRand2 : Op::kNrand2;
        arity = 2;
      }
      if (args != arity)
        fail(at, cat(name, " takes ", arity, arity == 1 ? " argument" : " arguments", ", got ", args,
                     (op == Op::kRand0 || op == Op::kNrand0) ? " (use 0 or 2)" : ""));
      const bool random = op == Op::kRand0 || op == Op::kRand2 || op == Op::kNrand0 || op == Op::kNrand2;
      if (random) {
        // Never folded: random draws depend on the module.
        out_.code_.push_back({op, 0});
        out_.opLocations_.push_back(locAt(at));
        depth_ += 1 - arity;
        out_.maxStack_ = std::max(out_.maxStack_, depth_);
      } else {
        emit(op, 0, at, 1 - arity);
      }
      return;
    }
    fail(at, cat("unknown function '", name, "'"));
  }

  const std::string& s_;
  std::size_t pos_, end_;
  FileLoc line_;
  ExpressionScope scope_;
  Expression out_;
  int depth_ = 0;    // pending values of the compiled code
  int nesting_ = 0;  // recursion depth of the parser
};

[[noreturn]] void runtimeError(const Expression& e, std::size_t pc, const std::string& what) {
  throw Error(ErrorKind::kInput, pc < e.opLocations_.size() ? e.opLocations_[pc] : e.where_, what);
}

}  // namespace

Expression Expression::constant(double value) {
  Expression e;
  e.constants_.push_back(value);
  e.code_.push_back({Op::kConst, 0});
  e.opLocations_.push_back({});
  e.maxStack_ = 1;
  return e;
}

bool Expression::usesRandom() const {
  for (const Instr& i : code_)
    if (i.op == Op::kRand0 || i.op == Op::kRand2 || i.op == Op::kNrand0 || i.op == Op::kNrand2) return true;
  return false;
}

double Expression::evaluate(const double* params, const RandomSource& random) const {
  double stack[64];
  int sp = 0;
  auto draw = [&]() {
    const std::uint32_t n = random.draws++;
    return rng::hash(random.seed, random.position, std::int64_t(random.step), kRandLevel + n);
  };
  for (std::size_t pc = 0; pc < code_.size(); ++pc) {
    const Instr in = code_[pc];
    switch (in.op) {
      case Op::kConst: stack[sp++] = constants_[in.index]; break;
      case Op::kParam: stack[sp++] = params[in.index]; break;
      case Op::kAdd: --sp, stack[sp - 1] += stack[sp]; break;
      case Op::kSub: --sp, stack[sp - 1] -= stack[sp]; break;
      case Op::kMul: --sp, stack[sp - 1] *= stack[sp]; break;
      case Op::kDiv:
        --sp;
        if (stack[sp] == 0) runtimeError(*this, pc, "division by zero");
        stack[sp - 1] /= stack[sp];
        break;
      case Op::kPow: --sp, stack[sp - 1] = std::pow(stack[sp - 1], stack[sp]); break;
      case Op::kNeg: stack[sp - 1] = -stack[sp - 1]; break;
      case Op::kNot: stack[sp - 1] = stack[sp - 1] == 0 ? 1 : 0; break;
      case Op::kLt: --sp, stack[sp - 1] = stack[sp - 1] < stack[sp]; break;
      case Op::kLe: --sp, stack[sp - 1] = stack[sp - 1] <= stack[sp]; break;
      case Op::kGt: --sp, stack[sp - 1] = stack[sp - 1] > stack[sp]; break;
      case Op::kGe: --sp, stack[sp - 1] = stack[sp - 1] >= stack[sp]; break;
      case Op::kEq: --sp, stack[sp - 1] = stack[sp - 1] == stack[sp]; break;
      case Op::kNe: --sp, stack[sp - 1] = stack[sp - 1] != stack[sp]; break;
      case Op::kAnd: --sp, stack[sp - 1] = (stack[sp - 1] != 0 && stack[sp] != 0); break;
      case Op::kOr: --sp, stack[sp - 1] = (stack[sp - 1] != 0 || stack[sp] != 0); break;
      case Op::kSin: stack[sp - 1] = std::sin(stack[sp - 1] * kDegree); break;
      case Op::kCos: stack[sp - 1] = std::cos(stack[sp - 1] * kDegree); break;
      case Op::kTan: stack[sp - 1] = std::tan(stack[sp - 1] * kDegree); break;
      case Op::kAsin: stack[sp - 1] = std::asin(stack[sp - 1]) / kDegree; break;
      case Op::kAcos: stack[sp - 1] = std::acos(stack[sp - 1]) / kDegree; break;
      case Op::kAtan: stack[sp - 1] = std::atan(stack[sp - 1]) / kDegree; break;
      case Op::kAtan2: --sp, stack[sp - 1] = std::atan2(stack[sp - 1], stack[sp]) / kDegree; break;
      case Op::kSqrt: stack[sp - 1] = std::sqrt(stack[sp - 1]); break;
      case Op::kExp: stack[sp - 1] = std::exp(stack[sp - 1]); break;
      case Op::kLog: stack[sp - 1] = std::log(stack[sp - 1]); break;
      case Op::kAbs: stack[sp - 1] = std::fabs(stack[sp - 1]); break;
      case Op::kFloor: stack[sp - 1] = std::floor(stack[sp - 1]); break;
      case Op::kCeil: stack[sp - 1] = std::ceil(stack[sp - 1]); break;
      case Op::kMin: --sp, stack[sp - 1] = std::min(stack[sp - 1], stack[sp]); break;
      case Op::kMax: --sp, stack[sp - 1] = std::max(stack[sp - 1], stack[sp]); break;
      case Op::kRand0: stack[sp++] = rng::toUniform(draw()); break;
      case Op::kRand2: {
        --sp;
        const double lo = stack[sp - 1], hi = stack[sp];
        stack[sp - 1] = lo + (hi - lo) * rng::toUniform(draw());
        break;
      }
      case Op::kNrand0: stack[sp++] = rng::gaussianFromHash(draw()); break;
      case Op::kNrand2: {
        --sp;
        stack[sp - 1] = stack[sp - 1] + stack[sp] * rng::gaussianFromHash(draw());
        break;
      }
    }
  }
  const double v = stack[0];
  // Named at the last operator: the one that overflowed (while folding
  // constants, `code_` is that operator and its operands, and where_ is unset).
  if (!std::isfinite(v)) runtimeError(*this, code_.size() - 1, cat("expression gives ", shortest(v)));
  return v;
}

void Expression::classify() {
  shape_ = Shape::kGeneral;
  if (code_.size() == 3 && code_[0].op == Op::kParam && code_[1].op == Op::kConst) {
    const Op op = code_[2].op;
    if ((op >= Op::kAdd && op <= Op::kDiv) || (op >= Op::kLt && op <= Op::kNe)) {
      shape_ = Shape::kParamConst;
      fastOp_ = op;
      fastParam_ = code_[0].index;
      fastConst_ = constants_[code_[1].index];
    }
  }
}

Expression compileExpression(const std::string& text, std::size_t begin, std::size_t end,
                             const FileLoc& lineStart, const ExpressionScope& scope) {
  Expression e = Compiler(text, begin, end, lineStart, scope).run();
  e.classify();
  // The stack the final (folded) code needs: 2^2^…^2 parks every operand
  // while compiling but folds to one constant.
  int depth = 0;
  e.maxStack_ = 0;
  for (const Expression::Instr& in : e.code_) {
    const Op op = in.op;
    if (op == Op::kConst || op == Op::kParam || op == Op::kRand0 || op == Op::kNrand0)
      ++depth;
    else if ((op >= Op::kAdd && op <= Op::kPow) || (op >= Op::kLt && op <= Op::kOr) || op == Op::kAtan2 ||
             op == Op::kMin || op == Op::kMax || op == Op::kRand2 || op == Op::kNrand2)
      --depth;
    e.maxStack_ = std::max(e.maxStack_, depth);
  }
  if (e.maxStack_ > 64)
    throw Error(ErrorKind::kInput, e.where_, "expression too deeply nested (more than 64 pending values)");
  return e;
}

}  // namespace proc::lsystem
