// Builds the kernels of kernels.h as LLVM functions, from the same scalar
// programs and tapes that the C back end writes out.
#pragma once

#include <string_view>
#include <vector>

#include <llvm/IR/Module.h>

#include "isocloud/codegen/kernels.h"

namespace isocloud::codegen::llvm_backend {

// Kernels that call only each other, so that each group can be compiled in
// a module of its own, on a thread of its own: f's point and batch
// kernels, and each further pair that a KernelSet asks for. Where f has 64
// instructions or more, the vectorised mean-value batch kernel calls a
// function of a group of its own for F(c) at the boxes' centres: a quarter of
// the form's code, and the form alone took as long to compile as all the
// other groups together (Boy's surface).
enum class KernelGroup { Values, Gradient, Interval, MeanValue, MeanValueParts, Ray, MeanValueCentres };

// The groups that build `set`'s kernels of `sources`, in the order of the
// kernel table, with the centres (not in it) before the interval groups:
// from the last, they cost the most.
std::vector<KernelGroup> kernel_groups(const KernelSources& sources, const KernelSet& set);

// Links evaluator_ops.h (as bitcode) into `module` and defines the kernels
// of `groups` (of `set`), with names from `prefix`. The module must be
// prepared for its target (prepare_module) first. Refuses a formula past
// max_compiled_instructions over the whole set.
void build_kernels(llvm::Module& module, const KernelSources& sources, std::string_view prefix, const KernelSet& set,
                   const std::vector<KernelGroup>& groups);

}  // namespace isocloud::codegen::llvm_backend
