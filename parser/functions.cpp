#include "isocloud/parser/functions.h"

namespace isocloud::parser {

using ir::Op;

const std::vector<Function>& functions() {
  static const std::vector<Function> table = {
      {"sqrt", FunctionKind::Operation, Op::Sqrt, 1, "square root"},
      {"abs", FunctionKind::Operation, Op::Abs, 1, "absolute value"},
      {"sign", FunctionKind::Operation, Op::Sign, 1, "-1, 0 or 1"},
      {"exp", FunctionKind::Operation, Op::Exp, 1, "exponential"},
      {"log", FunctionKind::Operation, Op::Log, 1, "natural logarithm"},
      {"sin", FunctionKind::Operation, Op::Sin, 1, "sine"},
      {"cos", FunctionKind::Operation, Op::Cos, 1, "cosine"},
      {"tan", FunctionKind::Operation, Op::Tan, 1, "tangent"},
      {"asin", FunctionKind::Operation, Op::Asin, 1, "inverse sine"},
      {"acos", FunctionKind::Operation, Op::Acos, 1, "inverse cosine"},
      {"atan", FunctionKind::Operation, Op::Atan, 1, "inverse tangent"},
      {"atan2", FunctionKind::Operation, Op::Atan2, 2, "atan2(y, x): angle of the point (x, y)"},
      {"sinh", FunctionKind::Operation, Op::Sinh, 1, "hyperbolic sine"},
      {"cosh", FunctionKind::Operation, Op::Cosh, 1, "hyperbolic cosine"},
      {"tanh", FunctionKind::Operation, Op::Tanh, 1, "hyperbolic tangent"},
      {"pow", FunctionKind::Operation, Op::Pow, 2, "pow(a, b) = a^b"},
      {"min", FunctionKind::Variadic, Op::Min, 2, "smallest argument"},
      {"max", FunctionKind::Variadic, Op::Max, 2, "largest argument"},
      {"T", FunctionKind::Chebyshev, Op::Cheb, 2, "T(n, x): Chebyshev polynomial of the first kind"},
      {"gauss", FunctionKind::Curvature, Op::Const, 1, "Gaussian curvature of the level surfaces"},
      {"mean", FunctionKind::Curvature, Op::Const, 1, "mean curvature of the level surfaces"},
  };
  return table;
}

const Function* find_function(std::string_view name) {
  for (const Function& f : functions()) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

}  // namespace isocloud::parser
