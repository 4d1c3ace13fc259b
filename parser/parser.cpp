#include "isocloud/parser/parser.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "isocloud/ir/curvature.h"
#include "isocloud/ir/printer.h"
#include "isocloud/ir/tape.h"
#include "isocloud/parser/functions.h"
#include "isocloud/parser/lexer.h"
#include "isocloud/parser/library.h"
#include "isocloud/parser/suggest.h"

namespace isocloud::parser {

namespace {

using ir::NodeId;

struct Operand {
  NodeId node;
  Span span;
};

std::string in_quotes(std::string_view s) { return "'" + std::string(s) + "'"; }

// A name made only of x, y and z ("xy", "xyz"), which was probably meant as a product.
std::optional<std::string> as_product_of_variables(std::string_view name) {
  if (name.size() < 2 || name.find_first_not_of("xyz") != std::string_view::npos) return std::nullopt;
  std::string product(1, name[0]);
  for (std::size_t i = 1; i < name.size(); ++i) product += std::string("*") + name[i];
  return product;
}

class Parser {
 public:
  Parser(ir::Graph& graph, const SourcePtr& source, const Environment& environment, std::size_t begin,
         std::size_t end)
      : graph_(graph), source_(source), environment_(environment), tokens_(tokenize(source, begin, end)) {}

  Operand program() {
    while (at_identifier("let")) definition();
    Operand result = expression();
    if (peek().kind == TokenKind::Equals) {
      advance();
      const Operand rhs = expression();
      if (peek().kind == TokenKind::Equals) fail(peek().span, "only one '=' is allowed in a formula");
      result = {graph_.sub(result.node, rhs.node), join(result.span, rhs.span)};
    }
    if (peek().kind == TokenKind::Semicolon) advance();
    if (peek().kind != TokenKind::End) trailing_input();
    return result;
  }

 private:
  const Token& peek(std::size_t ahead = 0) const { return tokens_[std::min(pos_ + ahead, tokens_.size() - 1)]; }
  const Token& advance() { return tokens_[pos_ < tokens_.size() - 1 ? pos_++ : pos_]; }
  std::string_view text(const Token& t) const { return spelling(*source_, t); }
  bool at_identifier(std::string_view name) const {
    return peek().kind == TokenKind::Identifier && text(peek()) == name;
  }
  [[noreturn]] void fail(Span span, const std::string& message) const { throw FormulaError(source_, span, message); }

  std::string describe(const Token& t) const {
    return t.kind == TokenKind::End ? "the end of the formula" : in_quotes(text(t));
  }

  void definition() {
    advance();  // let
    const Token name = advance();
    if (name.kind != TokenKind::Identifier) fail(name.span, "expected a name after 'let', found " + describe(name));
    const std::string id(text(name));
    if (is_reserved_name(id)) fail(name.span, in_quotes(id) + " is a built-in name and cannot be redefined");
    if (lets_.contains(id) || environment_.parameters.contains(id))
      fail(name.span, in_quotes(id) + " is already defined");
    if (peek().kind != TokenKind::Equals)
      fail(peek().span, "expected '=' after 'let " + id + "', found " + describe(peek()));
    advance();
    const Operand value = expression();
    if (peek().kind != TokenKind::Semicolon)
      fail(peek().span, "expected ';' to end the definition of " + in_quotes(id) + ", found " + describe(peek()));
    advance();
    lets_.emplace(id, value.node);
  }

  Operand expression() {
    Operand left = term();
    while (peek().kind == TokenKind::Plus || peek().kind == TokenKind::Minus) {
      const bool plus = advance().kind == TokenKind::Plus;
      const Operand right = term();
      left = {plus ? graph_.add(left.node, right.node) : graph_.sub(left.node, right.node), join(left.span, right.span)};
    }
    return left;
  }

