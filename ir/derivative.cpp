#include "isocloud/ir/derivative.h"

#include "isocloud/ir/tape.h"

namespace isocloud::ir {

NodeId Differentiator::derivative(NodeId f, Var v) {
  auto& memo = memo_[static_cast<int>(v)];
  if (const auto it = memo.find(f); it != memo.end()) return it->second;
  // Operands have smaller ids, so increasing id order differentiates every
  // operand before its users, without recursion.
  for (NodeId id : reachable(graph_, std::span<const NodeId>(&f, 1))) {
    if (!memo.contains(id)) memo.emplace(id, rule(id, v));
    if (graph_.size() > node_limit_) throw GraphTooLarge();
  }
  return memo.at(f);
}

Gradient Differentiator::gradient(NodeId f) {
  return {derivative(f, Var::X), derivative(f, Var::Y), derivative(f, Var::Z)};
}

Hessian Differentiator::hessian(NodeId f) {
  const Gradient g = gradient(f);
  Hessian h{};
  for (int i = 0; i < 3; ++i) {
    for (int j = i; j < 3; ++j) {
      h[i][j] = derivative(g[i], static_cast<Var>(j));
      h[j][i] = h[i][j];
    }
  }
  return h;
}

NodeId term_product(Graph& graph, NodeId a, NodeId b) {
  return graph.is_const(a, 0.0) || graph.is_const(b, 0.0) ? graph.constant(0.0) : graph.mul(a, b);
}

NodeId term_quotient(Graph& graph, NodeId numerator, NodeId denominator) {
  return graph.is_const(numerator, 0.0) && !graph.is_const(denominator) ? numerator
                                                                         : graph.div(numerator, denominator);
}

NodeId Differentiator::rule(NodeId id, Var v) {
  Graph& g = graph_;
  const Node node = g.node(id);
  const auto& memo = memo_[static_cast<int>(v)];
  const NodeId a = node.a;
  const NodeId b = node.b;
  const auto c = [&g](double value) { return g.constant(value); };
  const NodeId da = arity(node.op) >= 1 ? memo.at(a) : c(0.0);
  const NodeId db = arity(node.op) >= 2 ? memo.at(b) : c(0.0);
  // Operands that do not depend on v give a structural zero, without building
  // the rest of the rule.
  if (node.op != Op::Var && g.is_const(da, 0.0) && g.is_const(db, 0.0)) return c(0.0);
  const auto times = [&g](NodeId p, NodeId q) { return term_product(g, p, q); };
  const auto over = [&g](NodeId p, NodeId q) { return term_quotient(g, p, q); };
  const auto half_sum_with_sign = [&](double s) {
    // min/max(a, b) = (a + b -/+ |a - b|) / 2, so the derivative is
    // (da + db -/+ sign(a - b) (da - db)) / 2
    const NodeId jump = times(g.apply(Op::Sign, g.sub(a, b)), g.sub(da, db));
    return g.mul(c(0.5), s < 0 ? g.sub(g.add(da, db), jump) : g.add(g.add(da, db), jump));
  };

  switch (node.op) {
    case Op::Const: return c(0.0);
    case Op::Var: return c(node.n == static_cast<int>(v) ? 1.0 : 0.0);
    case Op::Add: return g.add(da, db);
    case Op::Sub: return g.sub(da, db);
    case Op::Mul: return g.add(times(da, b), times(a, db));
    case Op::Div: return over(g.sub(times(da, b), times(a, db)), g.pow_int(b, 2));
    case Op::Neg: return g.neg(da);
    case Op::PowInt: return g.mul(g.mul(c(node.n), g.pow_int(a, node.n - 1)), da);
    case Op::Pow:
      if (g.is_const(b)) {
        const double e = g.node(b).value;
        return g.mul(g.mul(c(e), g.pow(a, c(e - 1.0))), da);
      }
      if (g.is_const(a)) {
        // c^b: 0^b is 0 wherever it is differentiable (b > 0)
        if (g.is_const(a, 0.0)) return c(0.0);
        return g.mul(g.mul(id, g.apply(Op::Log, a)), db);
      }
      return g.mul(id, g.add(times(db, g.apply(Op::Log, a)), over(times(b, da), a)));
    case Op::Sqrt: return g.div(da, g.mul(c(2.0), id));
    case Op::Abs: return g.mul(g.apply(Op::Sign, a), da);
    case Op::Sign: return c(0.0);
    case Op::Exp: return g.mul(id, da);
    case Op::Log: return g.div(da, a);
    case Op::Sin: return g.mul(g.apply(Op::Cos, a), da);
    case Op::Cos: return g.neg(g.mul(g.apply(Op::Sin, a), da));
    case Op::Tan: return g.div(da, g.pow_int(g.apply(Op::Cos, a), 2));
    case Op::Asin: return g.div(da, g.apply(Op::Sqrt, g.sub(c(1.0), g.pow_int(a, 2))));
    case Op::Acos: return g.neg(g.div(da, g.apply(Op::Sqrt, g.sub(c(1.0), g.pow_int(a, 2)))));
    case Op::Atan: return g.div(da, g.add(c(1.0), g.pow_int(a, 2)));
    case Op::Atan2:  // atan2(a, b) is the angle of the point (b, a)
      return over(g.sub(times(b, da), times(a, db)), g.add(g.pow_int(a, 2), g.pow_int(b, 2)));
    case Op::Sinh: return g.mul(g.apply(Op::Cosh, a), da);
    case Op::Cosh: return g.mul(g.apply(Op::Sinh, a), da);
    case Op::Tanh: return g.mul(g.sub(c(1.0), g.pow_int(id, 2)), da);
    case Op::Min: return half_sum_with_sign(-1.0);
    case Op::Max: return half_sum_with_sign(+1.0);
    case Op::Cheb: {
      // T_n' = 2n (sum of T_k over 0 < k < n with n - k odd) + n when n is odd:
      // lower Chebyshev polynomials only, so no division appears.
      NodeId sum = c(0.0);
      for (int k = node.n - 1; k > 0; k -= 2) sum = g.add(sum, g.chebyshev(k, a));
      const NodeId slope = g.add(g.mul(c(2.0 * node.n), sum), c(node.n % 2 == 1 ? node.n : 0.0));
      return g.mul(slope, da);
    }
  }
  return c(0.0);
}

NodeId derivative(Graph& graph, NodeId f, Var v) { return Differentiator(graph).derivative(f, v); }
Gradient gradient(Graph& graph, NodeId f) { return Differentiator(graph).gradient(f); }
Hessian hessian(Graph& graph, NodeId f) { return Differentiator(graph).hessian(f); }

}  // namespace isocloud::ir
