// Random expressions for property tests, with a fixed seed per test. A
// RandomTree is kept as generated, unsimplified, so that it can serve as the
// reference for what the simplifying Graph builds from it.
#pragma once

#include <array>
#include <memory>
#include <random>
#include <vector>

#include "isocloud/ir/graph.h"

namespace isocloud::testing {

struct RandomExpressionOptions {
  int max_depth = 5;
  bool functions = true;  // transcendental and non-polynomial operations, and division
};

struct RandomTree {
  ir::Op op;
  int n = 0;         // Var index, PowInt exponent, Cheb order
  double value = 0;  // Const
  std::vector<RandomTree> operands;
};

RandomTree random_tree(std::mt19937& rng, const RandomExpressionOptions& options = {}, int depth = 0);

// The tree built through the Graph's simplifying constructors.
ir::NodeId to_graph(const RandomTree& tree, ir::Graph& graph);

// Direct evaluation of the unsimplified tree, NaN wherever a part of it is:
// an expression is defined where all its parts are, so log(-1)^0 is NaN,
// although pow_int(NaN, 0) is 1. Only a real power a^b keeps C's meaning
// (NaN^0 and 1^NaN are 1), which the interpreter and every back end give it.
double evaluate_tree(const RandomTree& tree, const std::array<double, 3>& p);

// Whether some part of the tree is infinite at p (a pole or an overflow, where
// 0*t gives NaN although t is defined). Quadratic in the depth: for small trees.
bool overflows_tree(const RandomTree& tree, const std::array<double, 3>& p);

// The same evaluation with every value replaced by its absolute value and
// subtraction by addition (polynomial trees only): a bound on the size of
// every intermediate result, hence on the rounding error of any ordering.
double magnitude_tree(const RandomTree& tree, const std::array<double, 3>& p);

inline ir::NodeId random_expression(ir::Graph& graph, std::mt19937& rng, const RandomExpressionOptions& options = {}) {
  return to_graph(random_tree(rng, options), graph);
}

}  // namespace isocloud::testing
