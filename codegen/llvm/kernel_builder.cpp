#include "kernel_builder.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <optional>
#include <stdexcept>
#include <vector>

#include <llvm/Bitcode/BitcodeReader.h>
#include <llvm/IR/IRBuilder.h>
#include <llvm/IR/InstIterator.h>
#include <llvm/IR/Intrinsics.h>
#include <llvm/Linker/Linker.h>
#include <llvm/Support/MemoryBuffer.h>

#include "loops.h"
#include "program_builder.h"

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
        ptr_(llvm::PointerType::getUnqual(context_)), interval_(llvm::StructType::get(context_, {f64_, f64_})),
        programs_(module, b_, prefix_) {}

  void build(const KernelSources& s, const KernelSet& set, const std::vector<KernelGroup>& groups) {
    refuse_past_limit(s, set);
    vectorized_intervals_ = set.vectorized_intervals;
    for (KernelGroup group : groups) build_group(s, set, group);
    programs_.free_spill_arrays();
  }

  void build_group(const KernelSources& s, const KernelSet& set, KernelGroup group) {
    switch (group) {
      case KernelGroup::Values: return point(s.value_program), batch(s.value_program);
      case KernelGroup::Gradient: return gradient(s.gradient_program), gradient_batch(s.gradient_program);
      case KernelGroup::Interval: return interval_kernels(Kernel::Interval, Kernel::IntervalBatch, s, set, false);
      case KernelGroup::MeanValue: return interval_kernels(Kernel::MeanValue, Kernel::MeanValueBatch, s, set, true);
      case KernelGroup::MeanValueParts: return mean_value_parts(s, set);
      case KernelGroup::MeanValueCentres: return batch_loop(centres_function(), [&](const std::vector<IntervalValue>& box) {
        return value_at_centre(s, box);
      }, true);
      case KernelGroup::Ray: {
        // A loop that calls a long program's parts once an element is not vectorised.
        const ir::Tape& used = s.use_ray_form ? s.with_gradient : s.value;
        return ray_batch(s, set.vectorized_intervals && ProgramBuilder::fits_one_function(used.instructions()));
      }
    }
  }

  // The vectorised mean-value form's F(c) is computed by a batch function
  // of its own, in a module of its own (KernelGroup::MeanValueCentres),
  // where f is long enough to pay for a module: one more costs several
  // milliseconds (Steiner's and Mitre's sets, f of 14 and 16 instructions,
  // compiled 7% slower with theirs; Boy's has 70).
  static constexpr std::size_t min_centres_apart_instructions = 64;
  static bool centres_apart(const KernelSources& s, const KernelSet& set) {
    return set.vectorized_intervals && (set.contains(Kernel::MeanValue) || set.contains(Kernel::MeanValueParts)) &&
           s.use_mean_value &&
           s.value.instructions().size() >= min_centres_apart_instructions;
  }

  // See max_compiled_instructions.
  static void refuse_past_limit(const KernelSources& s, const KernelSet& set) {
    std::size_t n = s.value_program.instructions.size();
    if (set.contains(Kernel::Gradient)) n += s.gradient_program.instructions.size();
    const bool intervals = set.contains(Kernel::Interval) || set.contains(Kernel::MeanValue) ||
                           set.contains(Kernel::MeanValueParts) || set.contains(Kernel::RayBatch);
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
    if (!ProgramBuilder::fits_one_function(s.value.instructions())) {
      single_kernel(single, body);
      long_interval_batch(batch, s.value);
    } else if (mean_value_form && centres_apart(s, set)) {
      mean_value_batch_from_centres(s);
      single_through_batch(single, batch);
    } else if (set.vectorized_intervals) {
      batch_loop(define_box_batch(batch), body, true);
      single_through_batch(single, batch);
    } else {
      single_kernel(single, body);
      llvm::Function* one = module_.getFunction(kernel_symbol(prefix_, single));
      batch_loop(define_box_batch(batch), [&](const std::vector<IntervalValue>& box) {
        llvm::Value* r = b_.CreateCall(one, {box[0].lo, box[0].hi, box[1].lo, box[1].hi, box[2].lo, box[2].hi});
        return IntervalValue{b_.CreateExtractValue(r, 0), b_.CreateExtractValue(r, 1)};
      }, false);
    }
  }

 private:
  llvm::Function* define(Kernel kernel, llvm::Type* result, std::vector<llvm::Type*> params) {
    return define(kernel_symbol(prefix_, kernel), result, params);
  }

  // A function of the module, perhaps declared already (as the mean-value
  // kernel declares the one that computes F at the centres).
  llvm::Function* define(const std::string& name, llvm::Type* result, std::vector<llvm::Type*> params) {
    auto* type = llvm::FunctionType::get(result, params, false);
    auto* f = llvm::cast<llvm::Function>(module_.getOrInsertFunction(name, type).getCallee());
    if (!f->isDeclaration()) throw std::logic_error(name + " is defined twice");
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
    if (programs_.keeps_calls()) call->setIsNoInline();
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

  Program scalar(const ScalarProgram& p, bool vectorized) {
    return {p.instructions, p.outputs, 1,
            [this](const ir::Instruction& in, llvm::ArrayRef<Lanes> operands, llvm::ArrayRef<Lanes> inputs) -> Lanes {
              if (in.op == Op::Const) return {constant(in.value)};
              if (in.op == Op::Var) return inputs[static_cast<std::size_t>(in.n)];
              // llvm.fma rather than fmuladd: fused everywhere, as the interpreter and emitted C fuse it.
              if (is_fused_multiply_add(in))
                return {b_.CreateIntrinsic(llvm::Intrinsic::fma, {f64_}, {operands[0][0], operands[1][0], operands[2][0]})};
              return {scalar_op(in, operands[0][0], operands.size() == 2 ? operands[1][0] : nullptr)};
            },
            vectorized};
  }

  // The tape's enclosures; with `nonempty`, the instructions it marks call
  // the operations' _nonempty forms, and the caller tests the inputs.
  Program intervals(const ir::Tape& tape, const NonemptyOperations* nonempty = nullptr) {
    return {tape.instructions(), tape.outputs(), 2,
            [this, code = tape.instructions().data(), nonempty](const ir::Instruction& in, llvm::ArrayRef<Lanes> operands,
                                                                  llvm::ArrayRef<Lanes> inputs) -> Lanes {
              if (in.op == Op::Var) return inputs[static_cast<std::size_t>(in.n)];
              if (in.op == Op::Const) return {constant(in.value), constant(in.value)};
              // The program hands over the tape's own instructions.
              const bool skip_test = nonempty != nullptr && nonempty->skips_test[static_cast<std::size_t>(&in - code)];
              const std::string f = skip_test ? nonempty_interval_function(in) : interval_function(in.op);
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
    for (const Lanes& v : programs_.lower(scalar(p, vectorized), {{x}, {y}, {z}})) out.push_back(v[0]);
    return out;
  }

  IntervalValue call_interval(const std::string& name, std::vector<llvm::Value*> args) {
    llvm::Value* r = helper(name, args);
    return {b_.CreateExtractValue(r, 0), b_.CreateExtractValue(r, 1)};
  }

  static Lanes lanes(const IntervalValue& v) { return {v.lo, v.hi}; }

  // The tape's outputs over the box, each empty where a side it reads is:
  // the operations that skip that test leave it to the end.
  // A long tape keeps every test: its parts serve the batch kernel too
  // (ProgramBuilder keeps them by program), which does not test the inputs.
  std::vector<IntervalValue> interval_tape(const ir::Tape& tape, const std::vector<IntervalValue>& box) {
    const NonemptyOperations nonempty =
        ProgramBuilder::fits_one_function(tape.instructions()) ? NonemptyOperations(tape) : NonemptyOperations();
    const auto values =
        programs_.lower(intervals(tape, nonempty.any ? &nonempty : nullptr), {lanes(box[0]), lanes(box[1]), lanes(box[2])});
    std::vector<IntervalValue> out;
    for (std::size_t k = 0; k < values.size(); ++k) {
      IntervalValue v{values[k][0], values[k][1]};
      if (nonempty.any) v = empty_where_read_side_is(v, nonempty.reads[k], box);
      out.push_back(v);
    }
    return out;
  }

  IntervalValue empty_where_read_side_is(const IntervalValue& v, std::uint8_t reads, const std::vector<IntervalValue>& box) {
    llvm::Value* empty = nullptr;
    for (unsigned a = 0; a < 3; ++a) {
      if (((reads >> a) & 1U) == 0) continue;
      llvm::Value* side_empty = b_.CreateFCmpUNO(box[a].lo, box[a].hi);
      empty = empty == nullptr ? side_empty : b_.CreateOr(empty, side_empty);
    }
    if (empty == nullptr) return v;
    llvm::Value* nan = constant(NAN);
    return {b_.CreateSelect(empty, nan, v.lo), b_.CreateSelect(empty, nan, v.hi)};
  }

  // for (i = 0; i < n; ++i) body(i), with n the first argument of f;
  // vectorised unless told not to.
  void loop(llvm::Function* f, const std::function<void(llvm::Value*)>& body, bool vectorize = true) {
    counted_loop(b_, f->getArg(0), body, vectorize ? vectorize_with_masked_tail(context_) : no_vectorization(context_));
    b_.CreateRetVoid();
  }

  llvm::Value* load(llvm::Value* array, llvm::Value* i) { return b_.CreateLoad(f64_, b_.CreateGEP(f64_, array, i)); }
  void store(llvm::Value* v, llvm::Value* array, llvm::Value* i) { b_.CreateStore(v, b_.CreateGEP(f64_, array, i)); }

  void point(const ScalarProgram& p) {
    llvm::Function* f = define(Kernel::Point, f64_, {f64_, f64_, f64_});
    b_.CreateRet(scalar_program(p, true, f->getArg(0), f->getArg(1), f->getArg(2))[0]);
  }

  void batch(const ScalarProgram& p) {
    llvm::Function* f = define(Kernel::Batch, llvm::Type::getVoidTy(context_), {i64_, ptr_, ptr_, ptr_, ptr_});
    if (!ProgramBuilder::fits_one_function(p.instructions)) {
      programs_.block_loop(scalar(p, true), f->getArg(0), scalar_inputs(f), [&](llvm::Value* i, const std::vector<Lanes>& v) {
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
    if (!ProgramBuilder::fits_one_function(p.instructions)) {
      programs_.block_loop(scalar(p, false), f->getArg(0), scalar_inputs(f), [&](llvm::Value* i, const std::vector<Lanes>& v) {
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

  // F(c), the mean-value form's start, at the centre of the box.
  IntervalValue value_at_centre(const KernelSources& s, const std::vector<IntervalValue>& box) {
    std::vector<IntervalValue> center;
    for (const IntervalValue& side : box) {
      llvm::Value* mid = helper("isocloud_iv_mid", {side.lo, side.hi});
      center.push_back({mid, mid});
    }
    return interval_tape(s.value, center)[0];
  }

  // The form over the box, from F(c) where it is given.
  IntervalValue mean_value(const KernelSources& s, const std::vector<IntervalValue>& box,
                           const IntervalValue* at_centre = nullptr) {
    if (!s.use_mean_value) return interval_tape(s.value, box)[0];
    return form_from(interval_tape(s.with_gradient, box), at_centre != nullptr ? *at_centre : value_at_centre(s, box), box);
  }

  // The form from with_gradient's enclosures g and F(c).
  IntervalValue form_from(const std::vector<IntervalValue>& g, IntervalValue form, const std::vector<IntervalValue>& box) {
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

  // out[i] = body(x[i], y[i], z[i]) over arrays of isocloud_interval; box by
  // box unless `vectorized`. Vectorised, in blocks of vector_width boxes
  // copied to and from arrays on the stack (the last block padded with
  // copies of the last box: free in vector lanes, but a scalar body would
  // run for each of them, eight calls for one box). The loop over a block
  // has a constant count, so it is vectorised whole: over the arrays
  // themselves the vectoriser could not mask the remainder of the loads of
  // {lo, hi} pairs and added a scalar copy of the body, which doubled the
  // compile time. The copies cost a few dozen moves for a block's hundreds
  // of vector instructions.
  // With `read_out`, the body also takes out[i], as a fourth interval.
  void batch_loop(llvm::Function* f, const IntervalBody& body, bool vectorized, bool read_out = false) {
    batch_loop_into(f, [&](const std::vector<IntervalValue>& box) { return std::vector<IntervalValue>{body(box)}; },
                    {0}, vectorized, read_out ? std::optional<std::uint64_t>(0) : std::nullopt);
  }

  // As batch_loop, for a body with several results: result r of box i goes
  // to out[slots[r] n + i]; with `read_slot`, the body also takes
  // out[read_slot n + i], as a fourth interval (vectorised loops only).
  using IntervalsBody = std::function<std::vector<IntervalValue>(const std::vector<IntervalValue>&)>;
  void batch_loop_into(llvm::Function* f, const IntervalsBody& body, const std::vector<std::uint64_t>& slots, bool vectorized,
                       std::optional<std::uint64_t> read_slot = std::nullopt) {
    llvm::Value* n = f->getArg(0);
    const auto out_at = [&](std::uint64_t slot, llvm::Value* i) {
      return b_.CreateAdd(b_.CreateMul(llvm::ConstantInt::get(i64_, slot), n), i);
    };
    const bool read_out = read_slot.has_value();
    if (read_out && !vectorized) throw std::logic_error("a scalar batch loop reads no output slot");
    if (!vectorized) {
      loop(f, [&](llvm::Value* i) {
        std::vector<IntervalValue> box;
        for (unsigned a = 1; a <= 3; ++a) box.push_back(load_interval(f->getArg(a), i));
        const std::vector<IntervalValue> results = body(box);
        for (std::size_t r = 0; r < slots.size(); ++r) store_interval(results[r], f->getArg(4), out_at(slots[r], i));
      }, false);
      return;
    }
    llvm::Value* const width = llvm::ConstantInt::get(i64_, vector_width);
    std::array<llvm::Value*, 4> block{};  // x, y, z, out
    for (llvm::Value*& a : block) a = b_.CreateAlloca(interval_, width);
    std::vector<llvm::Value*> results{block[3]};
    while (results.size() < slots.size()) results.push_back(b_.CreateAlloca(interval_, width));
    llvm::Value* last = b_.CreateSub(n, llvm::ConstantInt::get(i64_, 1));
    llvm::Value* blocks = b_.CreateUDiv(b_.CreateAdd(n, llvm::ConstantInt::get(i64_, vector_width - 1)), width);
    counted_loop(b_, blocks, [&](llvm::Value* k) {
      llvm::Value* first = b_.CreateMul(k, width);
      counted_loop(b_, width, [&](llvm::Value* j) {
        llvm::Value* from = b_.CreateBinaryIntrinsic(llvm::Intrinsic::umin, b_.CreateAdd(first, j), last);
        for (unsigned a = 0; a < 3; ++a) store_interval(load_interval(f->getArg(a + 1), from), block[a], j);
        if (read_out) store_interval(load_interval(f->getArg(4), out_at(*read_slot, from)), block[3], j);
      }, no_vectorization(context_));
      counted_loop(b_, width, [&](llvm::Value* j) {
        std::vector<IntervalValue> box;
        for (unsigned a = 0; a < (read_out ? 4U : 3U); ++a) box.push_back(load_interval(block[a], j));
        const std::vector<IntervalValue> values = body(box);
        for (std::size_t r = 0; r < slots.size(); ++r) store_interval(values[r], results[r], j);
      }, vectorize_with_masked_tail(context_));
      llvm::Value* count = b_.CreateBinaryIntrinsic(llvm::Intrinsic::umin, width, b_.CreateSub(n, first));
      counted_loop(b_, count, [&](llvm::Value* j) {
        for (std::size_t r = 0; r < slots.size(); ++r)
          store_interval(load_interval(results[r], j), f->getArg(4), out_at(slots[r], b_.CreateAdd(first, j)));
      }, no_vectorization(context_));
    }, no_vectorization(context_));
    b_.CreateRetVoid();
  }

  // void (n, x, y, z, out), as every box batch kernel.
  std::vector<llvm::Type*> box_batch_params() const { return {i64_, ptr_, ptr_, ptr_, ptr_}; }

  llvm::Function* define_box_batch(Kernel kernel) { return define(kernel, llvm::Type::getVoidTy(context_), box_batch_params()); }

  llvm::Function* centres_function() { return define(prefix_ + centres_suffix, llvm::Type::getVoidTy(context_), box_batch_params()); }

  // out[i] = F(c) by the centres function, then the form from it.
  void mean_value_batch_from_centres(const KernelSources& s) {
    llvm::Function* f = define_box_batch(Kernel::MeanValueBatch);
    const llvm::FunctionCallee centres = module_.getOrInsertFunction(prefix_ + centres_suffix, f->getFunctionType());
    b_.CreateCall(centres, {f->getArg(0), f->getArg(1), f->getArg(2), f->getArg(3), f->getArg(4)});
    batch_loop(f, [&](const std::vector<IntervalValue>& box) {
      return mean_value(s, {box[0], box[1], box[2]}, &box[3]);
    }, true, true);
  }

  // P_mvf_parts_batch (KernelSet::mean_value_parts): F(c) by the centres
  // function where it has a module of its own, else in the loop.
  void mean_value_parts(const KernelSources& s, const KernelSet& set) {
    llvm::Function* f = define(Kernel::MeanValueParts, llvm::Type::getVoidTy(context_), box_batch_params());
    if (!s.use_mean_value) {
      const IntervalValue entire{constant(-INFINITY), constant(INFINITY)};
      return batch_loop_into(f, [&](const std::vector<IntervalValue>& box) {
        return std::vector<IntervalValue>{interval_tape(s.value, box)[0], entire, entire, entire, entire};
      }, {0, 1, 2, 3, 4}, false);
    }
    const bool apart = centres_apart(s, set);
    if (apart) {
      const llvm::FunctionCallee centres = module_.getOrInsertFunction(prefix_ + centres_suffix, f->getFunctionType());
      llvm::Value* second = b_.CreateGEP(interval_, f->getArg(4), f->getArg(0));
      b_.CreateCall(centres, {f->getArg(0), f->getArg(1), f->getArg(2), f->getArg(3), second});
    }
    batch_loop_into(f, [&](const std::vector<IntervalValue>& box) {
      const std::vector<IntervalValue> g = interval_tape(s.with_gradient, box);
      const IntervalValue centre = apart ? box[3] : value_at_centre(s, box);
      std::vector<IntervalValue> parts{form_from(g, centre, box), centre, g[1], g[2], g[3]};
      if (apart) parts.erase(parts.begin() + 1);
      return parts;
    }, apart ? std::vector<std::uint64_t>{0, 2, 3, 4} : std::vector<std::uint64_t>{0, 1, 2, 3, 4}, set.vectorized_intervals,
       apart ? std::optional<std::uint64_t>(1) : std::nullopt);
  }

  // The natural enclosure's batch kernel for a long tape.
  void long_interval_batch(Kernel kernel, const ir::Tape& tape) {
    llvm::Function* f = define(kernel, llvm::Type::getVoidTy(context_), {i64_, ptr_, ptr_, ptr_, ptr_});
    const ElementInputs boxes = [&](llvm::Value* i) -> std::vector<Lanes> {
      return {lanes(load_interval(f->getArg(1), i)), lanes(load_interval(f->getArg(2), i)), lanes(load_interval(f->getArg(3), i))};
    };
    programs_.block_loop(intervals(tape), f->getArg(0), boxes, [&](llvm::Value* i, const std::vector<Lanes>& v) {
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

  // Not a kernel of the table: the mean-value batch kernel's helper.
  static constexpr const char* centres_suffix = "_mvf_centres";

  llvm::Module& module_;
  const llvm::Module& ops_;
  llvm::LLVMContext& context_;
  llvm::IRBuilder<> b_;
  std::string prefix_;
  llvm::Type* f64_;
  llvm::Type* i64_;
  llvm::PointerType* ptr_;
  llvm::StructType* interval_;
  ProgramBuilder programs_;
  bool vectorized_intervals_ = false;  // KernelSet::vectorized_intervals
};

}  // namespace

std::vector<KernelGroup> kernel_groups(const KernelSources& sources, const KernelSet& set) {
  std::vector<KernelGroup> groups = {KernelGroup::Values};
  if (set.contains(Kernel::Gradient)) groups.push_back(KernelGroup::Gradient);
  if (KernelBuilder::centres_apart(sources, set)) groups.push_back(KernelGroup::MeanValueCentres);
  if (set.contains(Kernel::Interval)) groups.push_back(KernelGroup::Interval);
  if (set.contains(Kernel::MeanValue)) groups.push_back(KernelGroup::MeanValue);
  if (set.contains(Kernel::MeanValueParts)) groups.push_back(KernelGroup::MeanValueParts);
  if (set.contains(Kernel::RayBatch)) groups.push_back(KernelGroup::Ray);
  return groups;
}

void build_kernels(llvm::Module& module, const KernelSources& sources, std::string_view prefix, const KernelSet& set,
                   const std::vector<KernelGroup>& groups) {
  std::unique_ptr<llvm::Module> ops = evaluator_ops(module.getContext());
  KernelBuilder(module, *ops, prefix).build(sources, set, groups);
  link_used_evaluator_ops(module, std::move(ops));
}

}  // namespace isocloud::codegen::llvm_backend
