// JIT-compiled evaluators of one expression: point, batch, gradient,
// interval and mean-value form (see kernels.h), for the host CPU.
#pragma once

#include <cstddef>
#include <memory>

#include "isocloud/codegen/evaluator_ops.h"
#include "isocloud/codegen/kernels.h"
#include "isocloud/ir/graph.h"

namespace isocloud::codegen {

using PointFn = double (*)(double x, double y, double z);
using BatchFn = void (*)(std::size_t n, const double* x, const double* y, const double* z, double* out);
using GradientFn = double (*)(double x, double y, double z, double grad[3]);
using GradientBatchFn = void (*)(std::size_t n, const double* x, const double* y, const double* z, double* value,
                                 double* gx, double* gy, double* gz);
using IntervalFn = isocloud_interval (*)(isocloud_interval x, isocloud_interval y, isocloud_interval z);
using IntervalBatchFn = void (*)(std::size_t n, const isocloud_interval* x, const isocloud_interval* y, const isocloud_interval* z, isocloud_interval* out);

// The raw functions, for hot loops. Every one is pure and may be called
// from any number of threads at once. Those not compiled are null.
struct Kernels {
  PointFn point;
  BatchFn batch;
  GradientFn gradient;
  GradientBatchFn gradient_batch;
  // Encloses f over the box (the range over the points where f is defined;
  // NaN bounds where it is defined nowhere). Sound: rounding is outward.
  IntervalFn interval;
  IntervalBatchFn interval_batch;
  // The mean-value form F(c) + G(X).(X - c), intersected with `interval`:
  // as sound, and much tighter on small boxes.
  IntervalFn mean_value;
  IntervalBatchFn mean_value_batch;
  // The mean-value kernels give the natural enclosure (kernels.h,
  // KernelSources::use_mean_value): calling them adds nothing.
  bool mean_value_is_natural;
};

class CompiledExpression {
 public:
  CompiledExpression(std::shared_ptr<const void> code, const Kernels& kernels) : code_(std::move(code)), kernels_(kernels) {}

  const Kernels& kernels() const { return kernels_; }
  double operator()(double x, double y, double z) const { return kernels_.point(x, y, z); }
  isocloud_interval interval(isocloud_interval x, isocloud_interval y, isocloud_interval z) const { return kernels_.interval(x, y, z); }
  isocloud_interval mean_value(isocloud_interval x, isocloud_interval y, isocloud_interval z) const { return kernels_.mean_value(x, y, z); }

 private:
  std::shared_ptr<const void> code_;  // keeps the machine code alive
  Kernels kernels_;
};

// Compiles the evaluators of f in `kernels`, differentiating it in `graph`
// (which gains the derivative nodes). An expression already compiled in this
// process with the same kernels, and still in use, is not compiled again.
// Thread-safe. Throws std::runtime_error if LLVM fails.
std::shared_ptr<const CompiledExpression> compile(ir::Graph& graph, ir::NodeId f, const KernelSet& kernels = {});

}  // namespace isocloud::codegen
