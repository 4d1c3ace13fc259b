#include "isocloud/codegen/compiled.h"

#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "isocloud/codegen/kernels.h"
#include "isocloud/codegen/llvm/jit_engine.h"
#include "isocloud/codegen/llvm/kernel_builder.h"
#include "isocloud/ir/printer.h"

namespace isocloud::codegen {

namespace {

template <class F>
F as(void* address) {
  return reinterpret_cast<F>(address);
}

std::shared_ptr<const CompiledExpression> compile_now(ir::Graph& graph, ir::NodeId f, const KernelSet& set) {
  auto& engine = llvm_backend::JitEngine::instance();
  const std::string prefix = engine.unique_prefix();
  auto [context, module] = engine.new_module(prefix);
  const KernelSources sources = kernel_sources(graph, f, set);
  llvm_backend::build_kernels(*module, sources, prefix, set);
  std::vector<std::string> symbols;
  for (Kernel k : all_kernels) {
    if (set.contains(k)) symbols.push_back(kernel_symbol(prefix, k));
  }
  std::vector<void*> found;
  auto code = engine.load(std::move(context), std::move(module), symbols, found);
  std::vector<void*> a;  // in the order of all_kernels, null where not compiled
  for (std::size_t i = 0, next = 0; i < std::size(all_kernels); ++i) a.push_back(set.contains(all_kernels[i]) ? found[next++] : nullptr);
  const Kernels kernels{as<PointFn>(a[0]),         as<BatchFn>(a[1]),    as<GradientFn>(a[2]),
                        as<GradientBatchFn>(a[3]), as<IntervalFn>(a[4]), as<IntervalBatchFn>(a[5]),
                        as<IntervalFn>(a[6]),      as<IntervalBatchFn>(a[7]), !sources.use_mean_value};
  return std::make_shared<const CompiledExpression>(std::move(code), kernels);
}

}  // namespace

std::shared_ptr<const CompiledExpression> compile(ir::Graph& graph, ir::NodeId f, const KernelSet& set) {
  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<const CompiledExpression>> cache;
  // The printed formula is the structure of f, independent of node ids.
  const std::string key = std::to_string(set.gradient) + std::to_string(set.interval) +
                          std::to_string(set.mean_value) + std::to_string(set.vectorized_intervals) +
                          ir::to_formula(graph, f, " ");
  std::lock_guard lock(mutex);
  if (auto cached = cache[key].lock()) return cached;
  auto compiled = compile_now(graph, f, set);
  std::erase_if(cache, [](const auto& entry) { return entry.second.expired(); });
  cache[key] = compiled;
  return compiled;
}

}  // namespace isocloud::codegen
