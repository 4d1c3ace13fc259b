// The host target for generated code, and the optimisation pipeline built
// with its TargetMachine (without it the loop vectoriser has no cost model
// and batch code stays scalar: measured 3.4 to 8 times slower).
#pragma once

#include <memory>

#include <llvm/IR/Module.h>
#include <llvm/Target/TargetMachine.h>

namespace isocloud::codegen::llvm_backend {

// A TargetMachine for the host CPU and all its features, generating code at
// `level`; position-independent code when `pic` (for emitted objects and
// shared libraries). Initialises LLVM's native target once.
std::unique_ptr<llvm::TargetMachine> host_target_machine(bool pic,
                                                         llvm::CodeGenOptLevel level = llvm::CodeGenOptLevel::Aggressive);

// Gives the module the machine's data layout and triple, and its context a
// diagnostic handler that keeps the optimisers' remarks to itself.
void prepare_module(llvm::Module& module, const llvm::TargetMachine& machine);

// Standard: LLVM's O3 pipeline for the machine. BoxBlocks: a shorter one
// for modules that hold only vectorised interval batch kernels (KernelSet::
// vectorized_intervals), whose optimisation takes most of a cold compile.
enum class Pipeline { Standard, BoxBlocks };

// Optimises the module with `pipeline`. Throws std::runtime_error if the
// module does not verify.
void optimize(llvm::Module& module, llvm::TargetMachine& machine, Pipeline pipeline);

}  // namespace isocloud::codegen::llvm_backend
