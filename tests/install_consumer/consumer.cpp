// Parses a formula with the installed library and prints its gradient's
// first component at a point: what a tool reusing isocloud's IR would do.
#include <iostream>

#include "isocloud/ir/derivative.h"
#include "isocloud/ir/interpreter.h"
#include "isocloud/ir/printer.h"
#include "isocloud/parser/parser.h"

int main() {
  using namespace isocloud;
  ir::Graph g;
  const ir::NodeId f = parser::parse_formula(g, parser::make_source("consumer", "x^3 y + z"));
  const ir::NodeId dfdx = ir::derivative(g, f, ir::Var::X);
  std::cout << ir::to_formula(g, dfdx) << " = " << ir::evaluate(g, dfdx, 2, 5, 0) << "\n";
}