  // Products and quotients; a factor written right after another without an
  // operator ("4x^2 y", "2(x+1)") multiplies it. A number cannot follow
  // that way: "x 2" is more likely a missing operator than a product.
  Operand term() {
    Operand left = unary();
    for (;;) {
      const TokenKind kind = peek().kind;
      bool divide = false;
      if (kind == TokenKind::Star || kind == TokenKind::Slash) {
        divide = advance().kind == TokenKind::Slash;
      } else if (kind == TokenKind::Number) {
        fail(peek().span, "missing operator before the number " + in_quotes(text(peek())));
      } else if (!((kind == TokenKind::Identifier && !at_identifier("let")) || kind == TokenKind::LeftParen)) {
        return left;
      }
      const Operand right = unary();
      left = {divide ? graph_.div(left.node, right.node) : graph_.mul(left.node, right.node), join(left.span, right.span)};
    }
  }

  // Signs bind less tightly than ^, so -x^2 is -(x^2); the exponent may carry a sign (x^-2).
  Operand unary() {
    if (++depth_ > max_nesting) fail(peek().span, "formula nested too deeply (more than " +
                                                     std::to_string(max_nesting) + " levels)");
    Operand result;
    if (peek().kind == TokenKind::Minus || peek().kind == TokenKind::Plus) {
      const Token sign = advance();
      const Operand operand = unary();
      result = {sign.kind == TokenKind::Minus ? graph_.neg(operand.node) : operand.node, join(sign.span, operand.span)};
    } else {
      result = power();
    }
    --depth_;
    return result;
  }

  Operand power() {
    const Operand base = primary();
    if (peek().kind != TokenKind::Caret) return base;
    advance();
    const Operand exponent = unary();
    return {graph_.pow(base.node, exponent.node), join(base.span, exponent.span)};
  }

  Operand primary() {
    const Token& t = peek();
    switch (t.kind) {
      case TokenKind::Number: advance(); return {graph_.constant(t.number), t.span};
      case TokenKind::Identifier: return identifier();
      case TokenKind::SurfaceName: return surface_reference();
      case TokenKind::LeftParen: return group();
      default: missing_operand();
    }
  }

  Operand group() {
    const Token open = advance();
    const Operand inner = expression();
    expect_close(open, "");
    return {inner.node, {open.span.begin, tokens_[pos_ - 1].span.end}};
  }

  // @name: the named surface's formula, parsed into the same graph.
  Operand surface_reference() {
    const Token t = advance();
    if (environment_.constant_only) fail(t.span, "a parameter value must be a constant; it cannot name a surface");
    if (environment_.library == nullptr) fail(t.span, "surfaces cannot be named here");
    const Surface surface = named_surface(*environment_.library, source_, t.span);
    const auto& enclosing = environment_.enclosing;
    if (std::find(enclosing.begin(), enclosing.end(), surface.name) != enclosing.end())
      fail(t.span, "surface " + in_quotes(surface.name) + " names itself");
    return {build_inside(surface, graph_, environment_), t.span};
  }

  void expect_close(const Token& open, const std::string& context) {
    const Token& t = peek();
    if (t.kind == TokenKind::RightParen) {
      advance();
      return;
    }
    if (t.kind == TokenKind::End) fail(open.span, "unbalanced parenthesis: this '(' is never closed");
    const Position p = position_of(*source_, open.span.begin);
    fail(t.span, "expected " + context + "')' to close the '(' at " + std::to_string(p.line) + ":" +
                     std::to_string(p.column) + ", found " + describe(t));
  }

  Operand identifier() {
    const Token name = advance();
    const std::string_view id = text(name);
    const bool call = peek().kind == TokenKind::LeftParen;
    if (const Function* f = find_function(id)) {
      if (!call) fail(name.span, in_quotes(id) + " is a function: write " + std::string(id) + "(...)");
      return function_call(*f, name);
    }
    if (const std::optional<NodeId> value = named_value(name)) return {*value, name.span};
    if (call) {
      std::string message = "unknown function " + in_quotes(id);
      if (const auto near = nearest_name(id, function_names())) message += "; did you mean " + in_quotes(*near) + "?";
      fail(name.span, message);
    }
    unknown_identifier(name);
  }

