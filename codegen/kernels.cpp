#include "isocloud/codegen/kernels.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iterator>
#include <stdexcept>

#include <dlfcn.h>

#include "isocloud/ir/derivative.h"

namespace isocloud::codegen {

std::string kernel_symbol(std::string_view prefix, Kernel kernel) {
  return std::string(prefix).append(kernel_info(kernel).suffix);
}

bool KernelSet::contains(Kernel kernel) const {
  bool KernelSet::*flag = kernel_info(kernel).selected_by;
  return flag == nullptr || this->*flag;
}

std::vector<Kernel> KernelSet::kernels() const {
  std::vector<Kernel> built;
  for (const KernelInfo& k : kernel_table) {
    if (contains(k.kernel)) built.push_back(k.kernel);
  }
  return built;
}

std::string kernel_set_key(const KernelSet& set) {
  std::string key;
  for (const KernelInfo& k : kernel_table) key += set.contains(k.kernel) ? '1' : '0';
  return key + (set.vectorized_intervals ? 'v' : 's');
}

std::string kernel_prototype(std::string_view prefix, Kernel kernel) {
  const std::string name = kernel_symbol(prefix, kernel);
  const std::string points = "size_t n, const double *x, const double *y, const double *z";
  const std::string box = "isocloud_interval x, isocloud_interval y, isocloud_interval z";
  switch (kernel_info(kernel).signature) {
    case Signature::Point: return "double " + name + "(double x, double y, double z)";
    case Signature::PointBatch: return "void " + name + "(" + points + ", double *out)";
    case Signature::Gradient: return "double " + name + "(double x, double y, double z, double grad[3])";
    case Signature::GradientBatch:
      return "void " + name + "(" + points + ", double *value, double *gx, double *gy, double *gz)";
    case Signature::Box: return "isocloud_interval " + name + "(" + box + ")";
    case Signature::BoxBatch:
      return "void " + name + "(size_t n, const isocloud_interval *x, const isocloud_interval *y, "
                              "const isocloud_interval *z, isocloud_interval *out)";
    case Signature::BoxPartsBatch:
      return "void " + name + "(size_t n, const isocloud_interval *x, const isocloud_interval *y, "
                              "const isocloud_interval *z, isocloud_interval *parts)";
    case Signature::RayBatch:
      return "void " + name + "(size_t n, const double ray[6], const isocloud_interval *t, "
                              "isocloud_interval *value, isocloud_interval *slope)";
  }
  return name;
}

namespace {

bool is_c_identifier(std::string_view name) {
  static const char* const keywords[] = {
      "auto",    "break",  "case",     "char",   "const",   "continue", "default", "do",     "double",
      "else",    "enum",   "extern",   "float",  "for",     "goto",     "if",      "inline", "int",
      "long",    "register", "restrict", "return", "short", "signed",   "sizeof",  "static", "struct",
      "switch",  "typedef", "union",   "unsigned", "void",  "volatile", "while",   "_Bool",  "bool",
      // C23's, and the types of the headers emitted C includes
      "true", "false", "nullptr", "constexpr", "typeof", "typeof_unqual", "alignas", "alignof", "static_assert",
      "thread_local", "size_t", "ptrdiff_t", "max_align_t", "wchar_t", "float_t", "double_t"};
  if (name.empty() || name.size() > 200) return false;
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    const bool letter = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
    if (!(letter || (i > 0 && c >= '0' && c <= '9'))) return false;
  }
  return std::find(std::begin(keywords), std::end(keywords), name) == std::end(keywords);
}

// The macros of the headers that emitted C includes (<math.h>, <stddef.h>).
bool is_header_macro(std::string_view name) {
  static const char* const macros[] = {
      "NAN", "INFINITY", "HUGE_VAL", "HUGE_VALF", "HUGE_VALL", "NULL", "offsetof", "math_errhandling", "MATH_ERRNO",
      "MATH_ERREXCEPT", "FP_INFINITE", "FP_NAN", "FP_NORMAL", "FP_SUBNORMAL", "FP_ZERO", "FP_ILOGB0", "FP_ILOGBNAN",
      "FP_FAST_FMA", "FP_FAST_FMAF", "FP_FAST_FMAL", "isnan", "isinf", "isfinite", "isnormal", "signbit",
      "fpclassify", "isgreater", "isgreaterequal", "isless", "islessequal", "islessgreater", "isunordered"};
  return std::find(std::begin(macros), std::end(macros), name) != std::end(macros) ||
         (name.size() > 2 && name.substr(0, 2) == "M_");
}

// Whether a C library that emitted code links with defines `symbol`: libm
// and libc by name, and whatever this process has loaded.
bool is_library_symbol(const std::string& symbol) {
  if (dlsym(RTLD_DEFAULT, symbol.c_str()) != nullptr) return true;
  for (const char* library : {"libc.so.6", "libm.so.6"}) {
    void* handle = dlopen(library, RTLD_LAZY);
    if (handle == nullptr) continue;
    const bool found = dlsym(handle, symbol.c_str()) != nullptr;
    dlclose(handle);
    if (found) return true;
  }
  return false;
}

}  // namespace

