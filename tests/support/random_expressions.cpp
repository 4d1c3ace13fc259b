#include "random_expressions.h"

#include <cmath>

#include "isocloud/ir/scalar.h"

namespace isocloud::testing {

namespace {

using ir::Op;

int pick(std::mt19937& rng, int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); }

RandomTree leaf(std::mt19937& rng) {
  if (pick(rng, 3) != 0) return RandomTree{Op::Var, pick(rng, 3), 0, {}};
  static const std::array<double, 10> constants = {0, 1, -1, 2, 0.5, -3, 3.25, 1e-3, 1e4, 0.1};
  return RandomTree{Op::Const, 0, constants[pick(rng, static_cast<int>(constants.size()))], {}};
}

constexpr std::array<Op, 21> function_ops = {Op::Div,  Op::Sqrt, Op::Abs,   Op::Sign, Op::Exp,  Op::Log,  Op::Sin,
                                             Op::Cos,  Op::Tan,  Op::Asin,  Op::Acos, Op::Atan, Op::Atan2, Op::Sinh,
                                             Op::Cosh, Op::Tanh, Op::Min,   Op::Max,  Op::Pow,  Op::Cheb, Op::PowInt};
constexpr std::array<Op, 5> polynomial_ops = {Op::Add, Op::Sub, Op::Mul, Op::Neg, Op::PowInt};

}  // namespace

RandomTree random_tree(std::mt19937& rng, const RandomExpressionOptions& options, int depth) {
  if (depth >= options.max_depth || pick(rng, 5) == 0) return leaf(rng);
  const bool function = options.functions && pick(rng, 3) == 0;
  const Op op = function ? function_ops[pick(rng, function_ops.size())] : polynomial_ops[pick(rng, polynomial_ops.size())];
  RandomTree tree{op, 0, 0, {}};
  if (op == Op::PowInt) tree.n = options.functions ? pick(rng, 7) - 2 : pick(rng, 4);
  if (op == Op::Cheb) tree.n = pick(rng, 9);
  for (int i = 0; i < std::max(1, ir::arity(op)); ++i) tree.operands.push_back(random_tree(rng, options, depth + 1));
  return tree;
}

ir::NodeId to_graph(const RandomTree& tree, ir::Graph& g) {
  switch (tree.op) {
    case Op::Const: return g.constant(tree.value);
    case Op::Var: return g.var(static_cast<ir::Var>(tree.n));
    case Op::PowInt: return g.pow_int(to_graph(tree.operands[0], g), tree.n);
    case Op::Cheb: return g.chebyshev(tree.n, to_graph(tree.operands[0], g));
    default: break;
  }
  const ir::NodeId a = to_graph(tree.operands[0], g);
  return ir::arity(tree.op) == 2 ? g.apply(tree.op, a, to_graph(tree.operands[1], g)) : g.apply(tree.op, a);
}

double evaluate_tree(const RandomTree& tree, const std::array<double, 3>& p) {
  if (tree.op == Op::Const) return tree.value;
  if (tree.op == Op::Var) return p[tree.n];
  const double a = evaluate_tree(tree.operands[0], p);
  const double b = tree.operands.size() > 1 ? evaluate_tree(tree.operands[1], p) : 0.0;
  if ((std::isnan(a) || std::isnan(b)) && tree.op != Op::Pow) return NAN;
  return ir::apply(tree.op, a, b, tree.n);
}

bool overflows_tree(const RandomTree& tree, const std::array<double, 3>& p) {
  if (std::isinf(evaluate_tree(tree, p))) return true;
  for (const RandomTree& operand : tree.operands)
    if (overflows_tree(operand, p)) return true;
  return false;
}

double magnitude_tree(const RandomTree& tree, const std::array<double, 3>& p) {
  if (tree.op == Op::Const) return std::fabs(tree.value);
  if (tree.op == Op::Var) return std::fabs(p[tree.n]);
  const double a = magnitude_tree(tree.operands[0], p);
  const double b = tree.operands.size() > 1 ? magnitude_tree(tree.operands[1], p) : 0.0;
  switch (tree.op) {
    case Op::Add:
    case Op::Sub: return a + b;
    case Op::Mul: return a * b;
    case Op::Neg: return a;
    case Op::PowInt: return std::pow(a, tree.n);
    default: return INFINITY;
  }
}

}  // namespace isocloud::testing