  std::optional<NodeId> named_value(const Token& name) {
    const std::string_view id = text(name);
    if (id == "x" || id == "y" || id == "z") {
      if (environment_.constant_only) fail(name.span, "a parameter value must be a constant; it cannot use " + in_quotes(id));
      return graph_.var(static_cast<ir::Var>(id[0] - 'x'));
    }
    if (id == "pi") return graph_.constant(std::numbers::pi);
    if (id == "e") return graph_.constant(std::numbers::e);
    if (const auto it = lets_.find(id); it != lets_.end()) return it->second;
    if (const auto it = environment_.parameters.find(id); it != environment_.parameters.end()) {
      if (!it->second) fail(name.span, "parameter " + in_quotes(id) + " has no value; give it one with -D " +
                                           std::string(id) + "=VALUE");
      return graph_.constant(*it->second);
    }
    if (id == "let") fail(name.span, "'let' starts a definition; definitions come before the formula");
    return std::nullopt;
  }

  [[noreturn]] void unknown_identifier(const Token& name) {
    const std::string id(text(name));
    std::string message = "unknown identifier " + in_quotes(id);
    std::vector<std::string> candidates = {"x", "y", "z", "pi", "e"};
    for (const auto& [let, node] : lets_) candidates.push_back(let);
    for (const auto& [parameter, value] : environment_.parameters) candidates.push_back(parameter);
    if (const auto product = as_product_of_variables(id)) {
      message += "; did you mean " + in_quotes(*product) + "?";
    } else if (const auto near = nearest_name(id, candidates)) {
      message += "; did you mean " + in_quotes(*near) + "?";
    } else if (!environment_.constant_only) {
      message += " (a parameter needs a value: -D " + id + "=VALUE)";
    }
    fail(name.span, message);
  }

  static std::vector<std::string> function_names() {
    std::vector<std::string> names;
    for (const Function& f : functions()) names.emplace_back(f.name);
    return names;
  }

  Operand function_call(const Function& f, const Token& name) {
    const Token open = advance();
    std::vector<Operand> args;
    if (peek().kind != TokenKind::RightParen) {
      args.push_back(expression());
      while (peek().kind == TokenKind::Comma) {
        advance();
        args.push_back(expression());
      }
    }
    expect_close(open, "',' or ");
    const Span call{name.span.begin, tokens_[pos_ - 1].span.end};
    const bool variadic = f.kind == FunctionKind::Variadic;
    const int count = static_cast<int>(args.size());
    if (variadic ? count < f.arguments : count != f.arguments) {
      const std::string takes = (variadic ? "at least " : "") + std::to_string(f.arguments) +
                                (f.arguments == 1 ? " argument" : " arguments");
      fail(call, "wrong number of arguments: " + in_quotes(f.name) + " takes " + takes + ", got " + std::to_string(count));
    }
    // Each curvature level takes second derivatives of the one inside it, so
    // the graph grows exponentially with their nesting; differentiation stops
    // at the limit rather than after it.
    try {
      const NodeId result = build_call(f, args);
      if (graph_.size() <= max_graph_nodes) return {result, call};
    } catch (const ir::GraphTooLarge&) {
    }
    fail(call, "the formula grows beyond " + std::to_string(max_graph_nodes) + " DAG nodes here (curvature functions nested too deeply)");
  }

