// Symbolic differentiation. Derivatives are built in the same Graph as the
// function, so they share its subexpressions and each other's.
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <unordered_map>

#include "isocloud/ir/graph.h"

namespace isocloud::ir {

using Gradient = std::array<NodeId, 3>;
using Hessian = std::array<std::array<NodeId, 3>, 3>;  // symmetric: [i][j] == [j][i]

// Thrown by a Differentiator whose graph would grow beyond its node limit.
struct GraphTooLarge : std::length_error {
  GraphTooLarge() : std::length_error("the expression graph grows beyond its node limit") {}
};

// Remembers every derivative it has built, so that the gradient, the Hessian
// and higher derivatives of one function are each built once.
class Differentiator {
 public:
  explicit Differentiator(Graph& graph) : graph_(graph) {}

  NodeId derivative(NodeId f, Var v);
  Gradient gradient(NodeId f);
  Hessian hessian(NodeId f);

  Graph& graph() { return graph_; }
  // Differentiation that grows the graph beyond `nodes` stops there and throws
  // GraphTooLarge (what it built so far stays in the graph, unused).
  void set_node_limit(std::size_t nodes) { node_limit_ = nodes; }

 private:
  NodeId rule(NodeId id, Var v);  // d(id)/dv, given the derivatives of its operands

  Graph& graph_;
  std::unordered_map<NodeId, NodeId> memo_[3];
  std::size_t node_limit_ = std::numeric_limits<std::size_t>::max();
};

// Products and quotients of derivative terms, in which the constant 0 is a
// structural zero: a term that does not depend on the variable. A product
// with a zero factor is 0, and so is a zero over a non-constant denominator,
// whatever the other operand's domain; Graph::mul and Graph::div keep 0*g and
// 0/g for a partial g instead. Derivatives are meaningful only where the
// function is defined, and there such a term is 0 (d/dx of log(y) is 0, not
// 0/y), so dropping it keeps derivative expressions small.
NodeId term_product(Graph& graph, NodeId a, NodeId b);
NodeId term_quotient(Graph& graph, NodeId numerator, NodeId denominator);

NodeId derivative(Graph& graph, NodeId f, Var v);
Gradient gradient(Graph& graph, NodeId f);
Hessian hessian(Graph& graph, NodeId f);

}  // namespace isocloud::ir
