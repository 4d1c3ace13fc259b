#include "kernel_builder.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <span>
#include <unordered_map>
#include <stdexcept>
#include <vector>

#include <llvm/Bitcode/BitcodeReader.h>
#include <llvm/IR/IRBuilder.h>
#include <llvm/IR/InstIterator.h>
#include <llvm/IR/Intrinsics.h>
#include <llvm/Linker/Linker.h>
#include <llvm/Support/MemoryBuffer.h>

extern const unsigned char isocloud_evaluator_ops_bitcode[];
extern const std::size_t isocloud_evaluator_ops_bitcode_size;

namespace isocloud::codegen::llvm_backend {

namespace {

using ir::Op;

// evaluator_ops.h compiled to bitcode at build time.
std::unique_ptr<llvm::Module> evaluator_ops(llvm::LLVMContext& context) {
  const llvm::StringRef bytes(reinterpret_cast<const char*>(isocloud_evaluator_ops_bitcode),
                              isocloud_evaluator_ops_bitcode_size);
  auto ops = llvm::parseBitcodeFile(llvm::MemoryBufferRef(bytes, "evaluator_ops"), context);
  if (!ops) throw std::runtime_error("cannot read the built-in evaluator bitcode: " + llvm::toString(ops.takeError()));
  return std::move(*ops);
}

// Links in the evaluator_ops functions that the kernels call (and those they
// call), internalised and marked for inlining; the kernels' target
// attributes then apply to them.
void link_used_evaluator_ops(llvm::Module& module, std::unique_ptr<llvm::Module> ops) {
  ops->setDataLayout(module.getDataLayout());
  ops->setTargetTriple(module.getTargetTriple());
  std::vector<std::string> kernels;
  for (const llvm::Function& f : module) {
    if (!f.isDeclaration()) kernels.push_back(f.getName().str());
  }
  if (llvm::Linker::linkModules(module, std::move(ops), llvm::Linker::Flags::LinkOnlyNeeded))
    throw std::runtime_error("cannot link the evaluator bitcode");
  for (llvm::Function& f : module) {
    if (f.isDeclaration() || std::find(kernels.begin(), kernels.end(), f.getName()) != kernels.end()) continue;
    f.setLinkage(llvm::GlobalValue::InternalLinkage);
    f.removeFnAttr("target-cpu");
    f.removeFnAttr("target-features");
    f.removeFnAttr("tune-cpu");
    f.removeFnAttr(llvm::Attribute::NoInline);
    f.addFnAttr(llvm::Attribute::AlwaysInline);
  }
}

struct IntervalValue {
  llvm::Value* lo;
  llvm::Value* hi;
};

class KernelBuilder {
 public:
  KernelBuilder(llvm::Module& module, const llvm::Module& ops, std::string_view prefix)
      : module_(module), ops_(ops), context_(module.getContext()), b_(context_), prefix_(prefix),
        f64_(llvm::Type::getDoubleTy(context_)), i64_(llvm::Type::getInt64Ty(context_)),
        ptr_(llvm::PointerType::getUnqual(context_)), interval_(llvm::StructType::get(context_, {f64_, f64_})) {}

  void build(const KernelSources& s, const KernelSet& set) {
    refuse_past_limit(s, set);
    vectorized_intervals_ = set.vectorized_intervals;
    point(s.value_program);
    batch(s.value_program);
    if (set.contains(Kernel::Gradient)) {
      gradient(s.gradient_program);
      gradient_batch(s.gradient_program);
    }
    if (set.contains(Kernel::Interval)) interval_kernels(Kernel::Interval, Kernel::IntervalBatch, s, set, false);
    if (set.contains(Kernel::MeanValue)) interval_kernels(Kernel::MeanValue, Kernel::MeanValueBatch, s, set, true);
    if (set.contains(Kernel::RayBatch)) {
      // A loop that calls a long program's parts once an element is not vectorised.
      const ir::Tape& used = s.use_ray_form ? s.with_gradient : s.value;
      ray_batch(s, set.vectorized_intervals && fits_one_function(used.instructions()));
    }
    free_spill_arrays();
  }

  // See max_compiled_instructions.
  static void refuse_past_limit(const KernelSources& s, const KernelSet& set) {
    std::size_t n = s.value_program.instructions.size();
    if (set.contains(Kernel::Gradient)) n += s.gradient_program.instructions.size();
    const bool intervals = set.contains(Kernel::Interval) || set.contains(Kernel::MeanValue) || set.contains(Kernel::RayBatch);
    if (intervals) n += s.use_mean_value || s.use_ray_form ? s.with_gradient.instructions().size() : s.value.instructions().size();
    if (n > max_compiled_instructions)
      throw std::runtime_error("the formula is too long to compile: its kernels have " + std::to_string(n) +
                               " instructions, over the limit of " + std::to_string(max_compiled_instructions) +
                               "; the interpreter back end (--backend interpreter) evaluates it without compiling");
  }

