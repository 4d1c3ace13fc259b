// The back ends behind make_evaluator (evaluator.h), one file each:
// interpreter_backend.cpp, emitted_c_backend.cpp, and the JIT through
// compile() (compiled.h); native_evaluator.cpp wraps raw kernel addresses.
#pragma once

#include <memory>

#include "isocloud/codegen/evaluator.h"
#include "isocloud/codegen/kernel_addresses.h"

namespace isocloud::codegen {

// Interprets f's tapes and scalar programs: no code generation.
std::shared_ptr<const Evaluator> make_interpreter_evaluator(ir::Graph& graph, ir::NodeId f, const KernelSet& kernels);

// c_source() compiled by the system C compiler into a temporary shared
// library and loaded; the library stays loaded while the evaluator lives.
std::shared_ptr<const Evaluator> make_emitted_c_evaluator(ir::Graph& graph, ir::NodeId f, const KernelSet& kernels);

// An Evaluator over raw addresses; `code` keeps the code behind them alive
// as long as the evaluator lives. Null addresses are kernels not asked for.
std::shared_ptr<const Evaluator> make_native_evaluator(Backend backend, const Kernels& kernels,
                                                       std::shared_ptr<const void> code);

// Throws the std::logic_error of a call to a kernel that was not asked for.
[[noreturn]] void throw_kernel_not_built(Kernel kernel);

}  // namespace isocloud::codegen
