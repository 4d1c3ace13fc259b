// The operations of the expression IR and their static properties.
#pragma once

#include <cstdint>
#include <string_view>

namespace isocloud::ir {

// Every node of a Graph is one of these. The operand count and the meaning of
// Node::n / Node::value for each kind are given by op_info().
enum class Op : std::uint8_t {
  Const,   // value
  Var,     // n = 0, 1, 2 for x, y, z
  Add, Sub, Mul, Div,
  Neg,
  PowInt,  // a^n with an integer n (kept apart from Pow: X^2 of an interval is never negative)
  Pow,     // a^b for a real exponent
  Sqrt, Abs, Sign, Exp, Log,
  Sin, Cos, Tan, Asin, Acos, Atan, Atan2,
  Sinh, Cosh, Tanh,
  Min, Max,
  Cheb,    // T_n(a), the Chebyshev polynomial of the first kind of order n >= 2
};

struct OpInfo {
  std::string_view name;  // the spelling in the formula language (functions) or the operator
  int arity;              // number of node operands: 0, 1 or 2
  bool commutative;       // operands may be stored in canonical order
};

const OpInfo& op_info(Op op);

inline int arity(Op op) { return op_info(op).arity; }

}  // namespace isocloud::ir