  using IntervalBody = std::function<IntervalValue(const std::vector<IntervalValue>&)>;

  // A single-box and a batch kernel of the natural enclosure, or of the
  // mean-value form, with one copy of the interval code: in the batch loop
  // (vectorised; the single kernel calls it on one box) or in the single
  // kernel (which the batch loop calls). A long program has its own batch
  // kernel, whose parts are vectorised.
  void interval_kernels(Kernel single, Kernel batch, const KernelSources& s, const KernelSet& set, bool mean_value_form) {
    const IntervalBody body = [&](const std::vector<IntervalValue>& box) {
      return mean_value_form ? mean_value(s, box) : interval_tape(s.value, box)[0];
    };
    // Where the mean-value form applies, with_gradient is no longer than max_mean_value_instructions.
    if (!fits_one_function(s.value.instructions())) {
      single_kernel(single, body);
      long_interval_batch(batch, s.value);
    } else if (set.vectorized_intervals) {
      batch_loop(batch, body);
      single_through_batch(single, batch);
    } else {
      single_kernel(single, body);
      llvm::Function* one = module_.getFunction(kernel_symbol(prefix_, single));
      batch_loop(batch, [&](const std::vector<IntervalValue>& box) {
        llvm::Value* r = b_.CreateCall(one, {box[0].lo, box[0].hi, box[1].lo, box[1].hi, box[2].lo, box[2].hi});
        return IntervalValue{b_.CreateExtractValue(r, 0), b_.CreateExtractValue(r, 1)};
      });
    }
  }

 private:
  llvm::Function* define(Kernel kernel, llvm::Type* result, std::vector<llvm::Type*> params) {
    auto* type = llvm::FunctionType::get(result, params, false);
    auto* f = llvm::Function::Create(type, llvm::GlobalValue::ExternalLinkage, kernel_symbol(prefix_, kernel), module_);
    f->addFnAttr(llvm::Attribute::NoUnwind);
    f->addFnAttr("prefer-vector-width", "512");
    for (unsigned i = 0; i < params.size(); ++i) {
      if (params[i]->isPointerTy()) f->addParamAttr(i, llvm::Attribute::NoAlias);
    }
    b_.SetInsertPoint(llvm::BasicBlock::Create(context_, "entry", f));
    return f;
  }

  llvm::Value* constant(double v) { return llvm::ConstantFP::get(f64_, v); }

  llvm::FunctionCallee library(const char* name, int operands) {
    std::vector<llvm::Type*> params(static_cast<std::size_t>(operands), f64_);
    auto callee = module_.getOrInsertFunction(name, llvm::FunctionType::get(f64_, params, false));
    if (auto* f = llvm::dyn_cast<llvm::Function>(callee.getCallee())) {
      f->setDoesNotThrow();
      f->setWillReturn();
      f->setDoesNotAccessMemory();
    }
    return callee;
  }

  // A call to an evaluator_ops function, declared with its type in the bitcode.
  llvm::Value* helper(const std::string& name, llvm::ArrayRef<llvm::Value*> args) {
    const llvm::Function* definition = ops_.getFunction(name);
    if (definition == nullptr) throw std::logic_error("evaluator bitcode lacks " + name);
    llvm::CallInst* call = b_.CreateCall(module_.getOrInsertFunction(name, definition->getFunctionType()), args);
    if (calls_not_inlined_) call->setIsNoInline();
    return call;
  }

  llvm::Value* scalar_op(const ir::Instruction& in, llvm::Value* a, llvm::Value* b) {
    switch (in.op) {
      case Op::Add: return b_.CreateFAdd(a, b);
      case Op::Sub: return b_.CreateFSub(a, b);
      case Op::Mul: return b_.CreateFMul(a, b);
      case Op::Div: return b_.CreateFDiv(a, b);
      case Op::Neg: return b_.CreateFNeg(a);
      case Op::Sqrt: return b_.CreateUnaryIntrinsic(llvm::Intrinsic::sqrt, a);
      case Op::Abs: return b_.CreateUnaryIntrinsic(llvm::Intrinsic::fabs, a);
      case Op::Exp: return b_.CreateUnaryIntrinsic(llvm::Intrinsic::exp, a);
      case Op::Log: return b_.CreateUnaryIntrinsic(llvm::Intrinsic::log, a);
      case Op::Sin: return b_.CreateUnaryIntrinsic(llvm::Intrinsic::sin, a);
      case Op::Cos: return b_.CreateUnaryIntrinsic(llvm::Intrinsic::cos, a);
      case Op::Pow: return b_.CreateBinaryIntrinsic(llvm::Intrinsic::pow, a, b);
      case Op::Sign: return helper("isocloud_sign", {a});
      case Op::Min: return helper("isocloud_min", {a, b});
      case Op::Max: return helper("isocloud_max", {a, b});
      case Op::Tan: case Op::Asin: case Op::Acos: case Op::Atan: case Op::Sinh: case Op::Cosh: case Op::Tanh:
        return b_.CreateCall(library(std::string(ir::op_info(in.op).name).c_str(), 1), {a});
      case Op::Atan2: return b_.CreateCall(library("atan2", 2), {a, b});
      default: throw std::logic_error("not a scalar operation");
    }
  }

