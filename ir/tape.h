// A straight-line program for a set of expression roots: the nodes they reach,
// in topological order, each writing one slot. The interpreter runs it; the
// code generators translate it instruction by instruction.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "isocloud/ir/graph.h"

namespace isocloud::ir {

struct Instruction {
  Op op;
  std::uint32_t a = 0;  // operand slots (earlier instructions)
  std::uint32_t b = 0;
  int n = 0;            // as Node::n
  double value = 0;     // as Node::value
};

class Tape {
 public:
  Tape(const Graph& graph, std::span<const NodeId> roots);

  // Slot i holds the result of instructions()[i].
  std::span<const Instruction> instructions() const { return instructions_; }
  // The slot holding each root, in the order the roots were given.
  std::span<const std::uint32_t> outputs() const { return outputs_; }

 private:
  std::vector<Instruction> instructions_;
  std::vector<std::uint32_t> outputs_;
};

// The nodes reachable from the roots (the roots included), in increasing id order.
std::vector<NodeId> reachable(const Graph& graph, std::span<const NodeId> roots);

}  // namespace isocloud::ir
