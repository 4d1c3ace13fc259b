#include "isocloud/ir/scalar.h"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace isocloud::ir {

double pow_int(double a, int n) {
  unsigned long long e = static_cast<unsigned long long>(std::llabs(n));
  double result = 1.0;
  double square = a;
  while (e != 0) {
    if (e & 1U) result *= square;
    e >>= 1U;
    if (e != 0) square *= square;
  }
  return n < 0 ? 1.0 / result : result;
}

double chebyshev(int n, double a) {
  if (n == 0) return 1.0;
  double previous = 1.0;
  double current = a;
  for (int k = 1; k < n; ++k) {
    const double next = 2.0 * a * current - previous;
    previous = current;
    current = next;
  }
  return current;
}

static double sign(double a) {
  if (std::isnan(a)) return a;
  return a > 0 ? 1.0 : (a < 0 ? -1.0 : 0.0);
}

double apply(Op op, double a, double b, int n) {
  switch (op) {
    case Op::Add: return a + b;
    case Op::Sub: return a - b;
    case Op::Mul: return a * b;
    case Op::Div: return a / b;
    case Op::Neg: return -a;
    case Op::PowInt: return pow_int(a, n);
    case Op::Pow: return std::pow(a, b);
    case Op::Sqrt: return std::sqrt(a);
    case Op::Abs: return std::fabs(a);
    case Op::Sign: return sign(a);
    case Op::Exp: return std::exp(a);
    case Op::Log: return std::log(a);
    case Op::Sin: return std::sin(a);
    case Op::Cos: return std::cos(a);
    case Op::Tan: return std::tan(a);
    case Op::Asin: return std::asin(a);
    case Op::Acos: return std::acos(a);
    case Op::Atan: return std::atan(a);
    case Op::Atan2: return std::atan2(a, b);
    case Op::Sinh: return std::sinh(a);
    case Op::Cosh: return std::cosh(a);
    case Op::Tanh: return std::tanh(a);
    // NaN in either operand gives NaN: a value is undefined wherever a part of it is.
    case Op::Min: return std::isnan(a) || std::isnan(b) ? a + b : std::fmin(a, b);
    case Op::Max: return std::isnan(a) || std::isnan(b) ? a + b : std::fmax(a, b);
    case Op::Cheb: return chebyshev(n, a);
    case Op::Const:
    case Op::Var: break;
  }
  throw std::logic_error("ir::apply: not an operation on values");
}

}  // namespace isocloud::ir
