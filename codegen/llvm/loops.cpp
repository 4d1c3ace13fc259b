#include "loops.h"

namespace isocloud::codegen::llvm_backend {

void counted_loop(llvm::IRBuilder<>& b, llvm::Value* count, const std::function<void(llvm::Value*)>& body,
                  llvm::MDNode* hints) {
  llvm::LLVMContext& context = b.getContext();
  llvm::Type* i64 = b.getInt64Ty();
  llvm::Function* f = b.GetInsertBlock()->getParent();
  llvm::BasicBlock* before = b.GetInsertBlock();
  auto* header = llvm::BasicBlock::Create(context, "loop", f);
  auto* exit = llvm::BasicBlock::Create(context, "exit", f);
  b.CreateCondBr(b.CreateICmpEQ(count, llvm::ConstantInt::get(i64, 0)), exit, header);
  b.SetInsertPoint(header);
  llvm::PHINode* i = b.CreatePHI(i64, 2);
  i->addIncoming(llvm::ConstantInt::get(i64, 0), before);
  body(i);
  llvm::Value* next = b.CreateAdd(i, llvm::ConstantInt::get(i64, 1), "", true, true);
  i->addIncoming(next, b.GetInsertBlock());
  b.CreateCondBr(b.CreateICmpULT(next, count), header, exit)->setMetadata(llvm::LLVMContext::MD_loop, hints);
  b.SetInsertPoint(exit);
}

namespace {

llvm::MDNode* loop_metadata(llvm::LLVMContext& context, llvm::ArrayRef<llvm::Metadata*> options) {
  llvm::SmallVector<llvm::Metadata*, 4> operands = {nullptr};
  operands.append(options.begin(), options.end());
  llvm::MDNode* loop = llvm::MDNode::getDistinct(context, operands);
  loop->replaceOperandWith(0, loop);
  return loop;
}

llvm::Metadata* option(llvm::LLVMContext& context, const char* name, llvm::Constant* value) {
  return llvm::MDNode::get(context, {llvm::MDString::get(context, name), llvm::ConstantAsMetadata::get(value)});
}

}  // namespace

// Masked rather than scalar remainders, since the engine calls the batch
// kernels on a few to a few dozen elements. The width is given, so the
// vectoriser plans one width instead of costing each: for a long interval
// kernel, K = -1 on Boy's surface, that took compiling from 1.9 to 1.1 s.
llvm::MDNode* vectorize_with_masked_tail(llvm::LLVMContext& context) {
  llvm::Type* i1 = llvm::Type::getInt1Ty(context);
  llvm::Type* i32 = llvm::Type::getInt32Ty(context);
  return loop_metadata(context, {option(context, "llvm.loop.vectorize.predicate.enable", llvm::ConstantInt::get(i1, 1)),
                                 option(context, "llvm.loop.interleave.count", llvm::ConstantInt::get(i32, 1)),
                                 option(context, "llvm.loop.vectorize.width", llvm::ConstantInt::get(i32, vector_width))});
}

llvm::MDNode* no_vectorization(llvm::LLVMContext& context) {
  return loop_metadata(context, {option(context, "llvm.loop.vectorize.enable",
                                        llvm::ConstantInt::get(llvm::Type::getInt1Ty(context), 0))});
}

}  // namespace isocloud::codegen::llvm_backend
