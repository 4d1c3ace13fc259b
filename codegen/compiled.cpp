#include "isocloud/codegen/compiled.h"

#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "isocloud/codegen/kernels.h"
#include "cached_kernels.h"
#include "isocloud/codegen/kernel_cache.h"
#include "jit_module.h"
#include "isocloud/ir/printer.h"

namespace isocloud::codegen {

namespace {

// From the kernel cache where it is on and has them or can store them;
// otherwise compiled into this process's JIT.
JitCode load_kernels(ir::Graph& graph, ir::NodeId f, const KernelSet& set, const std::string& formula,
                     bool& mean_value_is_natural) {
  const bool cached = kernel_cache_settings().enabled;
  const std::string tag = cached ? cache_tag(formula, set) : "";
  if (cached) {
    if (auto hit = load_cached(tag, set)) {
      count_compile(true);
      mean_value_is_natural = hit->mean_value_is_natural;
      return std::move(hit->code);
    }
  }
  const KernelSources sources = kernel_sources(graph, f, set);
  mean_value_is_natural = !sources.use_mean_value;
  count_compile(false);
  if (cached) {
    if (auto stored = compile_cached(tag, sources, set)) return std::move(stored->code);
  }
  return jit_module().load(sources, set);
}

std::shared_ptr<const CompiledExpression> compile_now(ir::Graph& graph, ir::NodeId f, const KernelSet& set,
                                                      const std::string& formula) {
  Kernels kernels;
  JitCode loaded = load_kernels(graph, f, set, formula, kernels.mean_value_is_natural);
  const std::vector<Kernel> built = set.kernels();
  for (std::size_t i = 0; i < built.size(); ++i) kernels.address[kernel_index(built[i])] = loaded.addresses[i];
  return std::make_shared<const CompiledExpression>(std::move(loaded.code), kernels);
}

}  // namespace

std::shared_ptr<const CompiledExpression> compile(ir::Graph& graph, ir::NodeId f, const KernelSet& set) {
  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<const CompiledExpression>> cache;
  // The printed formula is the structure of f, independent of node ids.
  const std::string formula = ir::to_formula(graph, f, " ");
  const std::string key = kernel_set_key(set) + formula;
  std::lock_guard lock(mutex);
  if (auto cached = cache[key].lock()) return cached;
  auto compiled = compile_now(graph, f, set, formula);
  std::erase_if(cache, [](const auto& entry) { return entry.second.expired(); });
  cache[key] = compiled;
  return compiled;
}

}  // namespace isocloud::codegen
