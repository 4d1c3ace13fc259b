#include "isocloud/codegen/evaluator.h"

#include <stdexcept>
#include <string>

#include "backends.h"
#include "isocloud/codegen/compiled.h"

namespace isocloud::codegen {

std::optional<Backend> parse_backend(std::string_view name) {
  for (Backend b : all_backends) {
    if (name == backend_name(b)) return b;
  }
  return std::nullopt;
}

std::string_view backend_name(Backend backend) {
  switch (backend) {
    case Backend::Interpreter: return "interpreter";
    case Backend::Jit: return "jit";
    case Backend::EmittedC: return "emitted-c";
  }
  return "unknown";
}

void throw_kernel_not_built(Kernel kernel) {
  throw std::logic_error("the kernel " + kernel_symbol("f", kernel) + " was not asked for");
}

std::shared_ptr<const Evaluator> make_evaluator(ir::Graph& graph, ir::NodeId f, const KernelSet& kernels,
                                                Backend backend) {
  switch (backend) {
    case Backend::Interpreter: return make_interpreter_evaluator(graph, f, kernels);
    case Backend::EmittedC: return make_emitted_c_evaluator(graph, f, kernels);
    case Backend::Jit: {
      auto compiled = compile(graph, f, kernels);
      return make_native_evaluator(Backend::Jit, compiled->kernels(), compiled);
    }
  }
  throw std::logic_error("unknown back end");
}

}  // namespace isocloud::codegen
