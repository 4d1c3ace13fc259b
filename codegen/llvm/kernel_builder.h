// Builds the kernels of kernels.h as LLVM functions, from the same scalar
// programs and tapes that the C back end writes out.
#pragma once

#include <string_view>

#include <llvm/IR/Module.h>

#include "isocloud/codegen/kernels.h"

namespace isocloud::codegen::llvm_backend {

// Links evaluator_ops.h (as bitcode) into `module` and defines the kernels
// of `sources` in `set`, with names from `prefix`. The module must be
// prepared for its target (prepare_module) first.
void build_kernels(llvm::Module& module, const KernelSources& sources, std::string_view prefix,
                   const KernelSet& set = {});

}  // namespace isocloud::codegen::llvm_backend
