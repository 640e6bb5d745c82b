// Arithmetic expressions of L-system grammars, compiled once to a small
// stack bytecode and evaluated per module without re-parsing.
//
// Grammar: double values; + − * / ^ (power, right-associative), comparisons
// < <= > >= == != (1 or 0), && || ! (non-zero is true), unary minus,
// parentheses; functions sin cos tan asin acos atan atan2 sqrt exp log abs
// floor ceil min max (trigonometry in degrees, as ABOP's angles), and
// rand() ∈ [0, 1), rand(a, b) ∈ [a, b), nrand() ~ N(0, 1), nrand(m, s) ~
// N(m, s²), drawn from the counter-based RNG of (seed, step, module
// position, draw index) — the same on every machine. Names are the rule's
// formal parameters or `define:` constants (folded at compile time).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "proc/core/error.hpp"

namespace proc::lsystem {

/// Where an expression's random draws come from.
struct RandomSource {
  std::uint64_t seed = 0;
  std::uint64_t step = 0;
  std::int64_t position = 0;
  mutable std::uint32_t draws = 0;  ///< advanced by every rand/nrand
};

class Expression {
 public:
  // clang-format off
  enum class Op : std::uint8_t {
    kConst, kParam, kAdd, kSub, kMul, kDiv, kPow, kNeg, kNot, kLt, kLe, kGt, kGe, kEq, kNe, kAnd, kOr,
    kSin, kCos, kTan, kAsin, kAcos, kAtan, kAtan2, kSqrt, kExp, kLog, kAbs, kFloor, kCeil, kMin, kMax,
    kRand0, kRand2, kNrand0, kNrand2,
  };
  // clang-format on
  struct Instr {
    Op op;
    std::uint32_t index;  ///< constant or parameter index
  };

  /// A constant expression.
  static Expression constant(double value);

  /// Evaluates with `params` bound to the formal parameters. Throws
  /// Error(kInput) at the operator's source location for a division by zero
  /// and for any non-finite result (the caller adds rule and module).
  double evaluate(const double* params, const RandomSource& random) const;

  /// evaluate() with the common shapes inlined: a parameter, a constant, or
  /// "parameter op constant" (s/R, x+1, l >= 0 …).
  double fast(const double* params, const RandomSource& random) const {
    if (shape_ == Shape::kParamConst) {
      const double a = params[fastParam_], b = fastConst_;
      double v;
      switch (fastOp_) {
        case Op::kAdd: v = a + b; break;
        case Op::kSub: v = a - b; break;
        case Op::kMul: v = a * b; break;
        case Op::kDiv:
          if (b == 0) return evaluate(params, random);  // reports the division by zero
          v = a / b;
          break;
        case Op::kLt: return a < b;
        case Op::kLe: return a <= b;
        case Op::kGt: return a > b;
        case Op::kGe: return a >= b;
        case Op::kEq: return a == b;
        case Op::kNe: return a != b;
        default: return evaluate(params, random);  // division (zero check) and the rest
      }
      if (v - v == 0) return v;         // finite
      return evaluate(params, random);  // reports the error
    }
    return evaluate(params, random);
  }

  bool isConstant() const { return code_.size() == 1 && code_[0].op == Op::kConst; }
  /// Parameter index if the expression is just a formal parameter, else −1.
  int asParameter() const {
    return code_.size() == 1 && code_[0].op == Op::kParam ? int(code_[0].index) : -1;
  }
  double constantValue() const { return constants_.at(code_.at(0).index); }
  bool usesRandom() const;
  const FileLoc& location() const { return where_; }

  // Built by the compiler (expression.cpp).
  std::vector<Instr> code_;
  std::vector<double> constants_;
  std::vector<FileLoc> opLocations_;  ///< per instruction, for runtime errors
  FileLoc where_;
  int maxStack_ = 0;
  enum class Shape : std::uint8_t { kGeneral, kParamConst };
  Shape shape_ = Shape::kGeneral;
  Op fastOp_ = Op::kConst;
  std::uint32_t fastParam_ = 0;
  double fastConst_ = 0;
  /// Recognises the fast shapes (called by the compiler).
  void classify();
};

/// How deeply an expression may nest: parentheses, unary operators, the
/// right operand of every binary operator (so `1+(1+(…))` takes two levels a
/// pair, `2^2^…` one a '^'), function arguments — each a level. The parser is
/// recursive; past this an Error(kInput) "expression nested deeper than 256
/// levels" names the construct that opened level 257, instead of the stack
/// overflowing. (Evaluation is iterative; a separate limit of 64 pending
/// values applies to what the compiled code keeps on its stack.)
constexpr int kMaxExpressionNesting = 256;

/// Compiles text[begin, end) of a grammar line. `names` are the formal
/// parameters (index = position); `defines` the constants so far. Errors
/// are Error(kInput) at file:line:col with what was expected.
struct ExpressionScope {
  const std::vector<std::string>* parameters = nullptr;
  const std::vector<std::pair<std::string, double>>* defines = nullptr;
};

Expression compileExpression(const std::string& text, std::size_t begin, std::size_t end,
                             const FileLoc& lineStart, const ExpressionScope& scope);

}  // namespace proc::lsystem
