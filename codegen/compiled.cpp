#include "isocloud/codegen/compiled.h"

#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "isocloud/codegen/kernels.h"
#include "llvm/jit_engine.h"
#include "llvm/kernel_builder.h"
#include "isocloud/ir/printer.h"

namespace isocloud::codegen {

namespace {

std::shared_ptr<const CompiledExpression> compile_now(ir::Graph& graph, ir::NodeId f, const KernelSet& set) {
  auto& engine = llvm_backend::JitEngine::instance();
  const std::string prefix = engine.unique_prefix();
  auto [context, module] = engine.new_module(prefix);
  const KernelSources sources = kernel_sources(graph, f, set);
  llvm_backend::build_kernels(*module, sources, prefix, set);
  const std::vector<Kernel> built = set.kernels();
  std::vector<std::string> symbols;
  for (Kernel k : built) symbols.push_back(kernel_symbol(prefix, k));
  std::vector<void*> found;
  auto code = engine.load(std::move(context), std::move(module), symbols, found);
  Kernels kernels;
  for (std::size_t i = 0; i < built.size(); ++i) kernels.address[kernel_index(built[i])] = found[i];
  kernels.mean_value_is_natural = !sources.use_mean_value;
  return std::make_shared<const CompiledExpression>(std::move(code), kernels);
}

}  // namespace

std::shared_ptr<const CompiledExpression> compile(ir::Graph& graph, ir::NodeId f, const KernelSet& set) {
  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<const CompiledExpression>> cache;
  // The printed formula is the structure of f, independent of node ids.
  const std::string key = kernel_set_key(set) + ir::to_formula(graph, f, " ");
  std::lock_guard lock(mutex);
  if (auto cached = cache[key].lock()) return cached;
  auto compiled = compile_now(graph, f, set);
  std::erase_if(cache, [](const auto& entry) { return entry.second.expired(); });
  cache[key] = compiled;
  return compiled;
}

}  // namespace isocloud::codegen
