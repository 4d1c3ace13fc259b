#include "isocloud/ir/sign_form.h"

#include <optional>
#include <vector>

namespace isocloud::ir {

namespace {

// Whether `id` is >= 0 wherever it is defined, by its construction alone.
bool non_negative(const Graph& g, NodeId id) {
  const Node& n = g.node(id);
  switch (n.op) {
    case Op::Const: return n.value >= 0;
    case Op::PowInt: return n.n % 2 == 0 || non_negative(g, n.a);
    case Op::Sqrt:
    case Op::Abs:
    case Op::Exp:
    case Op::Cosh: return true;
    case Op::Add:
    case Op::Mul: return non_negative(g, n.a) && non_negative(g, n.b);
    case Op::Pow: return non_negative(g, n.a);
    default: return false;
  }
}

struct Term {
  bool negative;
  NodeId node;
};

// The terms of f's top-level sum, with their signs.
void collect_terms(const Graph& g, NodeId id, bool negative, std::vector<Term>& terms) {
  const Node& n = g.node(id);
  if (n.op == Op::Add || n.op == Op::Sub) {
    collect_terms(g, n.a, negative, terms);
    collect_terms(g, n.b, n.op == Op::Sub ? !negative : negative, terms);
  } else if (n.op == Op::Neg) {
    collect_terms(g, n.a, !negative, terms);
  } else {
    terms.push_back({negative, id});
  }
}

// Whether `id` is 0 wherever it is defined, by its construction alone (the
// simplifier keeps 0 * sqrt(y), which is partial).
bool zero_where_defined(const Graph& g, NodeId id) {
  const Node& n = g.node(id);
  switch (n.op) {
    case Op::Const: return n.value == 0;
    case Op::Mul: return zero_where_defined(g, n.a) || zero_where_defined(g, n.b);
    case Op::Div: return zero_where_defined(g, n.a);
    case Op::PowInt: return n.n > 0 && zero_where_defined(g, n.a);
    case Op::Neg:
    case Op::Abs:
    case Op::Sqrt: return zero_where_defined(g, n.a);
    default: return false;
  }
}

// The first term's non-negative denominator, if any. A denominator that is
// zero wherever it is defined is not one: f is undefined everywhere, and
// clearing it would make f zero everywhere (0/0 would fill the box).
std::optional<NodeId> clearable_denominator(const Graph& g, const std::vector<Term>& terms) {
  for (const Term& t : terms) {
    const Node& n = g.node(t.node);
    if (n.op == Op::Div && non_negative(g, n.b) && !zero_where_defined(g, n.b)) return n.b;
  }
  return std::nullopt;
}

// The sum of the terms, each multiplied by q (a / q becoming a).
NodeId times_denominator(Graph& g, const std::vector<Term>& terms, NodeId q) {
  std::optional<NodeId> sum;
  for (const Term& t : terms) {
    const Node& n = g.node(t.node);
    NodeId scaled = n.op == Op::Div && n.b == q ? n.a : g.mul(t.node, q);
    if (t.negative) scaled = g.neg(scaled);
    sum = sum ? g.add(*sum, scaled) : scaled;
  }
  return *sum;
}

}  // namespace

NodeId sign_form(Graph& graph, NodeId f) {
  constexpr int max_denominators = 4;  // each one multiplies the other terms
  for (int k = 0; k < max_denominators; ++k) {
    std::vector<Term> terms;
    collect_terms(graph, f, false, terms);
    const std::optional<NodeId> q = clearable_denominator(graph, terms);
    if (!q) break;
    f = times_denominator(graph, terms, *q);
  }
  return f;
}

}  // namespace isocloud::ir
