// One interface to the evaluators of an expression, whichever back end made
// them: the interpreter (the reference), the LLVM JIT, or emitted C compiled
// by the system C compiler. docs/backends.md says how far they agree.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string_view>

#include "isocloud/codegen/evaluator_ops.h"
#include "isocloud/codegen/kernels.h"
#include "isocloud/ir/graph.h"

namespace isocloud::codegen {

enum class Backend { Interpreter, Jit, EmittedC };

inline constexpr Backend all_backends[] = {Backend::Interpreter, Backend::Jit, Backend::EmittedC};

// "interpreter", "jit", "emitted-c".
std::optional<Backend> parse_backend(std::string_view name);
std::string_view backend_name(Backend backend);

// The kernels of kernels.h for one expression. Pure: every method may be
// called from any number of threads at once. Calling a kernel that was not
// asked for throws std::logic_error. The interval methods enclose f over the
// box (NaN bounds: f is defined nowhere in it); the mean-value methods give
// the mean-value form intersected with the natural enclosure, never wider.
class Evaluator {
 public:
  virtual ~Evaluator() = default;
  virtual Backend backend() const = 0;
  virtual double point(double x, double y, double z) const = 0;
  virtual void batch(std::size_t n, const double* x, const double* y, const double* z, double* out) const = 0;
  // Returns the value and writes the gradient.
  virtual double gradient(double x, double y, double z, double grad[3]) const = 0;
  virtual void gradient_batch(std::size_t n, const double* x, const double* y, const double* z, double* value,
                              double* gx, double* gy, double* gz) const = 0;
  virtual isocloud_interval interval(isocloud_interval x, isocloud_interval y, isocloud_interval z) const = 0;
  virtual void interval_batch(std::size_t n, const isocloud_interval* x, const isocloud_interval* y,
                              const isocloud_interval* z, isocloud_interval* out) const = 0;
  virtual isocloud_interval mean_value(isocloud_interval x, isocloud_interval y, isocloud_interval z) const = 0;
  virtual void mean_value_batch(std::size_t n, const isocloud_interval* x, const isocloud_interval* y,
                                const isocloud_interval* z, isocloud_interval* out) const = 0;
  // What the mean-value form is built from, in 5 n intervals (kernels.h, KernelSet::mean_value_parts).
  virtual void mean_value_parts(std::size_t n, const isocloud_interval* x, const isocloud_interval* y,
                                const isocloud_interval* z, isocloud_interval* parts) const = 0;
  // The ray kernel (kernels.h, KernelSet::ray): for each i < n, value[i]
  // encloses f(o + s d) over s in t[i] and slope[i] its derivative in s
  // ([-inf, inf] where unknown), with ray = {ox, oy, oz, dx, dy, dz}.
  virtual void ray_batch(std::size_t n, const double ray[6], const isocloud_interval* t, isocloud_interval* value,
                         isocloud_interval* slope) const = 0;
  // Whether the mean-value methods give the natural enclosure
  // (KernelSources::use_mean_value): calling them adds nothing.
  virtual bool mean_value_is_natural() const = 0;
};

// Prepares the kernels in `kernels` for f with the chosen back end; `graph`
// gains f's derivative nodes. The JIT reuses code compiled for the same
// expression (compile()); emitted C is compiled afresh each time. Thread-safe.
// Throws std::runtime_error where the back end fails (LLVM, or a missing or
// failing C compiler).
std::shared_ptr<const Evaluator> make_evaluator(ir::Graph& graph, ir::NodeId f, const KernelSet& kernels,
                                                Backend backend);

}  // namespace isocloud::codegen
