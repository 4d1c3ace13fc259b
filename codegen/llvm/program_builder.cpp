#include "program_builder.h"

#include <algorithm>
#include <unordered_map>

namespace isocloud::codegen::llvm_backend {

namespace {

using ir::Op;

std::vector<Lanes> operand_values(const ir::Instruction& in, const std::vector<Lanes>& slots) {
  const OperandSlots ops = operand_slots(in);
  std::vector<Lanes> values;
  for (int i = 0; i < ops.count; ++i) values.push_back(slots[ops.slot[i]]);
  return values;
}

bool made_anywhere(const ir::Instruction& in) { return in.op == Op::Const || in.op == Op::Var; }

std::size_t spill_bytes(std::size_t slots, unsigned width) { return slots * vector_width * width * sizeof(double); }

// The slot of each value of p in the spill array (ProgramBuilder::Parts);
// `count` becomes the number of slots.
std::vector<std::int64_t> spill_slots(const Program& p, std::size_t& count) {
  const std::size_t length = ProgramBuilder::part_length;
  std::vector<bool> passed(p.code.size(), false);
  for (std::size_t k = 0; k < p.code.size(); ++k) {
    const OperandSlots ops = operand_slots(p.code[k]);
    for (int i = 0; i < ops.count; ++i) {
      const std::uint32_t s = ops.slot[i];
      if (s / length != k / length && !made_anywhere(p.code[s])) passed[s] = true;
    }
  }
  for (std::uint32_t o : p.outputs) passed[o] = true;
  std::vector<std::int64_t> slot(p.code.size(), -1);
  count = 3;
  for (std::size_t k = 0; k < p.code.size(); ++k) {
    if (passed[k]) slot[k] = static_cast<std::int64_t>(count++);
  }
  return slot;
}

}  // namespace

ProgramBuilder::ProgramBuilder(llvm::Module& module, llvm::IRBuilder<>& b, std::string prefix)
    : module_(module), b_(b), context_(module.getContext()), prefix_(std::move(prefix)),
      f64_(llvm::Type::getDoubleTy(context_)), i64_(llvm::Type::getInt64Ty(context_)),
      ptr_(llvm::PointerType::getUnqual(context_)) {}

std::vector<Lanes> ProgramBuilder::lower(const Program& p, const std::vector<Lanes>& inputs) {
  if (fits_one_function(p.code)) {
    std::vector<Lanes> slots;
    slots.reserve(p.code.size());
    for (const ir::Instruction& in : p.code) slots.push_back(p.emit(in, operand_values(in, slots), inputs));
    std::vector<Lanes> out;
    for (std::uint32_t o : p.outputs) out.push_back(slots[o]);
    return out;
  }
  const Parts& parts = parts_of(p);
  llvm::Value* spill = spill_array(parts, p.width);
  llvm::Value* first = llvm::ConstantInt::get(i64_, 0);
  for (unsigned a = 0; a < 3; ++a) store_spilled(inputs[a], spill, a, first);
  for (llvm::Function* part : parts.functions) b_.CreateCall(part, {llvm::ConstantInt::get(i64_, 1), spill});
  std::vector<Lanes> out;
  for (std::uint32_t o : p.outputs) out.push_back(load_spilled(spill, parts.slot[o], first, p.width));
  return out;
}

void ProgramBuilder::block_loop(const Program& p, llvm::Value* n, const ElementInputs& inputs,
                                const ElementOutputs& outputs) {
  const Parts& parts = parts_of(p);
  llvm::Value* spill = spill_array(parts, p.width);
  llvm::Value* const size = llvm::ConstantInt::get(i64_, vector_width);
  llvm::Value* blocks = b_.CreateUDiv(b_.CreateAdd(n, llvm::ConstantInt::get(i64_, vector_width - 1)), size);
  counted_loop(b_, blocks, [&](llvm::Value* k) {
    llvm::Value* first = b_.CreateMul(k, size);
    llvm::Value* m = b_.CreateBinaryIntrinsic(llvm::Intrinsic::umin, size, b_.CreateSub(n, first));
    counted_loop(b_, m, [&](llvm::Value* j) {
      const std::vector<Lanes> in = inputs(b_.CreateAdd(first, j));
      for (unsigned a = 0; a < 3; ++a) store_spilled(in[a], spill, a, j);
    }, no_vectorization(context_));
    for (llvm::Function* part : parts.functions) b_.CreateCall(part, {m, spill});
    counted_loop(b_, m, [&](llvm::Value* j) {
      std::vector<Lanes> out;
      for (std::uint32_t o : p.outputs) out.push_back(load_spilled(spill, parts.slot[o], j, p.width));
      outputs(b_.CreateAdd(first, j), out);
    }, no_vectorization(context_));
  }, no_vectorization(context_));
}

// Built once per program, so that all kernels of one program share them.
const ProgramBuilder::Parts& ProgramBuilder::parts_of(const Program& p) {
  auto [entry, is_new] = parts_.try_emplace(std::pair{p.code.data(), p.vectorized});
  Parts& parts = entry->second;
  if (!is_new) return parts;
  parts.slot = spill_slots(p, parts.slots);
  const std::size_t length = ProgramBuilder::part_length;
  for (std::size_t begin = 0; begin < p.code.size(); begin += length)
    parts.functions.push_back(part(p, parts.slot, begin, std::min(p.code.size(), begin + length)));
  return parts;
}

// void part(i64 m, double* spill): instructions [begin, end) of p, for the
// m <= vector_width elements of the spill array, in a loop (vectorised where
// p is).
llvm::Function* ProgramBuilder::part(const Program& p, const std::vector<std::int64_t>& slot, std::size_t begin,
                                     std::size_t end) {
  auto* f = llvm::Function::Create(llvm::FunctionType::get(llvm::Type::getVoidTy(context_), {i64_, ptr_}, false),
                                   llvm::GlobalValue::InternalLinkage, prefix_ + "_part" + std::to_string(part_count_++),
                                   module_);
  f->addFnAttr(llvm::Attribute::NoUnwind);
  f->addFnAttr(llvm::Attribute::NoInline);
  f->addFnAttr("prefer-vector-width", "512");
  f->addParamAttr(1, llvm::Attribute::NoAlias);
  const llvm::IRBuilderBase::InsertPointGuard resume(b_);
  b_.SetInsertPoint(llvm::BasicBlock::Create(context_, "entry", f));
  keeps_calls_ = !p.vectorized;
  llvm::Value* spill = f->getArg(1);
  counted_loop(b_, f->getArg(0), [&](llvm::Value* j) {
    std::vector<Lanes> inputs;
    for (unsigned a = 0; a < 3; ++a) inputs.push_back(load_spilled(spill, a, j, p.width));
    std::vector<Lanes> local(end - begin);
    std::unordered_map<std::uint32_t, Lanes> earlier;  // values made before this part, as used here
    auto value = [&](std::uint32_t k) -> const Lanes& {
      if (k >= begin) return local[k - begin];
      auto [known, is_new] = earlier.try_emplace(k);
      if (is_new) known->second = slot[k] < 0 ? p.emit(p.code[k], {}, inputs) : load_spilled(spill, slot[k], j, p.width);
      return known->second;
    };
    for (std::size_t k = begin; k < end; ++k) {
      const ir::Instruction& in = p.code[k];
      const OperandSlots ops = operand_slots(in);
      std::vector<Lanes> operands;
      for (int i = 0; i < ops.count; ++i) operands.push_back(value(ops.slot[i]));
      local[k - begin] = p.emit(in, operands, inputs);
      if (slot[k] >= 0) store_spilled(local[k - begin], spill, slot[k], j);
    }
  }, p.vectorized ? vectorize_with_masked_tail(context_) : no_vectorization(context_));
  keeps_calls_ = false;
  b_.CreateRetVoid();
  return f;
}

// Element j's lane of `slot` in a spill array: each slot's lanes are runs
// of vector_width doubles, so that a part's loop reads and writes every
// array with unit stride, which the vectoriser proves independent.
llvm::Value* ProgramBuilder::spilled_at(llvm::Value* spill, std::int64_t slot, llvm::Value* j, unsigned width,
                                        unsigned lane) {
  const std::uint64_t run = static_cast<std::uint64_t>(slot) * width + lane;
  return b_.CreateGEP(f64_, spill, b_.CreateAdd(llvm::ConstantInt::get(i64_, run * vector_width), j));
}

Lanes ProgramBuilder::load_spilled(llvm::Value* spill, std::int64_t slot, llvm::Value* j, unsigned width) {
  Lanes v;
  for (unsigned lane = 0; lane < width; ++lane) v.push_back(b_.CreateLoad(f64_, spilled_at(spill, slot, j, width, lane)));
  return v;
}

void ProgramBuilder::store_spilled(const Lanes& v, llvm::Value* spill, std::int64_t slot, llvm::Value* j) {
  const auto width = static_cast<unsigned>(v.size());
  for (unsigned lane = 0; lane < width; ++lane) b_.CreateStore(v[lane], spilled_at(spill, slot, j, width, lane));
}

// A spill array on the heap (a long program's may pass megabytes), taken
// in the entry block of the function being built and freed at its returns
// (free_spill_arrays).
llvm::Value* ProgramBuilder::spill_array(const Parts& parts, unsigned width) {
  llvm::Function* f = b_.GetInsertBlock()->getParent();
  llvm::BasicBlock& entry = f->getEntryBlock();
  llvm::IRBuilder<> at_entry(&entry, entry.getFirstInsertionPt());
  llvm::Value* array = at_entry.CreateCall(checked_malloc(), {llvm::ConstantInt::get(i64_, spill_bytes(parts.slots, width))});
  heap_arrays_.push_back({f, array});
  return array;
}

// ptr checked_malloc(i64 bytes): malloc, stopping the process at once
// where it fails (as std::bad_alloc would) rather than writing through null.
llvm::Function* ProgramBuilder::checked_malloc() {
  if (llvm::Function* made = module_.getFunction(prefix_ + "_malloc")) return made;
  auto* f = llvm::Function::Create(llvm::FunctionType::get(ptr_, {i64_}, false), llvm::GlobalValue::InternalLinkage,
                                   prefix_ + "_malloc", module_);
  auto malloc = module_.getOrInsertFunction("malloc", llvm::FunctionType::get(ptr_, {i64_}, false));
  llvm::IRBuilder<> b(llvm::BasicBlock::Create(context_, "entry", f));
  llvm::Value* p = b.CreateCall(malloc, {f->getArg(0)});
  auto* fails = llvm::BasicBlock::Create(context_, "fails", f);
  auto* done = llvm::BasicBlock::Create(context_, "done", f);
  b.CreateCondBr(b.CreateIsNull(p), fails, done);
  b.SetInsertPoint(fails);
  b.CreateIntrinsic(llvm::Intrinsic::trap, {}, {});
  b.CreateUnreachable();
  b.SetInsertPoint(done);
  b.CreateRet(p);
  return f;
}

void ProgramBuilder::free_spill_arrays() {
  auto free = module_.getOrInsertFunction("free", llvm::FunctionType::get(llvm::Type::getVoidTy(context_), {ptr_}, false));
  for (auto [f, array] : heap_arrays_) {
    for (llvm::BasicBlock& bb : *f) {
      if (auto* ret = llvm::dyn_cast<llvm::ReturnInst>(bb.getTerminator())) llvm::IRBuilder<>(ret).CreateCall(free, {array});
    }
  }
  heap_arrays_.clear();
}

}  // namespace isocloud::codegen::llvm_backend
