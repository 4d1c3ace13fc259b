// Counted loops for the kernels, with the hints the loop vectoriser reads.
#pragma once

#include <cstddef>
#include <functional>

#include <llvm/IR/IRBuilder.h>

namespace isocloud::codegen::llvm_backend {

// The doubles of the preferred 512-bit vector: the width batch loops are
// vectorised at, and the block a long program's parts run over.
inline constexpr std::size_t vector_width = 8;

// for (i = 0; i < count; ++i) body(i), with the loop metadata `hints`, in
// the function that `b` is building; `b` goes on after the loop.
void counted_loop(llvm::IRBuilder<>& b, llvm::Value* count, const std::function<void(llvm::Value*)>& body,
                  llvm::MDNode* hints);

// Loop metadata: vectorise at vector_width without interleaving, the
// remainder as one masked vector iteration.
llvm::MDNode* vectorize_with_masked_tail(llvm::LLVMContext& context);

// Loop metadata that keeps the loop scalar.
llvm::MDNode* no_vectorization(llvm::LLVMContext& context);

}  // namespace isocloud::codegen::llvm_backend
