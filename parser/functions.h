// The functions of the formula language.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "isocloud/ir/op.h"

namespace isocloud::parser {

enum class FunctionKind {
  Operation,  // an IR operation of the same arity
  Variadic,   // min, max: two or more arguments, folded left
  Chebyshev,  // T(n, x) with a constant non-negative integer order n
  Curvature,  // gauss(f), mean(f): the curvature field of f's level surfaces
};

struct Function {
  std::string_view name;
  FunctionKind kind;
  ir::Op op;       // for Operation and Variadic
  int arguments;   // the exact count, or the least for Variadic
  std::string_view summary;
};

const Function* find_function(std::string_view name);
const std::vector<Function>& functions();

// Largest Chebyshev order accepted; derivatives of T_n have about n/2 terms.
inline constexpr int max_chebyshev_order = 1024;

}  // namespace isocloud::parser
