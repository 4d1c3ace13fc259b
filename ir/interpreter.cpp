#include "isocloud/ir/interpreter.h"

#include <utility>

#include "isocloud/ir/scalar.h"

namespace isocloud::ir {

Interpreter::Interpreter(Tape tape) : tape_(std::move(tape)), slots_(tape_.instructions().size()) {}

void Interpreter::evaluate(double x, double y, double z, std::span<double> out) {
  const double point[3] = {x, y, z};
  const auto program = tape_.instructions();
  for (std::size_t i = 0; i < program.size(); ++i) {
    const Instruction& in = program[i];
    switch (in.op) {
      case Op::Const: slots_[i] = in.value; break;
      case Op::Var: slots_[i] = point[in.n]; break;
      default: slots_[i] = apply(in.op, slots_[in.a], slots_[in.b], in.n); break;
    }
  }
  const auto outputs = tape_.outputs();
  for (std::size_t k = 0; k < outputs.size() && k < out.size(); ++k) out[k] = slots_[outputs[k]];
}

double Interpreter::operator()(double x, double y, double z) {
  double value = 0;
  evaluate(x, y, z, std::span<double>(&value, 1));
  return value;
}

double evaluate(const Graph& graph, NodeId root, double x, double y, double z) {
  Interpreter interpreter(Tape(graph, std::span<const NodeId>(&root, 1)));
  return interpreter(x, y, z);
}

}  // namespace isocloud::ir