  // The doubles of the preferred 512-bit vector: the width batch loops are
  // vectorised at, and the block a long program's parts run over.
  static constexpr std::size_t vector_width = 8;

  // A value as the kernels hold it: one double in a scalar program, two (lo,
  // hi) in an interval tape.
  using Lanes = llvm::SmallVector<llvm::Value*, 2>;
  // Appends one instruction's code, given its operands' values and the
  // program's inputs x, y, z (all valid in the function being built).
  using InstructionCode = std::function<Lanes(const ir::Instruction&, llvm::ArrayRef<Lanes>, llvm::ArrayRef<Lanes>)>;
  struct Program {
    std::span<const ir::Instruction> code;
    std::span<const std::uint32_t> outputs;
    unsigned width;  // doubles per value
    InstructionCode emit;
    // Whether its parts run in vectorised loops, with the interval operations
    // inlined: compiling them costs about five times more, so only the
    // programs of the engine's inner loops (f's values and enclosures) are.
    bool vectorized;
  };

  Program scalar(const ScalarProgram& p, bool vectorized) {
    return {p.instructions, p.outputs, 1,
            [this](const ir::Instruction& in, llvm::ArrayRef<Lanes> operands, llvm::ArrayRef<Lanes> inputs) -> Lanes {
              if (in.op == Op::Const) return {constant(in.value)};
              if (in.op == Op::Var) return inputs[static_cast<std::size_t>(in.n)];
              return {scalar_op(in, operands[0][0], operands.size() == 2 ? operands[1][0] : nullptr)};
            },
            vectorized};
  }

  Program intervals(const ir::Tape& tape) {
    return {tape.instructions(), tape.outputs(), 2,
            [this](const ir::Instruction& in, llvm::ArrayRef<Lanes> operands, llvm::ArrayRef<Lanes> inputs) -> Lanes {
              if (in.op == Op::Var) return inputs[static_cast<std::size_t>(in.n)];
              if (in.op == Op::Const) return {constant(in.value), constant(in.value)};
              const std::string f = interval_function(in.op);
              llvm::Type* i32 = llvm::Type::getInt32Ty(context_);
              std::vector<llvm::Value*> args = {operands[0][0], operands[0][1]};
              if (in.op == Op::PowInt) args.push_back(llvm::ConstantInt::get(i32, in.n));
              if (in.op == Op::Cheb) args.insert(args.begin(), llvm::ConstantInt::get(i32, in.n));
              if (operands.size() == 2) args.insert(args.end(), {operands[1][0], operands[1][1]});
              const IntervalValue r = call_interval(f, args);
              return {r.lo, r.hi};
            },
            vectorized_intervals_};
  }

  // `vectorized` as Program::vectorized, for a long p.
  std::vector<llvm::Value*> scalar_program(const ScalarProgram& p, bool vectorized, llvm::Value* x, llvm::Value* y,
                                           llvm::Value* z) {
    std::vector<llvm::Value*> out;
    for (const Lanes& v : lower(scalar(p, vectorized), {{x}, {y}, {z}})) out.push_back(v[0]);
    return out;
  }

  IntervalValue call_interval(const std::string& name, std::vector<llvm::Value*> args) {
    llvm::Value* r = helper(name, args);
    return {b_.CreateExtractValue(r, 0), b_.CreateExtractValue(r, 1)};
  }

  static Lanes lanes(const IntervalValue& v) { return {v.lo, v.hi}; }

  std::vector<IntervalValue> interval_tape(const ir::Tape& tape, const std::vector<IntervalValue>& box) {
    std::vector<IntervalValue> out;
    for (const Lanes& v : lower(intervals(tape), {lanes(box[0]), lanes(box[1]), lanes(box[2])})) out.push_back({v[0], v[1]});
    return out;
  }

  // Programs up to max_one_function_length instructions are built straight
  // into the kernel. Longer ones become a chain of functions ("parts") of
  // part_length instructions that pass values through an array: LLVM's
  // optimisers and code generator take time that grows faster than linearly
  // in a function's length (a 16 KB polynomial took 80 s in one piece, 9 s in
  // parts), while bounded parts keep compiling linear in the formula's
  // length. Each part runs over a block of up to `block` elements, so the
  // batch kernels of long programs are still vectorised.
  static constexpr std::size_t max_one_function_length = 512;
  static constexpr std::size_t part_length = 256;
  static constexpr std::size_t block = vector_width;
  // The mean-value kernels' single and batch forms agree only if a program
  // the form applies to is built in one piece.
  static_assert(max_mean_value_instructions <= max_one_function_length);

