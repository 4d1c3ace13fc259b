// The isocloud program, run as a user runs it.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "support/run_command.h"

using isocloud::testing::CommandResult;
using isocloud::testing::shell_quote;

namespace {

CommandResult run(const std::string& arguments) {
  return isocloud::testing::run_command(shell_quote(ISOCLOUD_PROGRAM) + " " + arguments);
}

double first_number(const std::string& text) { return std::strtod(text.c_str(), nullptr); }

}  // namespace

TEST_CASE("eval prints the value at a point, for a formula and for a surface name") {
  const CommandResult formula = run("eval 'x^2 y^2 + y^2 z^2 + z^2 x^2 - x y z' --at 0.3,0.2,0.1");
  CHECK(formula.status == 0);
  CHECK(formula.out == "-0.0011\n");
  CHECK(formula.err.empty());
  CHECK(run("eval steiner --at 0.3,0.2,0.1").out == "-0.0011\n");
}

TEST_CASE("eval --grad adds the gradient, -D sets parameters, coordinates may be expressions") {
  const CommandResult r = run("eval 'x^2 + a y' -D a=3 --at 1,2,0 --grad");
  CHECK(r.status == 0);
  CHECK(r.out == "7\n2, 3, 0\n");
  CHECK(first_number(run("eval sphere -D r=2 --at=-2,0,0").out) == 0);
  CHECK(first_number(run("eval 'sin(x)' --at pi/2,0,0").out) == 1);
}

TEST_CASE("a formula may start with a minus sign, and so may coordinates") {
  CHECK(run("eval '-x^2 + 1' --at 2,0,0").out == "-3\n");
  CHECK(run("eval '-(x + 1)' --at -2,0,0").out == "1\n");
  CHECK(run("eval --at 1,0,0 -- '-x'").out == "-1\n");
}

TEST_CASE("eval is undefined where a part of the formula is, even one multiplied by zero (issue 15, item 4)") {
  for (const char* formula : {"0*log(x)", "0/log(x)", "log(x)^0", "T(0, sqrt(x))"}) {
    const CommandResult r = run(std::string("eval '") + formula + "' --at -1,0,0");
    CAPTURE(formula);
    CHECK(r.out != "0\n");
    CHECK(std::isnan(first_number(r.out)));
  }
  CHECK(first_number(run("eval '0*log(x)' --at 2,0,0").out) == 0);
  CHECK(first_number(run("eval 'log(x)^0' --at 2,0,0").out) == 1);
}

TEST_CASE("diff prints formulas that eval takes back") {
  const CommandResult grad = run("diff 'x^3 y' --wrt grad");
  CHECK(grad.status == 0);
  std::istringstream lines(grad.out);
  std::string line;
  std::vector<std::string> parts;
  while (std::getline(lines, line)) parts.push_back(line);
  REQUIRE(parts.size() == 3);
  CHECK(parts[0] == "3*x^2*y  # df/dx");
  CHECK(first_number(run("eval " + shell_quote(parts[1]) + " --at 2,5,0").out) == 8);
  CHECK(run("diff steiner --wrt hessian").out.find("# d2f/dzdz") != std::string::npos);
  const CommandResult gauss = run("diff 'x^2 + y^2 + z^2 - 4' --wrt gauss");
  CHECK(first_number(run("eval " + shell_quote(gauss.out) + " --at 0,0,2").out) == doctest::Approx(0.25));
  const CommandResult nodes = run("diff chmutov14 --wrt gauss --nodes");
  CHECK(nodes.status == 0);
  CHECK(nodes.out.find("DAG nodes") != std::string::npos);
}

TEST_CASE("print shows the simplified formula and its node count") {
  const CommandResult r = run("print 'x*1 + 0 + x^1*y^0'");
  CHECK(r.status == 0);
  CHECK(r.out == "x + x\n# 2 DAG nodes\n");
}

TEST_CASE("list shows every surface of the library") {
  const CommandResult r = run("list");
  CHECK(r.status == 0);
  for (const char* name : {"boy", "steiner", "klein", "bohemian-star", "mitre", "spiky", "chmutov9", "chmutov8",
                           "chmutov14", "bohemian-dome", "supertoroid", "barth", "cyclide"})
    CHECK(r.out.find(name) != std::string::npos);
}

TEST_CASE("bad input: a positioned message on stderr, nothing on stdout, non-zero status") {
  const char* cases[] = {
      "eval 'x^2 + foo' --at 1,2,3",      "eval '(x' --at 1,2,3",          "eval 'x^2 + a' --at 1,2,3",
      "eval stiener --at 1,2,3",          "eval sphere -D q=1 --at 1,2,3", "eval x --at 1,2",
      "eval x --at 1,2,zz",               "diff x --wrt w",                "eval x",
      "eval 'T(2.5, x)' --at 0,0,0",      "eval nothere.surf --at 0,0,0",  "frobnicate",
      "eval sphere -D r= --at 0,0,0",
  };
  for (const char* c : cases) {
    const std::string command = c;
    CAPTURE(command);
    const CommandResult r = run(c);
    CHECK(r.status != 0);
    CHECK(r.out.empty());
    CHECK(!r.err.empty());
  }
  const CommandResult r = run("eval 'x^2 + foo' --at 1,2,3");
  CHECK(r.err == "formula:1:7: error: unknown identifier 'foo' (a parameter needs a value: -D foo=VALUE)\n"
                 "  x^2 + foo\n"
                 "        ^~~\n");
}

TEST_CASE("--help on every subcommand and --version") {
  for (const char* sub : {"", "eval ", "diff ", "print ", "list ", "compile ", "points ", "view "}) {
    CAPTURE(sub);
    const CommandResult r = run(std::string(sub) + "--help");
    CHECK(r.status == 0);
    CHECK(r.out.find("Usage") != std::string::npos);
  }
  CHECK(run("--version").out.starts_with("isocloud "));
}

TEST_CASE("option errors exit with status 1, as every other error does") {
  for (const char* bad : {"--nosuch", "points steiner --depth 99 -o /tmp/never.ply", "render", "view --port 70000",
                          "eval x --at 1,2"}) {
    CAPTURE(bad);
    const CommandResult r = run(bad);
    CHECK(r.status == 1);
    CHECK(!r.err.empty());
  }
}
