// The double-precision meaning of every operation: the single definition that
// constant folding and the interpreter share, and that compiled evaluators are
// tested against.
#pragma once

#include "isocloud/ir/op.h"

namespace isocloud::ir {

// a^n by binary exponentiation; n < 0 gives 1 / a^|n|.
double pow_int(double a, int n);

// T_n(a) by the three-term recurrence T_{k+1} = 2a T_k - T_{k-1}.
double chebyshev(int n, double a);

// The value of `op` applied to operands a (and b for binary ops); n is the
// integer parameter of PowInt and Cheb. Not for Const and Var. Min and max
// give NaN when either operand is NaN, unlike fmin and fmax.
double apply(Op op, double a, double b, int n);

}  // namespace isocloud::ir
