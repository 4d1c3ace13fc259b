// Every surface of the library: it parses, it is the equation of the paper's
// surface list (an independent transcription, expanded where the file
// factors it), and its derivatives match finite differences.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "isocloud/ir/curvature.h"
#include "isocloud/ir/interpreter.h"
#include "isocloud/ir/tape.h"
#include "isocloud/parser/parser.h"
#include "support/finite_difference.h"
#include "support/library.h"

using namespace isocloud;

namespace {

// The equations as the paper's surface list writes them, with default parameters.
const std::pair<const char*, const char*> reference_equations[] = {
    {"boy",
     "64*(1-z)^3*z^3 - 48*(1-z)^2*z^2*(3*x^2+3*y^2+2*z^2) + 12*(1-z)*z*(27*(x^2+y^2)^2 - 24*z^2*(x^2+y^2) + "
     "36*sqrt(2)*y*z*(y^2-3*x^2) + 4*z^4) + (9*x^2+9*y^2-2*z^2)*(-81*(x^2+y^2)^2 - 72*z^2*(x^2+y^2) + "
     "108*sqrt(2)*x*z*(x^2-3*y^2) + 4*z^4)"},
    {"steiner", "x^2*y^2 + y^2*z^2 + z^2*x^2 - x*y*z"},
    {"klein", "(x^2+y^2+z^2+2*y-1)*((x^2+y^2+z^2-2*y-1)^2 - 8*z^2) + 16*x*z*(x^2+y^2+z^2-2*y-1)"},
    {"bohemian-star",
     "y^4*x^4 + 2*y^6*x^2 + 2*y^4*x^2*z^2 + y^8 + 2*y^6*z^2 + y^4*z^4 - 4*y^4*x^2 - 4*y^4*z^2 - "
     "16*x^2*z^2*y^2 + 16*x^2*z^2"},
    {"mitre", "4*x^2*(x^2+y^2+z^2) - y^2*(1 - y^2 - z^2)"},
    {"spiky", "(x^2-y^2)^2 + (y^2-z^2)^2 + (z^2-x^2)^2 - 1"},
    {"chmutov9",
     "4*x^9 - 36*x^8 - 144*x^7*y^2 + 108*x^7 + 504*x^6*y^2 - 84*x^6 + 504*x^5*y^4 - 108*x^5*y^2 - 144*x^5 - "
     "900*x^4*y^2 + 216*x^4 - 336*x^3*y^6 - 540*x^3*y^4 + 288*x^3*y^2 + 36*x^3 - 504*x^2*y^6 + 180*x^2*y^4 + "
     "432*x^2*y^2 - 108*x^2 + 36*x*y^8 - 324*x*y^6 + 432*x*y^4 - 108*x*y^2 + 36*y^8 - 156*y^6 + 216*y^4 - "
     "108*y^2 + 256*z^9 - 576*z^7 + 432*z^5 - 120*z^3 + 9*z + 17"},
    {"chmutov9-cheb",
     "let t9x = 256*x^9 - 576*x^7 + 432*x^5 - 120*x^3 + 9*x; let t9y = 256*y^9 - 576*y^7 + 432*y^5 - 120*y^3 + "
     "9*y; let t9z = 256*z^9 - 576*z^7 + 432*z^5 - 120*z^3 + 9*z; t9x + t9y + t9z + 1"},
    {"chmutov8",
     "128*x^8 - 256*x^6 + 160*x^4 - 32*x^2 + 1 + 128*y^8 - 256*y^6 + 160*y^4 - 32*y^2 + 1 + 128*z^8 - 256*z^6 + "
     "160*z^4 - 32*z^2 + 1"},
    {"chmutov14",
     "8192*x^14 - 28672*x^12 + 39424*x^10 - 26880*x^8 + 9408*x^6 - 1568*x^4 + 98*x^2 - 1 + 8192*y^14 - "
     "28672*y^12 + 39424*y^10 - 26880*y^8 + 9408*y^6 - 1568*y^4 + 98*y^2 - 1 + 8192*z^14 - 28672*z^12 + "
     "39424*z^10 - 26880*z^8 + 9408*z^6 - 1568*z^4 + 98*z^2 - 1"},
    {"bohemian-dome", "x^4+y^4+z^4+2*x^2*y^2+2*y^2*z^2-2*x^2*z^2-4*y^2"},
    {"supertoroid", "(abs(((abs(x)/4)^(2/3) + (abs(y)/4)^(2/3))^(3/2) - 2))^(2/3) + (abs(z)/4)^(2/3) - 1"},
    {"barth",
     "let phi = (1+sqrt(5))/2; 4*(phi^2*x^2-y^2)*(phi^2*y^2-z^2)*(phi^2*z^2-x^2) - (1+2*phi)*(x^2+y^2+z^2-1)^2"},
    {"cyclide", "(x^2+y^2+z^2+0.75)^2 - 4*(2*x-1.5)^2 - 12*y^2"},
};

std::array<double, 3> random_point(std::mt19937& rng, const parser::Box& box) {
  std::array<double, 3> p{};
  for (int i = 0; i < 3; ++i) p[i] = std::uniform_real_distribution<double>(box.lo[i], box.hi[i])(rng);
  return p;
}

double box_size(const parser::Box& box) {
  return std::max({box.hi[0] - box.lo[0], box.hi[1] - box.lo[1], box.hi[2] - box.lo[2]});
}

}  // namespace

