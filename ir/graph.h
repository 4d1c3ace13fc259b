// The expression graph: a hash-consed DAG in which structurally equal
// subexpressions are one node.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "isocloud/ir/op.h"

namespace isocloud::ir {

using NodeId = std::uint32_t;

enum class Var : int { X = 0, Y = 1, Z = 2 };

struct Node {
  Op op;
  NodeId a = 0;       // first operand (arity >= 1)
  NodeId b = 0;       // second operand (arity 2)
  int n = 0;          // Var index, PowInt exponent or Chebyshev order
  double value = 0;   // Const value
};

// Owns the nodes of any number of expressions. Every constructor returns an
// existing node when an equal one exists, so NodeId equality is structural
// equality. Operands always have smaller ids than the nodes using them, so
// increasing id order is a topological order.
//
// The constructors simplify as they build (constant folding, the identities
// 0*a, 1*a, a+0, a^1, a^0, merging of constants, canonical operand order of
// commutative operations, negation pulled outward). Every rewrite keeps the
// value wherever the original expression is defined, and never widens the
// domain: 0*a and a^0 fold only where a is total (see is_total), 0/a never.
// None of them changes where an integer power stays an integer power.
//
// Not thread-safe: one Graph is built by one thread at a time.
class Graph {
 public:
  Graph();

  const Node& node(NodeId id) const { return nodes_[id]; }
  std::size_t size() const { return nodes_.size(); }

  NodeId constant(double value);
  NodeId var(Var v) const { return vars_[static_cast<int>(v)]; }
  NodeId x() const { return vars_[0]; }
  NodeId y() const { return vars_[1]; }
  NodeId z() const { return vars_[2]; }

  NodeId add(NodeId a, NodeId b);
  NodeId sub(NodeId a, NodeId b);
  NodeId mul(NodeId a, NodeId b);
  NodeId div(NodeId a, NodeId b);
  NodeId neg(NodeId a);
  NodeId pow_int(NodeId a, int n);
  NodeId pow(NodeId a, NodeId b);     // an integer constant exponent becomes pow_int, 0.5 sqrt
  NodeId chebyshev(int n, NodeId a);  // n >= 0
  // Any operation by kind: unary (b ignored) or binary. Not for Const, Var,
  // PowInt and Cheb, which have their own constructors.
  NodeId apply(Op op, NodeId a, NodeId b = 0);

  bool is_const(NodeId id) const { return nodes_[id].op == Op::Const; }
  bool is_const(NodeId id, double v) const { return is_const(id) && nodes_[id].value == v; }
  // Whether the node is defined at every real (x, y, z), by construction: its
  // operations are total (+, -, *, integer powers n >= 0, sin, cos, exp, abs,
  // min, max, ... and c^b for a constant c > 0) all the way down to constants
  // and variables. False for anything with a division, sqrt, log, tan, asin,
  // acos, a negative power or a general power. Overflow does not count (exp
  // is total). Known for every node as it is built, in constant time.
  bool is_total(NodeId id) const { return total_[id]; }

  // Largest |n| kept as an integer power; larger integer exponents stay Pow.
  static constexpr int max_int_exponent = 1 << 20;

 private:
  NodeId intern(const Node& node);
  NodeId fold_or_intern(const Node& node);
  NodeId commutative(Op op, NodeId a, NodeId b);
  NodeId one_where_defined(NodeId a);
  bool total_operation(const Node& node) const;

  struct Key {
    Op op;
    NodeId a, b;
    int n;
    std::uint64_t bits;
    bool operator==(const Key&) const = default;
  };
  static Key key_of(const Node& node);
  static std::size_t hash(const Key& k);
  void grow_index();

  std::vector<Node> nodes_;
  std::vector<bool> total_;  // is_total, by id
  // The nodes by key: open addressing over node ids, a power of two of
  // slots at most half full. A node-based hash map's lookups missed the
  // caches on formulas of a megabyte (half the front end's time).
  static constexpr NodeId no_node = UINT32_MAX;
  std::vector<NodeId> index_;
  NodeId vars_[3];
};

}  // namespace isocloud::ir
