// The straight-line programs of the kernels (scalar programs and interval
// tapes) as LLVM code: in one piece where they are short, as a chain of
// bounded functions ("parts") where they are long, so that compiling stays
// linear in a formula's length (docs/architecture.md, codegen/).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <llvm/IR/IRBuilder.h>
#include <llvm/IR/Module.h>

#include "isocloud/codegen/kernels.h"
#include "isocloud/ir/tape.h"
#include "loops.h"

namespace isocloud::codegen::llvm_backend {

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

// Element i's inputs, and what takes element i's outputs, in a batch kernel.
using ElementInputs = std::function<std::vector<Lanes>(llvm::Value*)>;
using ElementOutputs = std::function<void(llvm::Value*, const std::vector<Lanes>&)>;

class ProgramBuilder {
 public:
  // Programs up to this long are built straight into the kernel; longer
  // ones as parts of part_length instructions, which pass values through an
  // array and run over blocks of up to vector_width elements (a 16 KB
  // polynomial took 80 s to compile in one piece, 9 s in parts).
  static constexpr std::size_t max_one_function_length = 512;
  static constexpr std::size_t part_length = 256;
  // The mean-value kernels' single and batch forms agree only if a program
  // the form applies to is built in one piece.
  static_assert(max_mean_value_instructions <= max_one_function_length);

  // Parts are named from `prefix`; code goes where `b` builds.
  ProgramBuilder(llvm::Module& module, llvm::IRBuilder<>& b, std::string prefix);

  static bool fits_one_function(std::span<const ir::Instruction> code) { return code.size() <= max_one_function_length; }

  // The program's outputs at one point or box.
  std::vector<Lanes> lower(const Program& p, const std::vector<Lanes>& inputs);

  // The body of a long program's batch kernel: for blocks of elements i < n,
  // inputs(i) go into the spill array, the parts run over the block, and
  // outputs(i, values) takes the results.
  void block_loop(const Program& p, llvm::Value* n, const ElementInputs& inputs, const ElementOutputs& outputs);

  // Whether calls now being built are kept as calls: inside the parts of a
  // program that is not vectorised.
  bool keeps_calls() const { return keeps_calls_; }

  // Frees the spill arrays at every return of the functions that took one;
  // once they are complete.
  void free_spill_arrays();

 private:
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

  const Parts& parts_of(const Program& p);
  llvm::Function* part(const Program& p, const std::vector<std::int64_t>& slot, std::size_t begin, std::size_t end);
  llvm::Value* spilled_at(llvm::Value* spill, std::int64_t slot, llvm::Value* j, unsigned width, unsigned lane);
  Lanes load_spilled(llvm::Value* spill, std::int64_t slot, llvm::Value* j, unsigned width);
  void store_spilled(const Lanes& v, llvm::Value* spill, std::int64_t slot, llvm::Value* j);
  llvm::Value* spill_array(const Parts& parts, unsigned width);
  llvm::Function* checked_malloc();

  llvm::Module& module_;
  llvm::IRBuilder<>& b_;
  llvm::LLVMContext& context_;
  std::string prefix_;
  llvm::Type* f64_;
  llvm::IntegerType* i64_;
  llvm::PointerType* ptr_;
  std::map<std::pair<const void*, bool>, Parts> parts_;  // by program and Program::vectorized
  unsigned part_count_ = 0;
  std::vector<std::pair<llvm::Function*, llvm::Value*>> heap_arrays_;
  bool keeps_calls_ = false;
};

}  // namespace isocloud::codegen::llvm_backend
