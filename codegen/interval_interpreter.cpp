#include "interval_interpreter.h"

#include <stdexcept>

namespace isocloud::codegen {

using ir::Op;

isocloud_interval interval_operation(const ir::Instruction& in, isocloud_interval a, isocloud_interval b) {
  switch (in.op) {
    case Op::Const: return isocloud_iv_const(in.value);
    case Op::Add: return isocloud_iv_add(a, b);
    case Op::Sub: return isocloud_iv_sub(a, b);
    case Op::Mul: return isocloud_iv_mul(a, b);
    case Op::Div: return isocloud_iv_div(a, b);
    case Op::Neg: return isocloud_iv_neg(a);
    case Op::PowInt: return isocloud_iv_pow_int(a, in.n);
    case Op::Pow: return isocloud_iv_pow(a, b);
    case Op::Sqrt: return isocloud_iv_sqrt(a);
    case Op::Abs: return isocloud_iv_abs(a);
    case Op::Sign: return isocloud_iv_sign(a);
    case Op::Exp: return isocloud_iv_exp(a);
    case Op::Log: return isocloud_iv_log(a);
    case Op::Sin: return isocloud_iv_sin(a);
    case Op::Cos: return isocloud_iv_cos(a);
    case Op::Tan: return isocloud_iv_tan(a);
    case Op::Asin: return isocloud_iv_asin(a);
    case Op::Acos: return isocloud_iv_acos(a);
    case Op::Atan: return isocloud_iv_atan(a);
    case Op::Atan2: return isocloud_iv_atan2(a, b);
    case Op::Sinh: return isocloud_iv_sinh(a);
    case Op::Cosh: return isocloud_iv_cosh(a);
    case Op::Tanh: return isocloud_iv_tanh(a);
    case Op::Min: return isocloud_iv_min(a, b);
    case Op::Max: return isocloud_iv_max(a, b);
    case Op::Cheb: return isocloud_iv_chebyshev(in.n, a);
    case Op::Var: break;
  }
  throw std::logic_error("no interval operation for a variable");
}

void interpret_intervals(const ir::Tape& tape, isocloud_interval x, isocloud_interval y, isocloud_interval z,
                         std::span<isocloud_interval> slots, std::span<isocloud_interval> out) {
  const isocloud_interval box[3] = {x, y, z};
  const auto program = tape.instructions();
  for (std::size_t i = 0; i < program.size(); ++i) {
    const ir::Instruction& in = program[i];
    const int arity = ir::arity(in.op);
    if (in.op == Op::Var) slots[i] = box[in.n];
    else slots[i] = interval_operation(in, arity >= 1 ? slots[in.a] : isocloud_interval{}, arity >= 2 ? slots[in.b] : isocloud_interval{});
  }
  const auto outputs = tape.outputs();
  for (std::size_t k = 0; k < outputs.size(); ++k) out[k] = slots[outputs[k]];
}

MeanValueParts interpret_mean_value_parts(const KernelSources& s, isocloud_interval x, isocloud_interval y,
                                          isocloud_interval z, std::span<isocloud_interval> slots) {
  const isocloud_interval entire = isocloud_iv_entire();
  isocloud_interval g[4], c[1];
  if (!s.use_mean_value) {
    interpret_intervals(s.value, x, y, z, slots, c);
    return {c[0], entire, {entire, entire, entire}};
  }
  interpret_intervals(s.with_gradient, x, y, z, slots, g);
  interpret_intervals(s.value, isocloud_iv_const(isocloud_iv_mid(x)), isocloud_iv_const(isocloud_iv_mid(y)),
                      isocloud_iv_const(isocloud_iv_mid(z)), slots, c);
  isocloud_interval form = isocloud_iv_mean_value_term(c[0], g[1], x);
  form = isocloud_iv_mean_value_term(form, g[2], y);
  form = isocloud_iv_mean_value_term(form, g[3], z);
  return {isocloud_iv_mean_value_finish(form, g[0]), c[0], {g[1], g[2], g[3]}};
}

isocloud_interval interpret_mean_value(const KernelSources& s, isocloud_interval x, isocloud_interval y,
                                       isocloud_interval z, std::span<isocloud_interval> slots) {
  return interpret_mean_value_parts(s, x, y, z, slots).form;
}

RaySegment interpret_ray_segment(const KernelSources& s, const double ray[6], isocloud_interval t,
                                 std::span<isocloud_interval> slots) {
  const auto side = [&](int k, isocloud_interval u) { return isocloud_iv_ray_side(ray[k], ray[k + 3], u); };
  isocloud_interval g[4], c[1];
  if (!s.use_ray_form) {
    interpret_intervals(s.value, side(0, t), side(1, t), side(2, t), slots, c);
    return {c[0], isocloud_iv_entire()};
  }
  interpret_intervals(s.with_gradient, side(0, t), side(1, t), side(2, t), slots, g);
  const isocloud_interval m = isocloud_iv_const(isocloud_iv_mid(t));
  interpret_intervals(s.value, side(0, m), side(1, m), side(2, m), slots, c);
  isocloud_interval slope = isocloud_iv_const(0.0);
  for (int k = 0; k < 3; ++k) slope = isocloud_iv_directional_term(slope, g[k + 1], ray[k + 3]);
  return {isocloud_iv_mean_value_finish(isocloud_iv_mean_value_term(c[0], slope, t), g[0]), slope};
}

}  // namespace isocloud::codegen
