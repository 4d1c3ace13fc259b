// Symbolic differentiation. Derivatives are built in the same Graph as the
// function, so they share its subexpressions and each other's.
#pragma once

#include <array>
#include <unordered_map>

#include "isocloud/ir/graph.h"

namespace isocloud::ir {

using Gradient = std::array<NodeId, 3>;
using Hessian = std::array<std::array<NodeId, 3>, 3>;  // symmetric: [i][j] == [j][i]

// Remembers every derivative it has built, so that the gradient, the Hessian
// and higher derivatives of one function are each built once.
class Differentiator {
 public:
  explicit Differentiator(Graph& graph) : graph_(graph) {}

  NodeId derivative(NodeId f, Var v);
  Gradient gradient(NodeId f);
  Hessian hessian(NodeId f);

  Graph& graph() { return graph_; }

 private:
  NodeId rule(NodeId id, Var v);  // d(id)/dv, given the derivatives of its operands

  Graph& graph_;
  std::unordered_map<NodeId, NodeId> memo_[3];
};

NodeId derivative(Graph& graph, NodeId f, Var v);
Gradient gradient(Graph& graph, NodeId f);
Hessian hessian(Graph& graph, NodeId f);

}  // namespace isocloud::ir
