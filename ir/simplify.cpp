// The simplifying constructors of Graph. Each rule keeps the value wherever the
// expression it replaces is defined, and is defined exactly where it is: a rule
// that drops an operand (0*t, t^0, T_0(t)) applies only where that operand is
// total. The rules are applied as nodes are built, so every node in a Graph is
// already in simplified, canonical form.
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "isocloud/ir/graph.h"

namespace isocloud::ir {

namespace {

bool is_integer_exponent(double v) {
  return v == std::trunc(v) && std::fabs(v) <= Graph::max_int_exponent;
}

}  // namespace

// Canonical operand order for commutative operations, the same for either
// order given, and the order people write: a constant last in a sum (t + 2)
// and first elsewhere (2*t); else an operand of the same family (+ and -, or
// * and /) first, so that chains lean left (a - b + c) and print without
// parentheses; else by id.
NodeId Graph::commutative(Op op, NodeId a, NodeId b) {
  const auto family = [](Op o) { return o == Op::Sub ? Op::Add : (o == Op::Div ? Op::Mul : o); };
  const int constant_rank = op == Op::Add ? 2 : 0;
  const auto rank = [&](NodeId id) {
    return std::tuple{is_const(id) ? constant_rank : 1, family(nodes_[id].op) == family(op) ? 0 : 1, id};
  };
  if (rank(b) < rank(a)) std::swap(a, b);
  return fold_or_intern(Node{op, a, b, 0, 0.0});
}

// 1 wherever a is defined: 0*a + 1 for a partial a, so that log(x)^0 stays
// undefined for x <= 0.
NodeId Graph::one_where_defined(NodeId a) {
  return is_total(a) ? constant(1.0) : add(mul(constant(0.0), a), constant(1.0));
}

NodeId Graph::add(NodeId a, NodeId b) {
  if (is_const(a, 0.0)) return b;
  if (is_const(b, 0.0)) return a;
  if (is_const(a) && !is_const(b)) std::swap(a, b);  // a non-constant term first
  const Node na = nodes_[a];
  const Node nb = nodes_[b];
  if (nb.op == Op::Neg) return sub(a, nb.a);
  if (na.op == Op::Neg) return sub(b, na.a);
  if (is_const(b) && !is_const(a)) {
    const double c = nb.value;
    if (c < 0) return sub(a, constant(-c));
    // (t + c2) + c = t + (c2 + c), and (t - c2) + c = t + (c - c2)
    if (na.op == Op::Add && is_const(na.b) && std::isfinite(c + nodes_[na.b].value))
      return add(na.a, constant(c + nodes_[na.b].value));
    if (na.op == Op::Sub && is_const(na.b) && std::isfinite(c - nodes_[na.b].value))
      return add(na.a, constant(c - nodes_[na.b].value));
    if (na.op == Op::Sub && is_const(na.a) && std::isfinite(c + nodes_[na.a].value))
      return sub(constant(c + nodes_[na.a].value), na.b);
  }
  return commutative(Op::Add, a, b);
}

NodeId Graph::sub(NodeId a, NodeId b) {
  if (is_const(b, 0.0)) return a;
  if (is_const(a, 0.0)) return neg(b);
  const Node na = nodes_[a];
  const Node nb = nodes_[b];
  if (nb.op == Op::Neg) return add(a, nb.a);
  if (is_const(b) && !is_const(a)) {
    const double c = nb.value;
    if (c < 0) return add(a, constant(-c));
    // (t + c1) - c = t + (c1 - c), and (t - c1) - c = t - (c1 + c)
    if (na.op == Op::Add && is_const(na.b) && std::isfinite(nodes_[na.b].value - c))
      return add(na.a, constant(nodes_[na.b].value - c));
    if (na.op == Op::Sub && is_const(na.b) && std::isfinite(nodes_[na.b].value + c))
      return sub(na.a, constant(nodes_[na.b].value + c));
  }
  return fold_or_intern(Node{Op::Sub, a, b, 0, 0.0});
}

NodeId Graph::mul(NodeId a, NodeId b) {
  if (is_const(b) && !is_const(a)) std::swap(a, b);  // a constant factor first
  if (is_const(a, 0.0) && is_total(b)) return a;  // else 0*t stays: undefined where t is
  if (is_const(a, 1.0)) return b;
  if (is_const(a, -1.0)) return neg(b);
  const Node na = nodes_[a];
  const Node nb = nodes_[b];
  if (na.op == Op::Neg) return neg(mul(na.a, b));
  if (nb.op == Op::Neg) return neg(mul(a, nb.a));
  // A negative constant factor too, also where both are constants: -5*1e308
  // does not fold (it overflows), and must be the node -(5*1e308) is.
  if (is_const(a) && na.value < 0) return neg(mul(constant(-na.value), b));
  if (is_const(b) && nb.value < 0) return neg(mul(a, constant(-nb.value)));
  if (is_const(a) && !is_const(b)) {
    // c * (c2 * t) = (c * c2) * t
    if (nb.op == Op::Mul && is_const(nb.a) && std::isfinite(na.value * nodes_[nb.a].value))
      return mul(constant(na.value * nodes_[nb.a].value), nb.b);
  }
  if (a == b) return pow_int(a, 2);
  // t^m * t^k = t^(m+k) and t^m * t = t^(m+1) for positive powers
  const auto positive_power = [this](NodeId id) {
    const Node& n = nodes_[id];
    return n.op == Op::PowInt && n.n > 0 ? std::pair{n.a, n.n} : std::pair{id, 1};
  };
  const auto [base_a, exp_a] = positive_power(a);
  const auto [base_b, exp_b] = positive_power(b);
  if (base_a == base_b && !is_const(base_a) && exp_a + exp_b <= max_int_exponent)
    return pow_int(base_a, exp_a + exp_b);
  return commutative(Op::Mul, a, b);
}

NodeId Graph::div(NodeId a, NodeId b) {
  if (is_const(b, 1.0)) return a;
  if (is_const(b, -1.0)) return neg(a);
  const Node na = nodes_[a];
  const Node nb = nodes_[b];
  if (na.op == Op::Neg) return neg(div(na.a, b));
  if (nb.op == Op::Neg) return neg(div(a, nb.a));
  // Likewise -5/0, which does not fold, is the node -(5/0) is.
  if (is_const(a) && na.value < 0) return neg(div(constant(-na.value), b));
  if (is_const(b) && nb.value < 0) return neg(div(a, constant(-nb.value)));
  return fold_or_intern(Node{Op::Div, a, b, 0, 0.0});
}

NodeId Graph::neg(NodeId a) {
  const Node na = nodes_[a];
  if (na.op == Op::Const) return constant(-na.value);
  if (na.op == Op::Neg) return na.a;
  if (na.op == Op::Sub) return sub(na.b, na.a);  // -(p - q) = q - p
  // -(0*t) = 0*t and -(0/t) = 0/t: the sign of a zero is not kept (-0 is 0).
  // 0/t itself stays: it is undefined where t is 0, which no structure rules out.
  if ((na.op == Op::Mul || na.op == Op::Div) && is_const(na.a, 0.0)) return a;
  return intern(Node{Op::Neg, a, 0, 0, 0.0});
}

NodeId Graph::pow_int(NodeId a, int n) {
  if (std::abs(n) > max_int_exponent) throw std::invalid_argument("ir::Graph::pow_int: exponent too large");
  if (n == 0) return one_where_defined(a);
  if (n == 1) return a;
  const Node na = nodes_[a];
  if (na.op == Op::Neg) return n % 2 == 0 ? pow_int(na.a, n) : neg(pow_int(na.a, n));
  // (t^m)^n = t^(m n) for integers m, n, but not both negative: (t^-1)^-1 is
  // undefined at t = 0, where t is not
  const bool both_negative = na.n < 0 && n < 0;
  if (na.op == Op::PowInt && !both_negative && std::abs(static_cast<long long>(na.n) * n) <= max_int_exponent)
    return pow_int(na.a, na.n * n);
  return fold_or_intern(Node{Op::PowInt, a, 0, n, 0.0});
}

NodeId Graph::pow(NodeId a, NodeId b) {
  if (is_const(b) && is_integer_exponent(nodes_[b].value))
    return pow_int(a, static_cast<int>(nodes_[b].value));
  // a^0.5 is sqrt(a) on the same domain (a >= 0). LLVM makes this rewrite in
  // the JIT's code on its own, and sqrt is correctly rounded where the C
  // library's pow is not, so making it here keeps the back ends' results
  // the same to the bit.
  if (is_const(b, 0.5)) return apply(Op::Sqrt, a);
  return fold_or_intern(Node{Op::Pow, a, b, 0, 0.0});
}

NodeId Graph::chebyshev(int n, NodeId a) {
  if (n < 0) throw std::invalid_argument("ir::Graph::chebyshev: negative order");
  if (n == 0) return one_where_defined(a);
  if (n == 1) return a;
  const Node na = nodes_[a];
  // T_n(-t) = (-1)^n T_n(t)
  if (na.op == Op::Neg) return n % 2 == 0 ? chebyshev(n, na.a) : neg(chebyshev(n, na.a));
  return fold_or_intern(Node{Op::Cheb, a, 0, n, 0.0});
}

NodeId Graph::apply(Op op, NodeId a, NodeId b) {
  switch (op) {
    case Op::Add: return add(a, b);
    case Op::Sub: return sub(a, b);
    case Op::Mul: return mul(a, b);
    case Op::Div: return div(a, b);
    case Op::Neg: return neg(a);
    case Op::Pow: return pow(a, b);
    case Op::Min:
    case Op::Max: return a == b ? a : commutative(op, a, b);
    case Op::Abs: {
      const Node na = nodes_[a];
      if (na.op == Op::Neg || na.op == Op::Abs) return apply(Op::Abs, na.a);
      break;
    }
    case Op::Const:
    case Op::Var:
    case Op::PowInt:
    case Op::Cheb: throw std::invalid_argument("ir::Graph::apply: use the dedicated constructor");
    default: break;
  }
  return fold_or_intern(Node{op, a, arity(op) == 2 ? b : 0, 0, 0.0});
}

}  // namespace isocloud::ir
