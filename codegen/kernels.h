// The functions generated for one expression, the same in the JIT and in
// emitted code. For an expression named P (a C identifier) they are:
//
//   double P(double x, double y, double z);
//   void   P_batch(size_t n, const double* x, const double* y, const double* z, double* out);
//   double P_grad(double x, double y, double z, double grad[3]);   // returns the value
//   void   P_grad_batch(size_t n, const double* x, const double* y, const double* z,
//                       double* value, double* gx, double* gy, double* gz);
//   isocloud_interval P_interval(isocloud_interval x, isocloud_interval y, isocloud_interval z);
//   void   P_interval_batch(size_t n, const isocloud_interval* x, const isocloud_interval* y,
//                           const isocloud_interval* z, isocloud_interval* out);
//   isocloud_interval P_mvf(...);        // the mean-value form, as P_interval
//   void   P_mvf_batch(...);             // as P_interval_batch
//   void   P_mvf_parts_batch(size_t n, const isocloud_interval* x, const isocloud_interval* y,
//                            const isocloud_interval* z, isocloud_interval* parts);
//   void   P_ray_batch(size_t n, const double ray[6], const isocloud_interval* t,
//                      isocloud_interval* value, isocloud_interval* slope);
//
// P_mvf_parts_batch gives what P_mvf_batch builds its form from (KernelSet::mean_value_parts).
// P_ray_batch encloses f(o + s d) for s in each t[i], ray = {ox, oy, oz, dx, dy, dz}
// (KernelSet::ray says how).
//
// docs/c-interface.md documents them for users of emitted code.
#pragma once

#include <cstddef>
#include <cstdint>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

#include "isocloud/codegen/scalar_program.h"
#include "isocloud/ir/graph.h"

namespace isocloud::codegen {

// The kernels, in the order of kernel_table.
enum class Kernel : std::uint8_t {
  Point, Batch, Gradient, GradientBatch, Interval, IntervalBatch, MeanValue, MeanValueBatch, MeanValueParts, RayBatch
};

// The C signature of a kernel (the shapes listed above).
enum class Signature : std::uint8_t { Point, PointBatch, Gradient, GradientBatch, Box, BoxBatch, BoxPartsBatch, RayBatch };

// Which kernels to build; the point and batch kernels always are. Leaving out
// what a caller does not need (the mean-value form, above all, which
// evaluates the gradient in intervals) saves most of the compile time.
struct KernelSet {
  bool gradient = true;    // P_grad, P_grad_batch
  bool interval = true;    // P_interval, P_interval_batch
  bool mean_value = true;  // P_mvf, P_mvf_batch
  // Batch interval and mean-value kernels vectorised across boxes: several
  // times the throughput, for two to five times the compile time. Worth it
  // for the octree engine's long runs, not for a quick evaluation. It
  // changes how the JIT builds the code, not what it computes.
  bool vectorized_intervals = false;
  // P_mvf_parts_batch: for each box i < n, with c_i its centre (the
  // midpoints, isocloud_iv_mid), parts[i] = what P_mvf_batch gives;
  // parts[n + i] = F(c_i), the form's start; parts[(2 + k) n + i] = G_k(X_i),
  // enclosing df/dx_k over the box. F(c_i) + sum_k G_k(X_i) (B_k - c_i,k)
  // also encloses f over any box B inside X_i: so the engine tests a node's
  // children by its form. Where the form does not apply
  // (KernelSources::use_mean_value), F(c_i) and the G_k are [-inf, inf].
  bool mean_value_parts = false;
  // P_ray_batch, for a ray caster that isolates the first root of f along a
  // ray by subdividing its parameter: for each i < n, with B_i the box
  // o + t[i] d and m_i the midpoint of t[i] (both in outward-rounded
  // intervals), value[i] is the natural enclosure F(B_i) intersected with the
  // mean-value form in the ray parameter, F(o + m_i d) + S_i (t[i] - m_i),
  // and slope[i] = S_i = sum_k G_k(B_i) d_k encloses d/ds f(o + s d) over
  // t[i]. Dotting the gradient with d before multiplying by the width makes it
  // tighter than the 3-D form near tangency. Where the form does not apply
  // (KernelSources::use_ray_form), value[i] is F(B_i) and slope[i] is
  // [-inf, inf]: rely on slope only where it excludes 0. Degenerate t[i] are
  // allowed; NaN bounds where f is defined nowhere on the segment.
  bool ray = false;

