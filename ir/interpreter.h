// The reference evaluator: runs a Tape at a point in double precision.
// Every compiled evaluator is tested against it; codegen's `interpreter`
// back end (the choice where no JIT is available) is built on it.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "isocloud/ir/tape.h"

namespace isocloud::ir {

// Holds its scratch memory, so use one Interpreter per thread.
class Interpreter {
 public:
  explicit Interpreter(Tape tape);

  // Writes the value of every root of the tape at (x, y, z) into `out`
  // (size: the number of roots).
  void evaluate(double x, double y, double z, std::span<double> out);
  // The value of the first root.
  double operator()(double x, double y, double z);

  const Tape& tape() const { return tape_; }

 private:
  Tape tape_;
  std::vector<double> slots_;
};

// One-off evaluation of a single node, for tests and the command line.
double evaluate(const Graph& graph, NodeId root, double x, double y, double z);

}  // namespace isocloud::ir
