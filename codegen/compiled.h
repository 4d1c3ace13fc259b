// JIT-compiled evaluators of one expression: point, batch, gradient,
// interval and mean-value form (see kernels.h), for the host CPU, as raw
// function pointers. evaluator.h wraps them (and the other back ends) behind
// one interface.
#pragma once

#include <cstddef>
#include <memory>

#include "isocloud/codegen/kernel_addresses.h"
#include "isocloud/ir/graph.h"

namespace isocloud::codegen {

class CompiledExpression {
 public:
  CompiledExpression(std::shared_ptr<const void> code, const Kernels& kernels) : code_(std::move(code)), kernels_(kernels) {}

  const Kernels& kernels() const { return kernels_; }
  double operator()(double x, double y, double z) const { return kernels_.point()(x, y, z); }
  isocloud_interval interval(isocloud_interval x, isocloud_interval y, isocloud_interval z) const { return kernels_.interval()(x, y, z); }
  isocloud_interval mean_value(isocloud_interval x, isocloud_interval y, isocloud_interval z) const { return kernels_.mean_value()(x, y, z); }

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
