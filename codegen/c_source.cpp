#include "c_source.h"

#include <cstdio>

#include "isocloud/ir/op.h"

extern const unsigned char isocloud_evaluator_ops_text[];
extern const std::size_t isocloud_evaluator_ops_text_size;

namespace isocloud::codegen {

namespace {

using ir::Op;

std::string slot(std::uint32_t i) { return "t" + std::to_string(i); }

// A double as an exact hexadecimal literal.
std::string literal(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%a", v);
  return buffer;
}

std::string scalar_expression(const ir::Instruction& in) {
  const std::string a = slot(in.a), b = slot(in.b);
  switch (in.op) {
    case Op::Const: return literal(in.value);
    case Op::Var: return std::string(1, "xyz"[in.n]);
    case Op::Add: return a + " + " + b;
    case Op::Sub: return a + " - " + b;
    case Op::Mul: return is_fused_multiply_add(in) ? "fma(" + a + ", " + b + ", " + slot(addend_slot(in)) + ")" : a + " * " + b;
    case Op::Div: return a + " / " + b;
    case Op::Neg: return "-" + a;
    case Op::Abs: return "fabs(" + a + ")";
    case Op::Sign: return "isocloud_sign(" + a + ")";
    case Op::Min: return "isocloud_min(" + a + ", " + b + ")";
    case Op::Max: return "isocloud_max(" + a + ", " + b + ")";
    default: break;
  }
  const std::string name(ir::op_info(in.op).name);  // sqrt, exp, pow, atan2, ...: the C library's names
  return name + "(" + a + (ir::arity(in.op) == 2 ? ", " + b : "") + ")";
}

std::string interval_expression(const ir::Instruction& in) {
  const std::string a = slot(in.a), b = slot(in.b);
  const std::string f = in.op == Op::Var ? "" : interval_function(in.op);
  switch (in.op) {
    case Op::Const: return f + "(" + literal(in.value) + ")";
    case Op::Var: return std::string(1, "xyz"[in.n]);
    case Op::PowInt: return f + "(" + a + ", " + std::to_string(in.n) + ")";
    case Op::Cheb: return f + "(" + std::to_string(in.n) + ", " + a + ")";
    default: return f + "(" + a + (ir::arity(in.op) == 2 ? ", " + b : "") + ")";
  }
}

// x, y and z are parameters of every kernel; a formula need not use them all.
constexpr std::string_view maybe_unused = "  (void)x;\n  (void)y;\n  (void)z;\n";

// A static function writing the program's outputs to out[]: the body every kernel calls
// (declared as the operations are, so that one no kernel calls is no warning).
std::string scalar_function(const std::string& name, const ScalarProgram& p) {
  std::string s = "ISOCLOUD_IV_API void " + name + "(double x, double y, double z, double *out) {\n";
  s += maybe_unused;
  for (std::size_t i = 0; i < p.instructions.size(); ++i)
    s += "  const double " + slot(static_cast<std::uint32_t>(i)) + " = " + scalar_expression(p.instructions[i]) + ";\n";
  for (std::size_t k = 0; k < p.outputs.size(); ++k) s += "  out[" + std::to_string(k) + "] = " + slot(p.outputs[k]) + ";\n";
  return s + "}\n\n";
}

std::string interval_function_body(const std::string& name, const ir::Tape& tape) {
  std::string s = "ISOCLOUD_IV_API void " + name +
                  "(isocloud_interval x, isocloud_interval y, isocloud_interval z, isocloud_interval *out) {\n";
  s += maybe_unused;
  const auto program = tape.instructions();
  for (std::size_t i = 0; i < program.size(); ++i)
    s += "  const isocloud_interval " + slot(static_cast<std::uint32_t>(i)) + " = " + interval_expression(program[i]) + ";\n";
  for (std::size_t k = 0; k < tape.outputs().size(); ++k)
    s += "  out[" + std::to_string(k) + "] = " + slot(tape.outputs()[k]) + ";\n";
  return s + "}\n\n";
}

// The three sides of the box o + u d, for the ray kernel.
std::string ray_box(const std::string& u) {
  std::string s;
  for (int k = 0; k < 3; ++k)
    s += std::string(k ? ", " : "") + "isocloud_iv_ray_side(ray[" + std::to_string(k) + "], ray[" +
         std::to_string(k + 3) + "], " + u + ")";
  return s;
}

// The ray kernel's loop (KernelSet::ray), as interpret_ray_segment computes it.
std::string ray_body(const std::string& p, bool use_ray_form) {
  if (!use_ray_form)
    return "  for (size_t i = 0; i < n; ++i) {\n    isocloud_interval c[1];\n    " + p + "_interval_value_(" +
           ray_box("t[i]") + ", c);\n    value[i] = c[0];\n    slope[i] = isocloud_iv_entire();\n  }\n";
  std::string s = "  for (size_t i = 0; i < n; ++i) {\n"
                  "    const isocloud_interval m = isocloud_iv_const(isocloud_iv_mid(t[i]));\n"
                  "    isocloud_interval g[4], c[1], s = isocloud_iv_const(0.0);\n    " +
                  p + "_interval_gradient_(" + ray_box("t[i]") + ", g);\n    " + p + "_interval_value_(" +
                  ray_box("m") + ", c);\n";
  for (int k = 0; k < 3; ++k)
    s += "    s = isocloud_iv_directional_term(s, g[" + std::to_string(k + 1) + "], ray[" + std::to_string(k + 3) + "]);\n";
  return s + "    value[i] = isocloud_iv_mean_value_finish(isocloud_iv_mean_value_term(c[0], s, t[i]), g[0]);\n"
             "    slope[i] = s;\n  }\n";
}

// The mean-value parts kernel's loop (KernelSet::mean_value_parts), as
// interpret_mean_value_parts computes them.
std::string mean_value_parts_body(const std::string& p, bool use_mean_value) {
  if (!use_mean_value)
    return "  for (size_t i = 0; i < n; ++i) {\n    " + p + "_interval_value_(x[i], y[i], z[i], parts + i);\n"
           "    for (size_t k = 1; k < 5; ++k) parts[k * n + i] = isocloud_iv_entire();\n  }\n";
  return "  for (size_t i = 0; i < n; ++i) {\n    isocloud_interval g[4];\n    " + p +
         "_interval_gradient_(x[i], y[i], z[i], g);\n    " + p +
         "_interval_value_(isocloud_iv_const(isocloud_iv_mid(x[i])), isocloud_iv_const(isocloud_iv_mid(y[i])), "
         "isocloud_iv_const(isocloud_iv_mid(z[i])), parts + n + i);\n"
         "    isocloud_interval form = isocloud_iv_mean_value_term(parts[n + i], g[1], x[i]);\n"
         "    form = isocloud_iv_mean_value_term(form, g[2], y[i]);\n"
         "    form = isocloud_iv_mean_value_term(form, g[3], z[i]);\n"
         "    parts[i] = isocloud_iv_mean_value_finish(form, g[0]);\n"
         "    for (size_t k = 0; k < 3; ++k) parts[(2 + k) * n + i] = g[k + 1];\n  }\n";
}

// The definition of one kernel, through the static functions above.
std::string kernel_body(Kernel kernel, const std::string& p, const KernelSources& sources) {
  const bool use_mean_value = sources.use_mean_value;
  switch (kernel) {
    case Kernel::Point: return "  double v[1];\n  " + p + "_value_(x, y, z, v);\n  return v[0];\n";
    case Kernel::Batch: return "  for (size_t i = 0; i < n; ++i) " + p + "_value_(x[i], y[i], z[i], out + i);\n";
    case Kernel::Gradient:
      return "  double v[4];\n  " + p + "_gradient_(x, y, z, v);\n  grad[0] = v[1];\n  grad[1] = v[2];\n"
             "  grad[2] = v[3];\n  return v[0];\n";
    case Kernel::GradientBatch:
      return "  for (size_t i = 0; i < n; ++i) {\n    double v[4];\n    " + p +
             "_gradient_(x[i], y[i], z[i], v);\n    value[i] = v[0];\n    gx[i] = v[1];\n    gy[i] = v[2];\n"
             "    gz[i] = v[3];\n  }\n";
    case Kernel::Interval: return "  isocloud_interval v[1];\n  " + p + "_interval_value_(x, y, z, v);\n  return v[0];\n";
    case Kernel::IntervalBatch:
      return "  for (size_t i = 0; i < n; ++i) " + p + "_interval_value_(x[i], y[i], z[i], out + i);\n";
    case Kernel::MeanValue:
      if (!use_mean_value) return kernel_body(Kernel::Interval, p, sources);
      return "  isocloud_interval g[4], c[1];\n  " + p + "_interval_gradient_(x, y, z, g);\n  " + p +
             "_interval_value_(isocloud_iv_const(isocloud_iv_mid(x)), isocloud_iv_const(isocloud_iv_mid(y)), "
             "isocloud_iv_const(isocloud_iv_mid(z)), c);\n"
             "  isocloud_interval form = isocloud_iv_mean_value_term(c[0], g[1], x);\n"
             "  form = isocloud_iv_mean_value_term(form, g[2], y);\n"
             "  form = isocloud_iv_mean_value_term(form, g[3], z);\n"
             "  return isocloud_iv_mean_value_finish(form, g[0]);\n";
    case Kernel::MeanValueBatch: return "  for (size_t i = 0; i < n; ++i) out[i] = " + p + "_mvf(x[i], y[i], z[i]);\n";
    case Kernel::MeanValueParts: return mean_value_parts_body(p, use_mean_value);
    case Kernel::RayBatch: return ray_body(p, sources.use_ray_form);
  }
  return {};
}

}  // namespace

std::string_view evaluator_ops_source() {
  return {reinterpret_cast<const char*>(isocloud_evaluator_ops_text), isocloud_evaluator_ops_text_size};
}

std::string c_source(const KernelSources& sources, std::string_view name, std::string_view formula,
                     const KernelSet& kernels) {
  const std::string p(name);
  std::string s = "/* Evaluators of " + std::string(formula) + "\n   written by isocloud compile; the functions are "
                  "declared in " + p + ".h (see docs/c-interface.md). */\n#include <stddef.h>\n\n";
  s += std::string(evaluator_ops_source()) + "\n";
  s += scalar_function(p + "_value_", sources.value_program);
  s += scalar_function(p + "_gradient_", sources.gradient_program);
  s += interval_function_body(p + "_interval_value_", sources.value);
  s += interval_function_body(p + "_interval_gradient_", sources.with_gradient);
  for (Kernel k : kernels.kernels())
    s += kernel_prototype(p, k) + " {\n" + kernel_body(k, p, sources) + "}\n\n";
  return s;
}

std::string c_header(std::string_view name, std::string_view formula) {
  const std::string guard = "ISOCLOUD_" + std::string(name) + "_H";
  std::string s = "/* Evaluators of " + std::string(formula) +
                  "\n   written by isocloud compile. See docs/c-interface.md: the functions are pure and may be\n"
                  "   called from any number of threads; interval results enclose the range of the function\n"
                  "   over the box, NaN bounds meaning it is defined nowhere in it. */\n";
  s += "#ifndef " + guard + "\n#define " + guard + "\n\n#include <stddef.h>\n\n";
  s += "#ifndef ISOCLOUD_INTERVAL_DEFINED\n#define ISOCLOUD_INTERVAL_DEFINED\n"
       "typedef struct {\n  double lo, hi;\n} isocloud_interval;\n#endif\n\n";
  s += "#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n";
  for (const KernelInfo& k : kernel_table) s += kernel_prototype(name, k.kernel) + ";\n";
  s += "\n#ifdef __cplusplus\n}\n#endif\n\n#endif\n";
  return s;
}

}  // namespace isocloud::codegen