  static bool fits_one_function(std::span<const ir::Instruction> code) { return code.size() <= max_one_function_length; }

  // The program's outputs at one point or box.
  std::vector<Lanes> lower(const Program& p, const std::vector<Lanes>& inputs) {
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

  using ElementInputs = std::function<std::vector<Lanes>(llvm::Value*)>;
  using ElementOutputs = std::function<void(llvm::Value*, const std::vector<Lanes>&)>;

  // The body of a long program's batch kernel: for blocks of elements i < n,
  // its inputs(i) go into the spill array, the parts run over the block, and
  // outputs(i, values) takes the results.
  void block_loop(const Program& p, llvm::Value* n, const ElementInputs& inputs, const ElementOutputs& outputs) {
    const Parts& parts = parts_of(p);
    llvm::Value* spill = spill_array(parts, p.width);
    llvm::Value* const size = llvm::ConstantInt::get(i64_, block);
    llvm::Value* blocks = b_.CreateUDiv(b_.CreateAdd(n, llvm::ConstantInt::get(i64_, block - 1)), size);
    counted_loop(blocks, [&](llvm::Value* k) {
      llvm::Value* first = b_.CreateMul(k, size);
      llvm::Value* m = b_.CreateBinaryIntrinsic(llvm::Intrinsic::umin, size, b_.CreateSub(n, first));
      counted_loop(m, [&](llvm::Value* j) {
        const std::vector<Lanes> in = inputs(b_.CreateAdd(first, j));
        for (unsigned a = 0; a < 3; ++a) store_spilled(in[a], spill, a, j);
      }, no_vectorization());
      for (llvm::Function* part : parts.functions) b_.CreateCall(part, {m, spill});
      counted_loop(m, [&](llvm::Value* j) {
        std::vector<Lanes> out;
        for (std::uint32_t o : p.outputs) out.push_back(load_spilled(spill, parts.slot[o], j, p.width));
        outputs(b_.CreateAdd(first, j), out);
      }, no_vectorization());
    }, no_vectorization());
  }

  static std::vector<Lanes> operand_values(const ir::Instruction& in, const std::vector<Lanes>& slots) {
    const int arity = ir::arity(in.op);
    if (arity == 0) return {};
    if (arity == 1) return {slots[in.a]};
    return {slots[in.a], slots[in.b]};
  }

  // A long program's parts, and the slot of each value in the spill array:
  // slots 0 to 2 hold the inputs; then come the values that a part passes to
  // a later one and the outputs. Other values have slot -1: those used only
  // in the part that makes them, and constants and inputs, which every part
  // makes again.
  struct Parts {
    std::vector<llvm::Function*> functions;
    std::vector<std::int64_t> slot;
    std::size_t slots = 0;
  };

  // Built once per program, so that all kernels of one program share them.
  const Parts& parts_of(const Program& p) {
    auto [entry, is_new] = parts_.try_emplace(std::pair{p.code.data(), p.vectorized});
    Parts& parts = entry->second;
    if (!is_new) return parts;
    parts.slot = spill_slots(p, parts.slots);
    const std::size_t length = part_length;
    for (std::size_t begin = 0; begin < p.code.size(); begin += length)
      parts.functions.push_back(part(p, parts.slot, begin, std::min(p.code.size(), begin + length)));
    return parts;
  }

  static std::size_t spill_bytes(const Parts& parts, unsigned width) { return parts.slots * block * width * sizeof(double); }

  static bool made_anywhere(const ir::Instruction& in) { return in.op == Op::Const || in.op == Op::Var; }

  static std::vector<std::int64_t> spill_slots(const Program& p, std::size_t& count) {
    const std::size_t length = part_length;
    std::vector<bool> passed(p.code.size(), false);
    for (std::size_t k = 0; k < p.code.size(); ++k) {
      const ir::Instruction& in = p.code[k];
      const int arity = ir::arity(in.op);
      if (arity >= 1 && in.a / length != k / length) passed[in.a] = !made_anywhere(p.code[in.a]);
      if (arity == 2 && in.b / length != k / length) passed[in.b] = !made_anywhere(p.code[in.b]);
    }
    for (std::uint32_t o : p.outputs) passed[o] = true;
    std::vector<std::int64_t> slot(p.code.size(), -1);
    count = 3;
    for (std::size_t k = 0; k < p.code.size(); ++k) {
      if (passed[k]) slot[k] = static_cast<std::int64_t>(count++);
    }
    return slot;
  }

  // void part(i64 m, double* spill): instructions [begin, end) of p, for the
  // m < block elements of the spill array, in a vectorised loop.
  llvm::Function* part(const Program& p, const std::vector<std::int64_t>& slot, std::size_t begin, std::size_t end) {
    auto* f = llvm::Function::Create(llvm::FunctionType::get(llvm::Type::getVoidTy(context_), {i64_, ptr_}, false),
                                     llvm::GlobalValue::InternalLinkage, prefix_ + "_part" + std::to_string(part_count_++),
                                     module_);
    f->addFnAttr(llvm::Attribute::NoUnwind);
    f->addFnAttr(llvm::Attribute::NoInline);
    f->addFnAttr("prefer-vector-width", "512");
    f->addParamAttr(1, llvm::Attribute::NoAlias);
    const llvm::IRBuilderBase::InsertPointGuard resume(b_);
    b_.SetInsertPoint(llvm::BasicBlock::Create(context_, "entry", f));
    calls_not_inlined_ = !p.vectorized;
    llvm::Value* spill = f->getArg(1);
    counted_loop(f->getArg(0), [&](llvm::Value* j) {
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
        std::vector<Lanes> operands;
        if (ir::arity(in.op) >= 1) operands.push_back(value(in.a));
        if (ir::arity(in.op) == 2) operands.push_back(value(in.b));
        local[k - begin] = p.emit(in, operands, inputs);
        if (slot[k] >= 0) store_spilled(local[k - begin], spill, slot[k], j);
      }
    }, p.vectorized ? vectorize_with_masked_tail() : no_vectorization());
    calls_not_inlined_ = false;
    b_.CreateRetVoid();
    return f;
  }