std::string kernel_name_problem(std::string_view name) {
  const std::string quoted = "the name '" + std::string(name) + "'";
  if (!is_c_identifier(name)) return quoted + " is not a C identifier, or is a keyword or type name of C";
  if (name == "main") return quoted + " would define main, a program's entry point";
  if (name[0] == '_' || name.find("__") != std::string_view::npos)
    return quoted + " is reserved in C (it begins with an underscore or holds two)";
  std::string lower(name.substr(0, 8));
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower == "isocloud") return quoted + " begins with isocloud, the prefix of the emitted code's own names";
  if (is_header_macro(name)) return quoted + " is a macro of <math.h> or <stddef.h>, which emitted C includes";
  for (const KernelInfo& k : kernel_table) {
    const std::string symbol = kernel_symbol(name, k.kernel);
    if (is_library_symbol(symbol))
      return quoted + " would define " + symbol + ", a function of the C library, and replace it in every program "
             "linked with the result";
  }
  return {};
}

std::string interval_function(ir::Op op) {
  switch (op) {
    case ir::Op::Const: return "isocloud_iv_const";
    case ir::Op::Var: throw std::logic_error("a variable has no interval function");
    case ir::Op::Add: return "isocloud_iv_add";
    case ir::Op::Sub: return "isocloud_iv_sub";
    case ir::Op::Mul: return "isocloud_iv_mul";
    case ir::Op::Div: return "isocloud_iv_div";
    case ir::Op::PowInt: return "isocloud_iv_pow_int";
    case ir::Op::Cheb: return "isocloud_iv_chebyshev";
    default: return "isocloud_iv_" + std::string(ir::op_info(op).name);  // neg, sqrt, pow, sin, ...
  }
}

namespace {

bool has_nonempty_form(const ir::Instruction& in) {
  switch (in.op) {
    case ir::Op::Add: case ir::Op::Sub: case ir::Op::Mul: case ir::Op::Cheb: return true;
    case ir::Op::PowInt: return in.n >= 0;
    default: return false;
  }
}

}  // namespace

// Every operation is listed, so that the compiler names a new one here.
bool may_be_empty_of_nonempty(const ir::Instruction& in) {
  switch (in.op) {
    case ir::Op::Const: return std::isnan(in.value);  // Graph::constant refuses NaN: a defence only
    case ir::Op::Sqrt: case ir::Op::Log: case ir::Op::Div: case ir::Op::Asin: case ir::Op::Acos: case ir::Op::Pow:
      return true;
    case ir::Op::PowInt: return in.n < 0;
    case ir::Op::Var: case ir::Op::Add: case ir::Op::Sub: case ir::Op::Mul: case ir::Op::Neg: case ir::Op::Abs:
    case ir::Op::Sign: case ir::Op::Exp: case ir::Op::Sin: case ir::Op::Cos: case ir::Op::Tan: case ir::Op::Atan:
    case ir::Op::Atan2: case ir::Op::Sinh: case ir::Op::Cosh: case ir::Op::Tanh: case ir::Op::Min: case ir::Op::Max:
    case ir::Op::Cheb:
      return false;
  }
  throw std::logic_error("unknown operation");
}

