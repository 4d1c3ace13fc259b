#include "isocloud/codegen/evaluator.h"

#include <chrono>
#include <stdexcept>
#include <string>

#include "backends.h"
#include "cached_kernels.h"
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

namespace {

std::shared_ptr<const Evaluator> make_backend_evaluator(ir::Graph& graph, ir::NodeId f, const KernelSet& kernels,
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

// Adds a call's seconds to compile_stats() however it ends.
class CompileTimer {
 public:
  CompileTimer() : start_(std::chrono::steady_clock::now()) {}
  ~CompileTimer() { add_compile_seconds(std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count()); }
  CompileTimer(const CompileTimer&) = delete;
  CompileTimer& operator=(const CompileTimer&) = delete;

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

std::shared_ptr<const Evaluator> make_evaluator(ir::Graph& graph, ir::NodeId f, const KernelSet& kernels,
                                                Backend backend) {
  const CompileTimer timer;
  return make_backend_evaluator(graph, f, kernels, backend);
}

}  // namespace isocloud::codegen
