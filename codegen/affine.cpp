#include "isocloud/codegen/affine.h"

#include <cmath>
#include <initializer_list>
#include <utility>

#include "interval_interpreter.h"

namespace isocloud::codegen {

namespace {

using ir::Op;

// A sum of non-negative terms rounded upward.
double sum_up(std::initializer_list<double> terms) {
  double s = 0;
  for (double t : terms) s = isocloud_iv_up(s + t);
  return s;
}

// A bound on the rounding error of a computed value (at most one ulp of it).
double rounding(double computed) { return std::fabs(computed) * 0x1p-52 + 0x1p-1074; }

double radius(const AffineForm& a) {
  return sum_up({std::fabs(a.coefficient[0]), std::fabs(a.coefficient[1]), std::fabs(a.coefficient[2]), a.error});
}

AffineForm empty_form() { return AffineForm{0, {0, 0, 0}, 0, true}; }

// |a| |b| rounded up, with 0 * inf = 0 (an infinite error times a zero centre).
double product_up(double a, double b) { return isocloud_iv_up(isocloud_iv_bound_product(std::fabs(a), std::fabs(b))); }

isocloud_interval bound(const AffineForm& a) {
  if (a.empty) return isocloud_iv_empty();
  const bool exact = a.error == 0 && a.coefficient[0] == 0 && a.coefficient[1] == 0 && a.coefficient[2] == 0;
  if (exact) return isocloud_iv_const(a.center);  // as a constant is: 1 / 0 must see [0, 0]
  const double r = radius(a);
  const isocloud_interval i = isocloud_iv_make(isocloud_iv_down(a.center - r), isocloud_iv_up(a.center + r));
  // overflow (inf - inf) leaves nothing known
  return std::isnan(i.lo) || std::isnan(i.hi) ? isocloud_iv_entire() : i;
}

AffineForm from_interval(isocloud_interval i) {
  if (isocloud_iv_is_empty(i)) return empty_form();
  if (std::isinf(i.lo) || std::isinf(i.hi)) return AffineForm{0, {0, 0, 0}, INFINITY, false};
  const double mid = isocloud_iv_mid(i);
  return AffineForm{mid, {0, 0, 0}, std::fmax(isocloud_iv_up(i.hi - mid), isocloud_iv_up(mid - i.lo))};
}

AffineForm variable(isocloud_interval side, int axis) {
  AffineForm f = from_interval(side);
  if (f.empty || std::isinf(f.error)) return f;
  f.coefficient[axis] = f.error;  // x = mid + radius e_axis
  f.error = 0;
  return f;
}

AffineForm linear(const AffineForm& a, const AffineForm& b, double sign) {
  AffineForm z;
  z.center = a.center + sign * b.center;
  double errors = rounding(z.center);
  for (int i = 0; i < 3; ++i) {
    z.coefficient[i] = a.coefficient[i] + sign * b.coefficient[i];
    errors = sum_up({errors, rounding(z.coefficient[i])});
  }
  z.error = sum_up({a.error, b.error, errors});
  return z;
}

AffineForm negate(AffineForm a) {
  a.center = -a.center;
  for (double& c : a.coefficient) c = -c;
  return a;
}

// a b = a0 b0 + (a0 B + b0 A) + remainder, with |remainder| bounded by
// |a0| rb + |b0| ra + Ra Rb (Ra: the radius of a's non-constant part).
AffineForm multiply(const AffineForm& a, const AffineForm& b) {
  AffineForm z;
  z.center = a.center * b.center;
  double errors = rounding(z.center);
  for (int i = 0; i < 3; ++i) {
    const double p = a.center * b.coefficient[i], q = b.center * a.coefficient[i];
    z.coefficient[i] = p + q;
    errors = sum_up({errors, 2 * rounding(std::fabs(p) + std::fabs(q))});
  }
  const double remainder =
      sum_up({product_up(a.center, b.error), product_up(b.center, a.error), product_up(radius(a), radius(b))});
  z.error = sum_up({remainder, errors});
  return z;
}

// a^2 = a0^2 + 2 a0 A + (A + r u)^2, and the last term lies in [0, Ra^2]:
// its midpoint joins the centre, half its width the error.
AffineForm square(const AffineForm& a) {
  AffineForm z;
  const double half = isocloud_iv_up(0.5 * product_up(radius(a), radius(a)));
  z.center = a.center * a.center + half;
  double errors = rounding(z.center) + rounding(a.center * a.center);
  for (int i = 0; i < 3; ++i) {
    z.coefficient[i] = 2 * a.center * a.coefficient[i];
    errors = sum_up({errors, rounding(z.coefficient[i])});
  }
  z.error = sum_up({half, product_up(2 * a.center, a.error), errors});
  return z;
}

AffineForm power(const AffineForm& a, int n) {
  if (n == 2) return square(a);
  if (n < 0 || n > 16) return from_interval(isocloud_iv_pow_int(bound(a), n));
  // binary exponentiation, squares kept tight
  AffineForm result, base = a;
  bool first = true;
  for (unsigned e = static_cast<unsigned>(n); e != 0; e >>= 1U) {
    if (e & 1U) {
      result = first ? base : multiply(result, base);
      first = false;
    }
    if (e > 1) base = square(base);
  }
  return result;
}

}  // namespace

AffineEvaluator::AffineEvaluator(ir::Tape tape) : tape_(std::move(tape)), slots_(tape_.instructions().size()) {}

isocloud_interval AffineEvaluator::operator()(isocloud_interval x, isocloud_interval y, isocloud_interval z) {
  const isocloud_interval box[3] = {x, y, z};
  const auto program = tape_.instructions();
  // An operand of an operation without an affine rule: a variable is its own
  // side (its form's bound is wider by rounding, so 1 / [0, h] would contain 0).
  const auto operand = [&](std::uint32_t k) { return program[k].op == Op::Var ? box[program[k].n] : bound(slots_[k]); };
  for (std::size_t i = 0; i < program.size(); ++i) {
    const ir::Instruction& in = program[i];
    const AffineForm& a = slots_[in.a];
    const AffineForm& b = slots_[in.b];
    AffineForm result;
    switch (in.op) {
      case Op::Const: result = AffineForm{in.value, {0, 0, 0}, 0}; break;
      case Op::Var: result = variable(box[in.n], in.n); break;
      case Op::Add: result = linear(a, b, 1.0); break;
      case Op::Sub: result = linear(a, b, -1.0); break;
      case Op::Neg: result = negate(a); break;
      case Op::Mul: result = multiply(a, b); break;
      case Op::PowInt: result = power(a, in.n); break;
      default: result = from_interval(interval_operation(in, operand(in.a), operand(in.b))); break;
    }
    // an operand undefined everywhere makes the result so
    if ((ir::arity(in.op) >= 1 && a.empty) || (ir::arity(in.op) == 2 && b.empty)) result = empty_form();
    slots_[i] = result;
  }
  return bound(slots_[tape_.outputs()[0]]);
}

}  // namespace isocloud::codegen