TEST_CASE("every library surface is the equation of the paper's surface list") {
  std::mt19937 rng(61);
  for (const auto& [name, equation] : reference_equations) {
    CAPTURE(name);
    ir::Graph g;
    const testing::LoadedSurface s = testing::load_surface(g, name);
    const ir::NodeId reference = parser::parse_formula(g, parser::make_source("reference", equation));
    ir::Interpreter ours(ir::Tape(g, std::vector<ir::NodeId>{s.root}));
    ir::Interpreter theirs(ir::Tape(g, std::vector<ir::NodeId>{reference}));
    for (int i = 0; i < 200; ++i) {
      const auto p = random_point(rng, s.surface.box);
      const double expected = theirs(p[0], p[1], p[2]);
      CHECK(ours(p[0], p[1], p[2]) == doctest::Approx(expected).epsilon(1e-9).scale(1.0));
    }
  }
}

TEST_CASE("every library surface has sign changes in its box") {
  for (const std::string& name : testing::source_library().names()) {
    CAPTURE(name);
    ir::Graph g;
    const testing::LoadedSurface s = testing::load_surface(g, name);
    ir::Interpreter f(ir::Tape(g, std::vector<ir::NodeId>{s.root}));
    std::mt19937 rng(62);
    int negative = 0, positive = 0;
    for (int i = 0; i < 4000; ++i) {
      const auto p = random_point(rng, s.surface.box);
      const double v = f(p[0], p[1], p[2]);
      negative += v < 0;
      positive += v > 0;
    }
    CHECK(negative > 0);
    CHECK(positive > 0);
  }
}

namespace {

// Checks the symbolic partial derivatives `row` of `field` at p against
// finite differences, relative to the size of the gradient they form.
// Returns how many components could be compared (none where |row| is tiny,
// or where the differences do not converge, as at a kink of abs()).
int compare_with_differences(const ir::Graph& g, ir::NodeId field, const std::array<ir::NodeId, 3>& row,
                             const std::array<double, 3>& p, double h) {
  std::array<double, 3> symbolic{};
  for (int i = 0; i < 3; ++i) symbolic[i] = ir::evaluate(g, row[i], p[0], p[1], p[2]);
  const double norm = std::hypot(symbolic[0], symbolic[1], symbolic[2]);
  if (!(norm > 1e-6)) return 0;
  auto interpreter = std::make_shared<ir::Interpreter>(ir::Tape(g, std::vector<ir::NodeId>{field}));
  const testing::ScalarField f = [interpreter](double x, double y, double z) { return (*interpreter)(x, y, z); };
  int compared = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const auto expected = testing::central_difference(f, p, axis, h);
    if (!expected) continue;
    if (std::fabs(symbolic[axis] - *expected) > 1e-6 * norm)
      FAIL_CHECK("d/d" << "xyz"[axis] << ": " << symbolic[axis] << " vs finite difference " << *expected);
    ++compared;
  }
  return compared;
}

}  // namespace

TEST_CASE("gradients and Hessians of every library surface match finite differences") {
  for (const std::string& name : testing::source_library().names()) {
    CAPTURE(name);
    ir::Graph g;
    const testing::LoadedSurface s = testing::load_surface(g, name);
    ir::Differentiator d(g);
    const ir::Gradient grad = d.gradient(s.root);
    const ir::Hessian hessian = d.hessian(s.root);
    const double h = 1e-4 * box_size(s.surface.box);
    std::mt19937 rng(63);
    int gradient_checks = 0, hessian_checks = 0;
    for (int i = 0; i < 60; ++i) {
      const auto p = random_point(rng, s.surface.box);
      gradient_checks += compare_with_differences(g, s.root, grad, p, h);
      for (int row = 0; row < 3; ++row) hessian_checks += compare_with_differences(g, grad[row], hessian[row], p, h);
    }
    CHECK(gradient_checks > 150);
    CHECK(hessian_checks > 400);
  }
}

TEST_CASE("the DAG of T14 with gradient, Hessian and Gaussian curvature stays small") {
  ir::Graph g;
  const testing::LoadedSurface s = testing::load_surface(g, "chmutov14");
  ir::Differentiator d(g);
  const ir::NodeId k = ir::gaussian_curvature(d, s.root);
  const ir::Gradient grad = d.gradient(s.root);
  const ir::Hessian h = d.hessian(s.root);
  std::vector<ir::NodeId> roots = {s.root, k, grad[0], grad[1], grad[2]};
  for (const auto& row : h) roots.insert(roots.end(), row.begin(), row.end());
  const std::size_t nodes = ir::reachable(g, roots).size();
  MESSAGE("chmutov14 with gradient, Hessian and Gaussian curvature: " << nodes << " DAG nodes");
  CHECK(nodes < 400);
}
