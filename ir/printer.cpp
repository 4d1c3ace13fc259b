#include "isocloud/ir/printer.h"

#include <charconv>
#include <cmath>
#include <unordered_map>
#include <vector>

#include "isocloud/ir/tape.h"

namespace isocloud::ir {

namespace {

// Binding strength of printed text: a piece is parenthesised where its
// context needs more than it has.
enum Precedence : int { Sum = 1, Product = 2, Negation = 3, Power = 4, Atom = 5 };

struct Piece {
  std::string text;
  int precedence;
  // The product's first factor would not stay negated. "-a*b" reads back as
  // (-a)*b, which is built as -(a*b) again, except where a is a difference
  // (-(p - q) is built as q - p) or zero (-0 is 0): then a negated product
  // keeps its parentheses.
  bool first_factor_absorbs_minus = false;
};

constexpr int let_threshold = 6;  // smallest printed size (in nodes) worth a definition

std::string wrap(Piece piece, bool parenthesise) {
  return parenthesise ? "(" + piece.text + ")" : std::move(piece.text);
}

std::string left_of(Piece p, int level) {
  const bool weak = p.precedence < level;
  return wrap(std::move(p), weak);
}

// Right operands of - and / must bind tighter than their operator, and a
// leading minus is parenthesised there for clarity.
std::string right_of(Piece p, int level) {
  const bool weak = p.precedence <= level || p.precedence == Negation;
  return wrap(std::move(p), weak);
}

Piece print_node(const Node& node, Piece a, Piece b) {
  const std::string_view name = op_info(node.op).name;
  switch (node.op) {
    case Op::Const:
      return {format_number(node.value), node.value < 0 || std::signbit(node.value) ? Negation : Atom,
              node.value == 0};
    case Op::Var: return {std::string(1, "xyz"[node.n]), Atom};
    case Op::Add:
    case Op::Sub:
      return {left_of(std::move(a), Sum) + " " + std::string(name) + " " + right_of(std::move(b), Sum), Sum,
              node.op == Op::Sub};
    case Op::Mul:
    case Op::Div: {
      const bool absorbs = a.first_factor_absorbs_minus;
      return {left_of(std::move(a), Product) + std::string(name) + right_of(std::move(b), Product), Product,
              absorbs};
    }
    case Op::Neg:
      if (a.first_factor_absorbs_minus) return {"-(" + a.text + ")", Negation};
      return {"-" + right_of(std::move(a), Sum), Negation};
    case Op::PowInt: {
      const std::string exponent = node.n < 0 ? "(" + std::to_string(node.n) + ")" : std::to_string(node.n);
      return {left_of(std::move(a), Atom) + "^" + exponent, Power};
    }
    case Op::Pow:  // ^ is right-associative, so a power needs no parentheses as an exponent
      return {left_of(std::move(a), Atom) + "^" + left_of(std::move(b), Power), Power};
    case Op::Cheb: return {"T(" + std::to_string(node.n) + ", " + a.text + ")", Atom};
    default: break;
  }
  std::string call = std::string(name) + "(" + a.text;
  if (arity(node.op) == 2) call += ", " + b.text;
  return {call + ")", Atom};
}

}  // namespace

std::string format_number(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string to_formula(const Graph& graph, NodeId root, std::string_view separator) {
  const std::vector<NodeId> order = reachable(graph, std::span<const NodeId>(&root, 1));
  std::unordered_map<NodeId, std::size_t> index;
  for (std::size_t i = 0; i < order.size(); ++i) index.emplace(order[i], i);

  std::vector<int> uses(order.size(), 0);
  for (NodeId id : order) {
    const Node& node = graph.node(id);
    if (arity(node.op) >= 1) ++uses[index.at(node.a)];
    if (arity(node.op) >= 2) ++uses[index.at(node.b)];
  }

  // Built bottom-up in topological order (no recursion, so deep expressions
  // print too). A child used once hands its text over to its only parent.
  std::vector<Piece> pieces(order.size());
  std::vector<int> size(order.size(), 1);
  std::string definitions;
  int lets = 0;
  const auto operand = [&](NodeId child, int& parent_size) {
    const std::size_t i = index.at(child);
    parent_size += size[i];
    return uses[i] == 1 ? std::move(pieces[i]) : pieces[i];
  };
  for (std::size_t i = 0; i < order.size(); ++i) {
    const Node& node = graph.node(order[i]);
    Piece a, b;
    if (arity(node.op) >= 1) a = operand(node.a, size[i]);
    if (arity(node.op) >= 2) b = operand(node.b, size[i]);
    pieces[i] = print_node(node, std::move(a), std::move(b));
    if (uses[i] >= 2 && size[i] >= let_threshold) {
      const std::string name = "t" + std::to_string(++lets);
      definitions += "let " + name + " = " + pieces[i].text + ";";
      definitions += separator;
      pieces[i] = {name, Atom, pieces[i].first_factor_absorbs_minus};
      size[i] = 1;
    }
  }
  return definitions + pieces[index.at(root)].text;
}

}  // namespace isocloud::ir
