// Node storage and hash-consing; the simplifying constructors are in simplify.cpp.
#include "isocloud/ir/graph.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

#include "isocloud/ir/scalar.h"

namespace isocloud::ir {

// Mixed to the last bit (murmur3's finaliser), since the index keeps only
// the low bits, and constants' bits end in zeros.
std::size_t Graph::hash(const Key& k) {
  std::uint64_t h = static_cast<std::uint64_t>(k.op);
  for (std::uint64_t part : {std::uint64_t{k.a}, std::uint64_t{k.b},
                             static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.n)), k.bits}) {
    h ^= part + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  }
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdULL;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ULL;
  h ^= h >> 33;
  return static_cast<std::size_t>(h);
}

Graph::Key Graph::key_of(const Node& node) {
  const int ops = arity(node.op);
  return {node.op, ops >= 1 ? node.a : 0, ops >= 2 ? node.b : 0, node.n,
          node.op == Op::Const ? std::bit_cast<std::uint64_t>(node.value) : 0};
}

void Graph::grow_index() {
  std::vector<NodeId> bigger(std::max<std::size_t>(64, 2 * index_.size()), no_node);
  const std::size_t mask = bigger.size() - 1;
  for (std::size_t id = 0; id < nodes_.size(); ++id) {
    std::size_t i = hash(key_of(nodes_[id])) & mask;
    while (bigger[i] != no_node) i = (i + 1) & mask;
    bigger[i] = static_cast<NodeId>(id);
  }
  index_ = std::move(bigger);
}

Graph::Graph() {
  for (int i = 0; i < 3; ++i) vars_[i] = intern(Node{Op::Var, 0, 0, i, 0.0});
}

NodeId Graph::intern(const Node& node) {
  const Key key = key_of(node);
  if (2 * (nodes_.size() + 1) > index_.size()) grow_index();
  const std::size_t mask = index_.size() - 1;
  for (std::size_t i = hash(key) & mask;; i = (i + 1) & mask) {
    if (index_[i] == no_node) {
      index_[i] = static_cast<NodeId>(nodes_.size());
      nodes_.push_back(Node{key.op, key.a, key.b, key.n, node.op == Op::Const ? node.value : 0.0});
      total_.push_back(total_operation(nodes_.back()));
      return index_[i];
    }
    if (key_of(nodes_[index_[i]]) == key) return index_[i];
  }
}

// Whether the node is defined everywhere, given its operands' totality.
bool Graph::total_operation(const Node& node) const {
  const bool operands = (arity(node.op) < 1 || total_[node.a]) && (arity(node.op) < 2 || total_[node.b]);
  switch (node.op) {
    case Op::Div:
    case Op::Sqrt:
    case Op::Log:
    case Op::Tan:
    case Op::Asin:
    case Op::Acos: return false;
    case Op::PowInt: return node.n >= 0 && operands;
    case Op::Pow: return is_const(node.a) && nodes_[node.a].value > 0 && operands;
    default: return operands;
  }
}

NodeId Graph::constant(double value) {
  if (!std::isfinite(value)) throw std::invalid_argument("ir::Graph::constant: value is not finite");
  if (value == 0) value = 0.0;  // -0 and +0 are one constant
  return intern(Node{Op::Const, 0, 0, 0, value});
}

// Folds an operation whose operands are all constants, unless the result is
// not finite: 1/0 stays a division so that it is evaluated, and printed, as written.
NodeId Graph::fold_or_intern(const Node& node) {
  const int ops = arity(node.op);
  const bool all_const = (ops < 1 || is_const(node.a)) && (ops < 2 || is_const(node.b));
  if (all_const) {
    const double a = ops >= 1 ? nodes_[node.a].value : 0.0;
    const double b = ops >= 2 ? nodes_[node.b].value : 0.0;
    const double folded = ir::apply(node.op, a, b, node.n);
    if (std::isfinite(folded)) return constant(folded);
  }
  return intern(node);
}

}  // namespace isocloud::ir
