#include "isocloud/codegen/scalar_program.h"

#include <cstdlib>

#include "isocloud/ir/scalar.h"

namespace isocloud::codegen {

namespace {

using ir::Instruction;
using ir::Op;

class Lowering {
 public:
  std::uint32_t emit(Instruction in) {
    program_.instructions.push_back(in);
    return static_cast<std::uint32_t>(program_.instructions.size() - 1);
  }
  std::uint32_t constant(double v) { return emit(Instruction{Op::Const, 0, 0, 0, v}); }
  std::uint32_t binary(Op op, std::uint32_t a, std::uint32_t b) { return emit(Instruction{op, a, b, 0, 0}); }

  // a^n as ir::pow_int computes it: binary exponentiation, then 1/result for n < 0.
  std::uint32_t pow_int(std::uint32_t a, int n) {
    unsigned long long e = static_cast<unsigned long long>(std::llabs(n));
    std::uint32_t square = a;
    bool have_result = false;
    std::uint32_t result = 0;
    while (e != 0) {
      if (e & 1U) {
        result = have_result ? binary(Op::Mul, result, square) : square;  // 1 * square is square exactly
        have_result = true;
      }
      e >>= 1U;
      if (e != 0) square = binary(Op::Mul, square, square);
    }
    if (!have_result) return constant(1.0);
    return n < 0 ? binary(Op::Div, constant(1.0), result) : result;
  }

  // T_n(a) as ir::chebyshev computes it: T_{k+1} = (2a) T_k - T_{k-1}.
  std::uint32_t chebyshev(std::uint32_t a, int n) {
    if (n == 0) return constant(1.0);
    const std::uint32_t twice = binary(Op::Mul, constant(2.0), a);
    std::uint32_t previous = constant(1.0), current = a;
    for (int k = 1; k < n; ++k) {
      const std::uint32_t next = binary(Op::Sub, binary(Op::Mul, twice, current), previous);
      previous = current;
      current = next;
    }
    return current;
  }

  ScalarProgram run(const ir::Tape& tape) {
    std::vector<std::uint32_t> slot;
    slot.reserve(tape.instructions().size());
    for (const Instruction& in : tape.instructions()) {
      Instruction copy = in;
      copy.a = ir::arity(in.op) >= 1 ? slot[in.a] : 0;
      copy.b = ir::arity(in.op) >= 2 ? slot[in.b] : 0;
      if (in.op == Op::PowInt) slot.push_back(pow_int(copy.a, in.n));
      else if (in.op == Op::Cheb) slot.push_back(chebyshev(copy.a, in.n));
      else slot.push_back(emit(copy));
    }
    for (std::uint32_t out : tape.outputs()) program_.outputs.push_back(slot[out]);
    return std::move(program_);
  }

 private:
  ScalarProgram program_;
};

}  // namespace

ScalarProgram lower_to_scalar(const ir::Tape& tape) { return Lowering().run(tape); }

void interpret_scalar(const ScalarProgram& program, double x, double y, double z, std::span<double> slots,
                      std::span<double> out) {
  const double point[3] = {x, y, z};
  for (std::size_t i = 0; i < program.instructions.size(); ++i) {
    const Instruction& in = program.instructions[i];
    if (in.op == Op::Const) slots[i] = in.value;
    else if (in.op == Op::Var) slots[i] = point[in.n];
    else slots[i] = ir::apply(in.op, slots[in.a], slots[in.b], in.n);
  }
  for (std::size_t k = 0; k < program.outputs.size(); ++k) out[k] = slots[program.outputs[k]];
}

}  // namespace isocloud::codegen