  bool contains(Kernel kernel) const;
  // The kernels it contains, in table order.
  std::vector<Kernel> kernels() const;
};

// Every kernel, scalar interval loops: what `isocloud compile` emits, so that
// the code defines every function the header declares.
inline constexpr KernelSet every_kernel{.mean_value_parts = true, .ray = true};

struct KernelInfo {
  Kernel kernel;
  std::string_view suffix;       // appended to the expression's name: "", "_batch", "_grad", ...
  Signature signature;
  bool KernelSet::*selected_by;  // the flag that builds it; null: always built
};

// The one list of kernels: every name, prototype, address table and cache
// key is derived from it.
inline constexpr KernelInfo kernel_table[] = {
    {Kernel::Point, "", Signature::Point, nullptr},
    {Kernel::Batch, "_batch", Signature::PointBatch, nullptr},
    {Kernel::Gradient, "_grad", Signature::Gradient, &KernelSet::gradient},
    {Kernel::GradientBatch, "_grad_batch", Signature::GradientBatch, &KernelSet::gradient},
    {Kernel::Interval, "_interval", Signature::Box, &KernelSet::interval},
    {Kernel::IntervalBatch, "_interval_batch", Signature::BoxBatch, &KernelSet::interval},
    {Kernel::MeanValue, "_mvf", Signature::Box, &KernelSet::mean_value},
    {Kernel::MeanValueBatch, "_mvf_batch", Signature::BoxBatch, &KernelSet::mean_value},
    {Kernel::MeanValueParts, "_mvf_parts_batch", Signature::BoxPartsBatch, &KernelSet::mean_value_parts},
    {Kernel::RayBatch, "_ray_batch", Signature::RayBatch, &KernelSet::ray},
};
inline constexpr std::size_t kernel_count = std::size(kernel_table);

constexpr std::size_t kernel_index(Kernel kernel) { return static_cast<std::size_t>(kernel); }

// The table is indexed by Kernel.
constexpr bool table_in_enum_order() {
  for (std::size_t i = 0; i < kernel_count; ++i) {
    if (kernel_index(kernel_table[i].kernel) != i) return false;
  }
  return true;
}
static_assert(table_in_enum_order());

constexpr const KernelInfo& kernel_info(Kernel kernel) { return kernel_table[kernel_index(kernel)]; }

// A string that tells apart any two sets from which compile() builds different code.
std::string kernel_set_key(const KernelSet& set);

// "P", "P_batch", "P_grad", ...
std::string kernel_symbol(std::string_view prefix, Kernel kernel);

// The C declaration of a kernel, without the final ';'.
std::string kernel_prototype(std::string_view prefix, Kernel kernel);

// Why `name` cannot name emitted functions (NAME, NAME_batch, ...), or empty
// where it can: it must be a C identifier that is not a keyword, not
// reserved, not a macro of the headers emitted C includes, and none of its
// functions may be one of the C library's (an object defining `sin` would
// replace libm's in every program linked with it).
std::string kernel_name_problem(std::string_view name);

// The name of the evaluator_ops.h function that encloses `op` (isocloud_iv_add, ...).
std::string interval_function(ir::Op op);

// Where an interval tape may skip the tests for empty arguments: an
// operation defined everywhere (a sum, a product, a power n >= 0, T_n) of
// operands that are empty only where an input is has the same bounds in its
// _nonempty form (evaluator_ops.h), which the JIT calls instead. The tape's
// outputs then take the inputs' emptiness from `reads`. A partial operation
// (sqrt, log, division, ...) or a NaN constant may make an empty interval of
// non-empty arguments, and the operations that use it keep their tests.
struct NonemptyOperations {
  NonemptyOperations() = default;  // none skips its test
  explicit NonemptyOperations(const ir::Tape& tape);
  std::vector<bool> skips_test;        // per instruction
  std::vector<std::uint8_t> reads;  // per output: bit a for each input (x, y, z) it depends on
  bool any = false;                    // whether some instruction skips its test
};

// Whether the enclosure of `in` may be empty where no argument is: a
// partial operation's (sqrt, log, division, asin, acos, pow, a negative
// power) or a NaN constant's.
bool may_be_empty_of_nonempty(const ir::Instruction& in);

// The _nonempty form of `in`'s interval function; `in` must have one.
std::string nonempty_interval_function(const ir::Instruction& in);

// What the generators translate: the expression, and the expression with its
// gradient, both as tapes (for interval code) and as scalar programs.
struct KernelSources {
  ir::Tape value;          // root f
  ir::Tape with_gradient;  // roots f, df/dx, df/dy, df/dz (f alone if no kernel needs the gradient)
  ScalarProgram value_program;
  ScalarProgram gradient_program;
  // Whether the mean-value kernels compute the mean-value form. They give the
  // natural enclosure instead where the form is invalid (it needs f
  // continuous: not with sign, or atan2, which jumps across the negative x
  // axis), cannot help (where each variable occurs once in f, the natural
  // enclosure is already the exact range, up to rounding, as for
  // T(n, x) + T(n, y) + T(n, z)), or does not pay (with_gradient longer
  // than max_mean_value_instructions).
  bool use_mean_value;
  // Whether the ray kernel computes the mean-value form in the ray parameter
  // and the slope: where f is continuous and with_gradient is no longer than
  // max_mean_value_instructions. Unlike use_mean_value it does not wait for a
  // variable to occur twice: along a ray the parameter occurs in all three
  // coordinates, so even T(n, x) + T(n, y) + T(n, z) gains from it.
  bool use_ray_form;
};

// The longest tape of f with its gradient for which the mean-value kernels
// compute the mean-value form. Past it, the vectorised kernel's compile time
// (LLVM's loop vectoriser grows faster than the loop body) and its cost per
// box outweigh what it prunes: for K = -1 on Boy's surface (872
// instructions) it took 10 s to compile and made the engine 3 times slower
// than the natural enclosure alone, for 2% fewer plotting nodes.
inline constexpr std::size_t max_mean_value_instructions = 512;

// The most instructions the JIT compiles for one expression, over the
// programs of the kernels asked for; past it, it refuses at once. Compiling
// long programs takes about half a millisecond an instruction
// (`isocloud-bench compile`), so this is some 15 s, while the interpreter
// evaluates an expression of any length without compiling.
inline constexpr std::size_t max_compiled_instructions = 32768;

// Whether the mean-value kernels of f compute the mean-value form
// (KernelSources::use_mean_value); `graph` gains f's gradient.
bool mean_value_form_applies(ir::Graph& graph, ir::NodeId f);

// Differentiates f in `graph` (which gains the derivative nodes) where the
// kernels need its gradient.
KernelSources kernel_sources(ir::Graph& graph, ir::NodeId f, const KernelSet& kernels = {});

}  // namespace isocloud::codegen