  NodeId build_call(const Function& f, const std::vector<Operand>& args) {
    switch (f.kind) {
      case FunctionKind::Operation:
        return graph_.apply(f.op, args[0].node, args.size() > 1 ? args[1].node : 0);
      case FunctionKind::Variadic: {
        NodeId result = args[0].node;
        for (std::size_t i = 1; i < args.size(); ++i) result = graph_.apply(f.op, result, args[i].node);
        return result;
      }
      case FunctionKind::Chebyshev: return graph_.chebyshev(chebyshev_order(args[0]), args[1].node);
      case FunctionKind::Curvature: {
        // A level multiplies the expression some 5 to 15 times (Boy's: 70, 342, 2297, 27073
        // nodes); one that would pass the limit is refused before it is built, not after seconds.
        if (ir::reachable(graph_, std::span(&args[0].node, 1)).size() * curvature_growth > max_graph_nodes)
          throw ir::GraphTooLarge();
        if (!differentiator_) {
          differentiator_.emplace(graph_);
          differentiator_->set_node_limit(max_graph_nodes);
        }
        return ir::curvature(*differentiator_, args[0].node, f.name == "gauss" ? ir::Curvature::Gauss : ir::Curvature::Mean);
      }
    }
    return args[0].node;
  }

  int chebyshev_order(const Operand& order) const {
    if (!graph_.is_const(order.node)) fail(order.span, "the order of T(n, x) must be a constant");
    const double n = graph_.node(order.node).value;
    if (n != std::trunc(n) || n < 0)
      fail(order.span, "the order of T(n, x) must be a non-negative integer, got " + ir::format_number(n));
    if (n > max_chebyshev_order)
      fail(order.span, "the order of T(n, x) is at most " + std::to_string(max_chebyshev_order) + ", got " + ir::format_number(n));
    return static_cast<int>(n);
  }

  [[noreturn]] void missing_operand() const {
    const Token& t = peek();
    if (t.kind == TokenKind::RightParen && !inside_parentheses())
      fail(t.span, "unbalanced parenthesis: this ')' has no matching '('");
    if (t.kind == TokenKind::End) {
      const std::string after = pos_ > 0 ? " after " + describe(tokens_[pos_ - 1]) : "";
      fail(t.span, "missing operand" + after + " at the end of the formula");
    }
    fail(t.span, "missing operand before " + describe(t));
  }

  bool inside_parentheses() const {
    int open = 0;
    for (std::size_t i = 0; i < pos_; ++i) {
      if (tokens_[i].kind == TokenKind::LeftParen) ++open;
      if (tokens_[i].kind == TokenKind::RightParen) --open;
    }
    return open > 0;
  }

  [[noreturn]] void trailing_input() const {
    const Token& t = peek();
    if (t.kind == TokenKind::RightParen) fail(t.span, "unbalanced parenthesis: this ')' has no matching '('");
    fail(t.span, "unexpected " + describe(t) + " after the end of the formula");
  }

  ir::Graph& graph_;
  const SourcePtr& source_;
  const Environment& environment_;
  std::vector<Token> tokens_;
  std::size_t pos_ = 0;
  int depth_ = 0;
  std::map<std::string, NodeId, std::less<>> lets_;
  std::optional<ir::Differentiator> differentiator_;
};

}  // namespace

NodeId parse_formula(ir::Graph& graph, const SourcePtr& source, const Environment& environment, std::size_t begin,
                     std::size_t end) {
  return Parser(graph, source, environment, begin, end).program().node;
}

NodeId parse_formula(ir::Graph& graph, const SourcePtr& source, const Environment& environment) {
  return parse_formula(graph, source, environment, 0, source->text.size());
}

double parse_constant(const SourcePtr& source, std::size_t begin, std::size_t end, const Environment& environment) {
  Environment constants = environment;
  constants.constant_only = true;
  ir::Graph scratch;
  const NodeId value = parse_formula(scratch, source, constants, begin, end);
  if (!scratch.is_const(value)) {
    std::size_t first = begin;
    while (first < end && std::isspace(static_cast<unsigned char>(source->text[first]))) ++first;
    throw FormulaError(source, {first, end}, "the value is not a finite number");
  }
  return scratch.node(value).value;
}

bool is_reserved_name(std::string_view name) {
  return name == "x" || name == "y" || name == "z" || name == "pi" || name == "e" || name == "let" ||
         find_function(name) != nullptr;
}

bool is_identifier(std::string_view name) {
  if (name.empty() || !(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_')) return false;
  for (char c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  return true;
}

}  // namespace isocloud::parser