  // Element j's lane of `slot` in a spill array: each slot's lanes are runs
  // of `block` doubles, so that a part's loop reads and writes every array
  // with unit stride, which the vectoriser proves independent.
  llvm::Value* spilled_at(llvm::Value* spill, std::int64_t slot, llvm::Value* j, unsigned width, unsigned lane) {
    const std::uint64_t run = static_cast<std::uint64_t>(slot) * width + lane;
    return b_.CreateGEP(f64_, spill, b_.CreateAdd(llvm::ConstantInt::get(i64_, run * block), j));
  }
  Lanes load_spilled(llvm::Value* spill, std::int64_t slot, llvm::Value* j, unsigned width) {
    Lanes v;
    for (unsigned lane = 0; lane < width; ++lane) v.push_back(b_.CreateLoad(f64_, spilled_at(spill, slot, j, width, lane)));
    return v;
  }
  void store_spilled(const Lanes& v, llvm::Value* spill, std::int64_t slot, llvm::Value* j) {
    const auto width = static_cast<unsigned>(v.size());
    for (unsigned lane = 0; lane < width; ++lane) b_.CreateStore(v[lane], spilled_at(spill, slot, j, width, lane));
  }

  // A spill array on the heap (a long program's may pass megabytes), taken
  // in the entry block of the function being built and freed at its returns
  // (free_spill_arrays, once the function is complete).
  llvm::Value* spill_array(const Parts& parts, unsigned width) {
    llvm::Function* f = b_.GetInsertBlock()->getParent();
    llvm::BasicBlock& entry = f->getEntryBlock();
    llvm::IRBuilder<> at_entry(&entry, entry.getFirstInsertionPt());
    llvm::Value* array = at_entry.CreateCall(checked_malloc(), {llvm::ConstantInt::get(i64_, spill_bytes(parts, width))});
    heap_arrays_.push_back({f, array});
    return array;
  }

