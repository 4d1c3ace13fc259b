// Every kind of malformed formula is answered with a positioned, plain message.
#include <doctest/doctest.h>

#include <random>
#include <string>

#include "isocloud/parser/parser.h"

using namespace isocloud;

namespace {

struct Expected {
  const char* formula;
  int line;
  int column;
  const char* message;  // a part of the message
};

parser::FormulaError error_of(const std::string& text, const parser::Environment& env = {}) {
  ir::Graph g;
  try {
    parser::parse_formula(g, parser::make_source("formula", text), env);
  } catch (const parser::FormulaError& e) {
    return e;
  }
  FAIL("no error for: " << text);
  throw;
}

}  // namespace

TEST_CASE("each error names what and where") {
  const Expected cases[] = {
      {"x^2 + foo", 1, 7, "unknown identifier 'foo'"},
      {"sqr(x)", 1, 1, "unknown function 'sqr'; did you mean 'sqrt'?"},
      {"x + pii", 1, 5, "did you mean 'pi'?"},
      {"x + yy", 1, 5, "did you mean 'y*y'?"},
      {"xyz", 1, 1, "did you mean 'x*y*z'?"},
      {"(x + 1", 1, 1, "unbalanced parenthesis: this '(' is never closed"},
      {"x + 1)", 1, 6, "unbalanced parenthesis: this ')' has no matching '('"},
      {"(x + 1 y", 1, 1, "never closed"},
      {"(x, y)", 1, 3, "expected ')' to close the '(' at 1:1"},
      {"x +", 1, 4, "missing operand after '+'"},
      {"x * * y", 1, 5, "missing operand before '*'"},
      {"", 1, 1, "missing operand"},
      {"sin()", 1, 1, "'sin' takes 1 argument, got 0"},
      {"atan2(y)", 1, 1, "'atan2' takes 2 arguments, got 1"},
      {"min(x)", 1, 1, "'min' takes at least 2 arguments, got 1"},
      {"x 2", 1, 3, "missing operator before the number '2'"},
      {"x + 1 = y = z", 1, 11, "only one '='"},
      {"x + 1;  y", 1, 9, "unexpected 'y' after the end of the formula"},
      {"T(2.5, x)", 1, 3, "non-negative integer, got 2.5"},
      {"T(-1, x)", 1, 3, "non-negative integer, got -1"},
      {"T(y, x)", 1, 3, "must be a constant"},
      {"T(100000, x)", 1, 3, "at most 1024"},
      {"sqrt + 1", 1, 1, "'sqrt' is a function"},
      {"let x = 2; x", 1, 5, "built-in name"},
      {"let a = 2; let a = 3; a", 1, 16, "already defined"},
      {"let a = 2, a", 1, 10, "expected ';' to end the definition of 'a', found ','"},
      {"x $ y", 1, 3, "unexpected character '$'"},
      {"1e999", 1, 1, "number out of range"},
      {"x +\n  (y * 2", 2, 3, "never closed"},
      {"x^2 +\n\tbar", 2, 2, "unknown identifier 'bar'"},
      {"x + \xc3\xa9", 1, 5, "unexpected character '\xc3\xa9'"},
      {"x + @", 1, 5, "expected a surface name or a quoted .surf path after '@'"},
      {"1 + @torus", 1, 5, "surfaces cannot be named here"},
      {"@\"a.surf", 1, 1, "unterminated path after '@'"},
  };
  for (const Expected& c : cases) {
    const std::string formula = c.formula;
    CAPTURE(formula);
    const parser::FormulaError e = error_of(c.formula);
    CHECK(e.position().line == c.line);
    CHECK(e.position().column == c.column);
    CHECK(e.message().find(c.message) != std::string::npos);
  }
}

TEST_CASE("a parameter without a value is an error where it is used") {
  const parser::FormulaError e = error_of("x^2 - r", parser::Environment{{{"r", std::nullopt}}});
  CHECK(e.position().column == 7);
  CHECK(e.message() == "parameter 'r' has no value; give it one with -D r=VALUE");
}

TEST_CASE("the report shows the line with a caret under the offending place") {
  const parser::FormulaError e = error_of("x^2 +\n  y^2 + foo(z)");
  CHECK(std::string(e.what()) ==
        "formula:2:9: error: unknown function 'foo'\n"
        "    y^2 + foo(z)\n"
        "          ^~~");
}

TEST_CASE("nesting too deep is refused rather than overflowing the stack") {
  CHECK(error_of(std::string(100000, '(') + "x").message().find("nested too deeply") != std::string::npos);
  CHECK(error_of(std::string(100000, '-') + "x").message().find("nested too deeply") != std::string::npos);
  std::string tower = "x";
  for (int i = 0; i < 5000; ++i) tower += "^x";
  CHECK(error_of(tower).message().find("nested too deeply") != std::string::npos);
}

TEST_CASE("property: random text either parses or fails with a position inside it") {
  std::mt19937 rng(51);
  const std::string alphabet = "xyz019.e+-*/^(),;= \nlet Tsqrtminpa#\t";
  int rejected = 0;
  for (int i = 0; i < 20000; ++i) {
    std::string text;
    const int length = std::uniform_int_distribution<int>(0, 24)(rng);
    for (int k = 0; k < length; ++k) text += alphabet[std::uniform_int_distribution<std::size_t>(0, alphabet.size() - 1)(rng)];
    ir::Graph g;
    try {
      parser::parse_formula(g, parser::make_source("formula", text));
    } catch (const parser::FormulaError& e) {
      ++rejected;
      CHECK(e.span().begin <= text.size());
      CHECK(e.position().line >= 1);
      CHECK(e.position().column >= 1);
      CHECK(!e.message().empty());
    }
  }
  CHECK(rejected > 1000);
}
