// The scalar form of a tape for code generation: integer powers and
// Chebyshev polynomials expanded into products and differences, in the very
// order of operations of the interpreter (ir/scalar.cpp), so that compiled
// point, batch and gradient code agrees with it to the bit. The LLVM and the
// C back ends both translate this, one instruction at a time.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "isocloud/ir/tape.h"

namespace isocloud::codegen {

struct ScalarProgram {
  // Only operations with one C operator or library call: no PowInt, no Cheb.
  std::vector<ir::Instruction> instructions;
  std::vector<std::uint32_t> outputs;  // the slot of each root of the tape
};

ScalarProgram lower_to_scalar(const ir::Tape& tape);

// Runs the program at (x, y, z), one instruction at a time with ir/scalar.h's
// meaning: what the compiled kernels compute, in their order. Writes one value
// per output into `out`; `slots` is scratch of at least
// program.instructions.size(), so threads with scratch of their own may call
// it at once.
void interpret_scalar(const ScalarProgram& program, double x, double y, double z, std::span<double> slots,
                      std::span<double> out);

}  // namespace isocloud::codegen
