// Splits formula text into tokens. `4x` is the number 4 followed by the
// identifier x, so that juxtaposed factors can be read as products.
#pragma once

#include <string_view>
#include <vector>

#include "isocloud/parser/source.h"

namespace isocloud::parser {

enum class TokenKind {
  Number, Identifier,
  SurfaceName,  // @name or @"path.surf": a surface named inside a formula
  Plus, Minus, Star, Slash, Caret,
  LeftParen, RightParen, Comma, Semicolon, Equals,
  End,
};

struct Token {
  TokenKind kind;
  Span span;
  double number = 0;  // for Number
};

// Tokens of source->text[begin, end), ending with an End token at `end`.
// Comments run from '#' or "//" to the end of the line. Throws FormulaError
// on a character that cannot start a token or a number out of range.
std::vector<Token> tokenize(const SourcePtr& source, std::size_t begin, std::size_t end);

std::string_view spelling(const SourceText& source, const Token& token);

}  // namespace isocloud::parser
