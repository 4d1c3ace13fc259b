// The scalar form of a tape for code generation: integer powers expanded into
// products, and polynomial subexpressions in Horner form with fused
// multiply-adds. The LLVM and the C back ends both translate this, one
// instruction at a time, and the interpreter back end runs it, so that the
// three compute the same point, batch and gradient values to the bit.
//
// Rewriting changes rounding, so the values are not ir::Interpreter's to the
// bit: each rewritten polynomial P is within value_tolerance * |P| of its
// exact value, |P| being P evaluated with every constant and variable
// replaced by its absolute value and every subtraction by an addition (the
// sum of the absolute values of its terms). Interval tapes are not rewritten.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "isocloud/ir/tape.h"

namespace isocloud::codegen {

// See above: 64 units of 2^-52 cover Horner's error bound (2d rounding
// errors for degree d) up to degree 20 with room for the rounding of the
// expanded coefficients.
inline constexpr double value_tolerance = 64 * 0x1p-52;

// The highest order n whose T_n(a) is lowered as a polynomial in a^2 (times
// a for odd n) in Horner form; higher orders keep the three-term
// recurrence. The power basis loses sum|t_k| ~ (1 + sqrt 2)^n / 2 units of
// rounding at |a| = 1 (1e-8 for n = 20), the recurrence about n^2.
inline constexpr int max_horner_chebyshev_order = 20;

struct ScalarProgram {
  // Only operations with one C operator or library call (no PowInt, no
  // Cheb), and fused multiply-adds (is_fused_multiply_add).
  std::vector<ir::Instruction> instructions;
  std::vector<std::uint32_t> outputs;  // the slot of each root of the tape
};

// A fused multiply-add, slot[a] * slot[b] + slot[c] rounded once (C's fma),
// is an Op::Mul whose n is c + 1; every other Mul has n = 0.
inline bool is_fused_multiply_add(const ir::Instruction& in) { return in.op == ir::Op::Mul && in.n > 0; }
inline std::uint32_t addend_slot(const ir::Instruction& in) { return static_cast<std::uint32_t>(in.n - 1); }

// The slots an instruction of a scalar program or of a tape reads: its
// operands, and a fused multiply-add's addend.
struct OperandSlots {
  std::array<std::uint32_t, 3> slot{};
  int count = 0;
};
OperandSlots operand_slots(const ir::Instruction& in);

// Polynomial subexpressions of x, y and z (sums, differences, products and
// integer powers of constants and variables, T_n of them, divisions by
// constants) are expanded and written in Horner form, in the order of
// variables that takes fewest instructions, wherever that takes fewer
// instructions than the tape's form.
ScalarProgram lower_to_scalar(const ir::Tape& tape);

// Runs the program at (x, y, z), one instruction at a time with ir/scalar.h's
// meaning (and std::fma): what the compiled kernels compute, in their order.
// Writes one value per output into `out`; `slots` is scratch of at least
// program.instructions.size(), so threads with scratch of their own may call
// it at once.
void interpret_scalar(const ScalarProgram& program, double x, double y, double z, std::span<double> slots,
                      std::span<double> out);

}  // namespace isocloud::codegen
