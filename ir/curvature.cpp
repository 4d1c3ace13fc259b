#include "isocloud/ir/curvature.h"

namespace isocloud::ir {

namespace {

// Products and quotients of derivatives go through term_product and
// term_quotient, so that structural zeros of the gradient and Hessian drop
// their terms instead of building 0*g (kept by Graph::mul where g is partial).

NodeId squared_norm(Graph& g, const Gradient& grad) {
  return g.add(g.add(g.pow_int(grad[0], 2), g.pow_int(grad[1], 2)), g.pow_int(grad[2], 2));
}

// u . M . u for a symmetric 3x3 matrix of nodes: the diagonal terms plus
// twice those above the diagonal
NodeId quadratic_form(Graph& g, const Gradient& u, const Hessian& m) {
  NodeId diagonal = g.constant(0.0);
  NodeId off_diagonal = g.constant(0.0);
  for (int i = 0; i < 3; ++i) {
    diagonal = g.add(diagonal, term_product(g, g.pow_int(u[i], 2), m[i][i]));
    for (int j = i + 1; j < 3; ++j)
      off_diagonal = g.add(off_diagonal, term_product(g, term_product(g, u[i], u[j]), m[i][j]));
  }
  return g.add(diagonal, g.mul(g.constant(2.0), off_diagonal));
}

Hessian adjugate(Graph& g, const Hessian& h) {
  Hessian adj{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      // cofactor of entry (j, i); h is symmetric, so this is also (i, j)
      const int r0 = (j + 1) % 3, r1 = (j + 2) % 3, c0 = (i + 1) % 3, c1 = (i + 2) % 3;
      adj[i][j] = g.sub(term_product(g, h[r0][c0], h[r1][c1]), term_product(g, h[r0][c1], h[r1][c0]));
    }
  }
  return adj;
}

}  // namespace

NodeId gaussian_curvature(Differentiator& d, NodeId f) {
  Graph& g = d.graph();
  const Gradient grad = d.gradient(f);
  const NodeId numerator = quadratic_form(g, grad, adjugate(g, d.hessian(f)));
  return term_quotient(g, numerator, g.pow_int(squared_norm(g, grad), 2));
}

NodeId mean_curvature(Differentiator& d, NodeId f) {
  Graph& g = d.graph();
  const Gradient grad = d.gradient(f);
  const Hessian h = d.hessian(f);
  const NodeId norm2 = squared_norm(g, grad);
  const NodeId trace = g.add(g.add(h[0][0], h[1][1]), h[2][2]);
  const NodeId numerator = g.sub(term_product(g, norm2, trace), quadratic_form(g, grad, h));
  const NodeId norm3 = term_product(g, norm2, g.apply(Op::Sqrt, norm2));
  return term_quotient(g, numerator, g.mul(g.constant(2.0), norm3));
}

NodeId curvature(Differentiator& d, NodeId f, Curvature kind) {
  return kind == Curvature::Gauss ? gaussian_curvature(d, f) : mean_curvature(d, f);
}

NodeId curvature_surface(Differentiator& d, NodeId f, Curvature kind, double k) {
  Graph& g = d.graph();
  return g.sub(curvature(d, f, kind), g.constant(k));
}

}  // namespace isocloud::ir