  // ptr checked_malloc(i64 bytes): malloc, stopping the process at once
  // where it fails (as std::bad_alloc would) rather than writing through null.
  llvm::Function* checked_malloc() {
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

  void free_spill_arrays() {
    auto free = module_.getOrInsertFunction("free", llvm::FunctionType::get(llvm::Type::getVoidTy(context_), {ptr_}, false));
    for (auto [f, array] : heap_arrays_) {
      for (llvm::BasicBlock& bb : *f) {
        if (auto* ret = llvm::dyn_cast<llvm::ReturnInst>(bb.getTerminator())) llvm::IRBuilder<>(ret).CreateCall(free, {array});
      }
    }
    heap_arrays_.clear();
  }

  // for (i = 0; i < n; ++i) body(i), with n the first argument of f;
  // vectorised unless told not to.
  void loop(llvm::Function* f, const std::function<void(llvm::Value*)>& body, bool vectorize = true) {
    counted_loop(f->getArg(0), body, vectorize ? vectorize_with_masked_tail() : no_vectorization());
    b_.CreateRetVoid();
  }

  // for (i = 0; i < count; ++i) body(i), with the loop metadata `hints`;
  // the builder goes on after the loop.
  void counted_loop(llvm::Value* count, const std::function<void(llvm::Value*)>& body, llvm::MDNode* hints) {
    llvm::Function* f = b_.GetInsertBlock()->getParent();
    llvm::BasicBlock* before = b_.GetInsertBlock();
    auto* header = llvm::BasicBlock::Create(context_, "loop", f);
    auto* exit = llvm::BasicBlock::Create(context_, "exit", f);
    b_.CreateCondBr(b_.CreateICmpEQ(count, llvm::ConstantInt::get(i64_, 0)), exit, header);
    b_.SetInsertPoint(header);
    llvm::PHINode* i = b_.CreatePHI(i64_, 2);
    i->addIncoming(llvm::ConstantInt::get(i64_, 0), before);
    body(i);
    llvm::Value* next = b_.CreateAdd(i, llvm::ConstantInt::get(i64_, 1), "", true, true);
    i->addIncoming(next, b_.GetInsertBlock());
    b_.CreateCondBr(b_.CreateICmpULT(next, count), header, exit)->setMetadata(llvm::LLVMContext::MD_loop, hints);
    b_.SetInsertPoint(exit);
  }

  // Loop metadata: vectorise without interleaving, and run the remainder
  // iterations as one masked vector iteration rather than one by one, since
  // the engine calls the batch kernels on a few to a few dozen elements. The
  // width is given (the doubles of the preferred 512-bit vector), so the
  // vectoriser plans one width instead of costing each: for a long interval
  // kernel, K = -1 on Boy's surface, that took compiling from 1.9 to 1.1 s.
  llvm::MDNode* vectorize_with_masked_tail() {
    llvm::Metadata* const options[] = {
        llvm::MDNode::get(context_, {llvm::MDString::get(context_, "llvm.loop.vectorize.predicate.enable"),
                                     llvm::ConstantAsMetadata::get(b_.getTrue())}),
        llvm::MDNode::get(context_, {llvm::MDString::get(context_, "llvm.loop.interleave.count"),
                                     llvm::ConstantAsMetadata::get(b_.getInt32(1))}),
        llvm::MDNode::get(context_, {llvm::MDString::get(context_, "llvm.loop.vectorize.width"),
                                     llvm::ConstantAsMetadata::get(b_.getInt32(static_cast<std::uint32_t>(vector_width)))})};
    llvm::SmallVector<llvm::Metadata*, 4> operands = {nullptr, options[0], options[1], options[2]};
    llvm::MDNode* loop = llvm::MDNode::getDistinct(context_, operands);
    loop->replaceOperandWith(0, loop);
    return loop;
  }


  // Loop metadata that keeps the loop scalar.
  llvm::MDNode* no_vectorization() {
    llvm::Metadata* const option = llvm::MDNode::get(
        context_, {llvm::MDString::get(context_, "llvm.loop.vectorize.enable"), llvm::ConstantAsMetadata::get(b_.getFalse())});
    llvm::SmallVector<llvm::Metadata*, 2> operands = {nullptr, option};
    llvm::MDNode* loop = llvm::MDNode::getDistinct(context_, operands);
    loop->replaceOperandWith(0, loop);
    return loop;
  }

  llvm::Value* load(llvm::Value* array, llvm::Value* i) { return b_.CreateLoad(f64_, b_.CreateGEP(f64_, array, i)); }
  void store(llvm::Value* v, llvm::Value* array, llvm::Value* i) { b_.CreateStore(v, b_.CreateGEP(f64_, array, i)); }

  void point(const ScalarProgram& p) {
    llvm::Function* f = define(Kernel::Point, f64_, {f64_, f64_, f64_});
    b_.CreateRet(scalar_program(p, true, f->getArg(0), f->getArg(1), f->getArg(2))[0]);
  }

  void batch(const ScalarProgram& p) {
    llvm::Function* f = define(Kernel::Batch, llvm::Type::getVoidTy(context_), {i64_, ptr_, ptr_, ptr_, ptr_});
    if (!fits_one_function(p.instructions)) {
      block_loop(scalar(p, true), f->getArg(0), scalar_inputs(f), [&](llvm::Value* i, const std::vector<Lanes>& v) {
        store(v[0][0], f->getArg(4), i);
      });
      b_.CreateRetVoid();
      return;
    }
    loop(f, [&](llvm::Value* i) {
      const auto v = scalar_program(p, true, load(f->getArg(1), i), load(f->getArg(2), i), load(f->getArg(3), i));
      store(v[0], f->getArg(4), i);
    });
  }

  // Element i of a batch kernel's arrays x, y, z (its arguments 1 to 3).
  ElementInputs scalar_inputs(llvm::Function* f) {
    return [this, f](llvm::Value* i) -> std::vector<Lanes> {
      return {{load(f->getArg(1), i)}, {load(f->getArg(2), i)}, {load(f->getArg(3), i)}};
    };
  }

  void gradient(const ScalarProgram& p) {
    llvm::Function* f = define(Kernel::Gradient, f64_, {f64_, f64_, f64_, ptr_});
    const auto v = scalar_program(p, false, f->getArg(0), f->getArg(1), f->getArg(2));
    for (int k = 0; k < 3; ++k) store(v[k + 1], f->getArg(3), llvm::ConstantInt::get(i64_, k));
    b_.CreateRet(v[0]);
  }

  void gradient_batch(const ScalarProgram& p) {
    llvm::Function* f = define(Kernel::GradientBatch, llvm::Type::getVoidTy(context_),
                               {i64_, ptr_, ptr_, ptr_, ptr_, ptr_, ptr_, ptr_});
    if (!fits_one_function(p.instructions)) {
      block_loop(scalar(p, false), f->getArg(0), scalar_inputs(f), [&](llvm::Value* i, const std::vector<Lanes>& v) {
        for (unsigned k = 0; k < 4; ++k) store(v[k][0], f->getArg(4 + k), i);
      });
      b_.CreateRetVoid();
      return;
    }
    loop(f, [&](llvm::Value* i) {
      const auto v = scalar_program(p, false, load(f->getArg(1), i), load(f->getArg(2), i), load(f->getArg(3), i));
      for (unsigned k = 0; k < 4; ++k) store(v[k], f->getArg(4 + k), i);
    });
  }

  // A single-box kernel takes the box as three intervals: six doubles, as the
  // C calling convention passes isocloud_interval by value.
  llvm::Function* define_single(Kernel kernel) { return define(kernel, interval_, std::vector<llvm::Type*>(6, f64_)); }

  void single_kernel(Kernel kernel, const IntervalBody& body) {
    llvm::Function* f = define_single(kernel);
    const IntervalValue r = body({{f->getArg(0), f->getArg(1)}, {f->getArg(2), f->getArg(3)}, {f->getArg(4), f->getArg(5)}});
    llvm::Value* result = b_.CreateInsertValue(llvm::UndefValue::get(interval_), r.lo, 0);
    b_.CreateRet(b_.CreateInsertValue(result, r.hi, 1));
  }

  // The single-box kernel as the batch kernel on one box.
  void single_through_batch(Kernel kernel, Kernel batch) {
    llvm::Function* f = define_single(kernel);
    llvm::Value* in[3];
    for (unsigned a = 0; a < 3; ++a) {
      in[a] = b_.CreateAlloca(interval_);
      b_.CreateStore(f->getArg(2 * a), b_.CreateStructGEP(interval_, in[a], 0));
      b_.CreateStore(f->getArg(2 * a + 1), b_.CreateStructGEP(interval_, in[a], 1));
    }
    llvm::Value* out = b_.CreateAlloca(interval_);
    llvm::Function* many = module_.getFunction(kernel_symbol(prefix_, batch));
    llvm::CallInst* call = b_.CreateCall(many, {llvm::ConstantInt::get(i64_, 1), in[0], in[1], in[2], out});
    call->setIsNoInline();
    b_.CreateRet(b_.CreateLoad(interval_, out));
  }

  IntervalValue mean_value(const KernelSources& s, const std::vector<IntervalValue>& box) {
    if (!s.use_mean_value) return interval_tape(s.value, box)[0];
    const std::vector<IntervalValue> g = interval_tape(s.with_gradient, box);
    std::vector<IntervalValue> center;
    for (const IntervalValue& side : box) {
      llvm::Value* mid = helper("isocloud_iv_mid", {side.lo, side.hi});
      center.push_back({mid, mid});
    }
    IntervalValue form = interval_tape(s.value, center)[0];
    for (std::size_t i = 0; i < 3; ++i)
      form = call_interval("isocloud_iv_mean_value_term", {form.lo, form.hi, g[i + 1].lo, g[i + 1].hi, box[i].lo, box[i].hi});
    return call_interval("isocloud_iv_mean_value_finish", {form.lo, form.hi, g[0].lo, g[0].hi});
  }

  IntervalValue load_interval(llvm::Value* array, llvm::Value* i) {
    llvm::Value* element = b_.CreateGEP(interval_, array, i);
    return {b_.CreateLoad(f64_, b_.CreateStructGEP(interval_, element, 0)),
            b_.CreateLoad(f64_, b_.CreateStructGEP(interval_, element, 1))};
  }
  void store_interval(const IntervalValue& v, llvm::Value* array, llvm::Value* i) {
    llvm::Value* element = b_.CreateGEP(interval_, array, i);
    b_.CreateStore(v.lo, b_.CreateStructGEP(interval_, element, 0));
    b_.CreateStore(v.hi, b_.CreateStructGEP(interval_, element, 1));
  }

  // out[i] = body(x[i], y[i], z[i]) over arrays of isocloud_interval.
  void batch_loop(Kernel kernel, const IntervalBody& body) {
    llvm::Function* f = define(kernel, llvm::Type::getVoidTy(context_), {i64_, ptr_, ptr_, ptr_, ptr_});
    loop(f, [&](llvm::Value* i) {
      std::vector<IntervalValue> box;
      for (unsigned a = 1; a <= 3; ++a) box.push_back(load_interval(f->getArg(a), i));
      store_interval(body(box), f->getArg(4), i);
    });
  }

  // The natural enclosure's batch kernel for a long tape.
  void long_interval_batch(Kernel kernel, const ir::Tape& tape) {
    llvm::Function* f = define(kernel, llvm::Type::getVoidTy(context_), {i64_, ptr_, ptr_, ptr_, ptr_});
    const ElementInputs boxes = [&](llvm::Value* i) -> std::vector<Lanes> {
      return {lanes(load_interval(f->getArg(1), i)), lanes(load_interval(f->getArg(2), i)), lanes(load_interval(f->getArg(3), i))};
    };
    block_loop(intervals(tape), f->getArg(0), boxes, [&](llvm::Value* i, const std::vector<Lanes>& v) {
      store_interval({v[0][0], v[0][1]}, f->getArg(4), i);
    });
    b_.CreateRetVoid();
  }

  // The box o + u d of the ray {ox, oy, oz, dx, dy, dz}.
  std::vector<IntervalValue> ray_box(const std::vector<llvm::Value*>& ray, const IntervalValue& u) {
    std::vector<IntervalValue> box;
    for (std::size_t k = 0; k < 3; ++k) box.push_back(call_interval("isocloud_iv_ray_side", {ray[k], ray[k + 3], u.lo, u.hi}));
    return box;
  }

  struct RaySegment {
    IntervalValue value, slope;
  };

  // One segment t of the ray, as interpret_ray_segment computes it.
  RaySegment ray_segment(const KernelSources& s, const std::vector<llvm::Value*>& ray, const IntervalValue& t) {
    if (!s.use_ray_form) return {interval_tape(s.value, ray_box(ray, t))[0], {constant(-INFINITY), constant(INFINITY)}};
    const std::vector<IntervalValue> g = interval_tape(s.with_gradient, ray_box(ray, t));
    llvm::Value* mid = helper("isocloud_iv_mid", {t.lo, t.hi});
    const IntervalValue c = interval_tape(s.value, ray_box(ray, {mid, mid}))[0];
    IntervalValue slope{constant(0.0), constant(0.0)};
    for (std::size_t k = 0; k < 3; ++k)
      slope = call_interval("isocloud_iv_directional_term", {slope.lo, slope.hi, g[k + 1].lo, g[k + 1].hi, ray[k + 3]});
    const IntervalValue form = call_interval("isocloud_iv_mean_value_term", {c.lo, c.hi, slope.lo, slope.hi, t.lo, t.hi});
    return {call_interval("isocloud_iv_mean_value_finish", {form.lo, form.hi, g[0].lo, g[0].hi}), slope};
  }

  // P_ray_batch: the ray is loaded once, before the loop over segments.
  void ray_batch(const KernelSources& s, bool vectorized) {
    llvm::Function* f = define(Kernel::RayBatch, llvm::Type::getVoidTy(context_), {i64_, ptr_, ptr_, ptr_, ptr_});
    std::vector<llvm::Value*> ray;
    for (std::uint64_t k = 0; k < 6; ++k) ray.push_back(load(f->getArg(1), llvm::ConstantInt::get(i64_, k)));
    loop(f, [&](llvm::Value* i) {
      const RaySegment r = ray_segment(s, ray, load_interval(f->getArg(2), i));
      store_interval(r.value, f->getArg(3), i);
      store_interval(r.slope, f->getArg(4), i);
    }, vectorized);
  }

  llvm::Module& module_;
  const llvm::Module& ops_;
  llvm::LLVMContext& context_;
  llvm::IRBuilder<> b_;
  std::string prefix_;
  llvm::Type* f64_;
  llvm::Type* i64_;
  llvm::PointerType* ptr_;
  llvm::StructType* interval_;
  std::map<std::pair<const void*, bool>, Parts> parts_;  // by program and Program::vectorized
  bool vectorized_intervals_ = false;  // KernelSet::vectorized_intervals
  unsigned part_count_ = 0;
  std::vector<std::pair<llvm::Function*, llvm::Value*>> heap_arrays_;
  bool calls_not_inlined_ = false;
};

}  // namespace

void build_kernels(llvm::Module& module, const KernelSources& sources, std::string_view prefix,
                   const KernelSet& set) {
  std::unique_ptr<llvm::Module> ops = evaluator_ops(module.getContext());
  KernelBuilder(module, *ops, prefix).build(sources, set);
  link_used_evaluator_ops(module, std::move(ops));
}

}  // namespace isocloud::codegen::llvm_backend