NonemptyOperations::NonemptyOperations(const ir::Tape& tape) {
  const auto code = tape.instructions();
  std::vector<bool> may_be_empty(code.size());
  std::vector<std::uint8_t> depends(code.size());
  for (std::size_t i = 0; i < code.size(); ++i) {
    const ir::Instruction& in = code[i];
    const int operands = ir::arity(in.op);
    bool operand_may_be_empty = false;
    std::uint8_t inputs = in.op == ir::Op::Var ? static_cast<std::uint8_t>(1U << in.n) : 0;
    for (int k = 0; k < operands; ++k) {
      const std::uint32_t slot = k == 0 ? in.a : in.b;
      operand_may_be_empty = operand_may_be_empty || may_be_empty[slot];
      inputs = static_cast<std::uint8_t>(inputs | depends[slot]);
    }
    may_be_empty[i] = operand_may_be_empty || may_be_empty_of_nonempty(in);
    depends[i] = inputs;
    skips_test.push_back(!operand_may_be_empty && has_nonempty_form(in));
    any = any || skips_test.back();
  }
  for (std::uint32_t out : tape.outputs()) reads.push_back(depends[out]);
}

std::string nonempty_interval_function(const ir::Instruction& in) {
  if (!has_nonempty_form(in)) throw std::logic_error("no _nonempty form of " + interval_function(in.op));
  return interval_function(in.op) + "_nonempty";
}

namespace {

bool is_continuous(const ir::Tape& tape) {
  for (const ir::Instruction& in : tape.instructions()) {
    if (in.op == ir::Op::Sign || in.op == ir::Op::Atan2) return false;
  }
  return true;
}

// Whether each variable occurs at most once in the expression written out as a
// tree: the number of paths from the root to it, counted over the DAG.
bool has_single_use_variables(const ir::Tape& tape) {
  const auto program = tape.instructions();
  std::vector<double> paths(program.size(), 0.0);
  paths[tape.outputs()[0]] = 1;
  for (std::size_t i = program.size(); i-- > 0;) {
    const ir::Instruction& in = program[i];
    if (in.op == ir::Op::Var && paths[i] > 1) return false;
    if (ir::arity(in.op) >= 1) paths[in.a] += paths[i];
    if (ir::arity(in.op) >= 2) paths[in.b] += paths[i];
  }
  return true;
}

bool ray_form_applies(const ir::Tape& value, const ir::Tape& with_gradient) {
  return is_continuous(value) && with_gradient.instructions().size() <= max_mean_value_instructions;
}

bool mean_value_pays(const ir::Tape& value, const ir::Tape& with_gradient) {
  return ray_form_applies(value, with_gradient) && !has_single_use_variables(value);
}

}  // namespace

bool mean_value_form_applies(ir::Graph& graph, ir::NodeId f) {
  const ir::Gradient g = ir::gradient(graph, f);
  const ir::Tape value(graph, std::vector<ir::NodeId>{f});
  return mean_value_pays(value, ir::Tape(graph, std::vector<ir::NodeId>{f, g[0], g[1], g[2]}));
}

KernelSources kernel_sources(ir::Graph& graph, ir::NodeId f, const KernelSet& kernels) {
  std::vector<ir::NodeId> roots = {f};
  if (kernels.contains(Kernel::Gradient) || kernels.contains(Kernel::MeanValue) ||
      kernels.contains(Kernel::MeanValueParts) || kernels.contains(Kernel::RayBatch)) {
    const ir::Gradient g = ir::gradient(graph, f);
    roots.insert(roots.end(), g.begin(), g.end());
  }
  ir::Tape value(graph, std::vector<ir::NodeId>{f});
  ir::Tape with_gradient(graph, roots);
  ScalarProgram value_program = lower_to_scalar(value);
  ScalarProgram gradient_program = lower_to_scalar(with_gradient);
  const bool use_mean_value = mean_value_pays(value, with_gradient);
  const bool use_ray_form = ray_form_applies(value, with_gradient);
  return KernelSources{std::move(value), std::move(with_gradient), std::move(value_program),
                       std::move(gradient_program), use_mean_value, use_ray_form};
}

}  // namespace isocloud::codegen
