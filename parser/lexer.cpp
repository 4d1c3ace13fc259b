#include "isocloud/parser/lexer.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string>

namespace isocloud::parser {

namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_identifier_start(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool is_identifier_char(char c) { return is_identifier_start(c) || is_digit(c); }

class Lexer {
 public:
  Lexer(const SourcePtr& source, std::size_t begin, std::size_t end)
      : source_(source), text_(source->text), pos_(begin), end_(end) {}

  std::vector<Token> run() {
    std::vector<Token> tokens;
    while (skip_space_and_comments()) tokens.push_back(next());
    tokens.push_back(Token{TokenKind::End, {end_, end_}});
    return tokens;
  }

 private:
  char peek(std::size_t ahead = 0) const { return pos_ + ahead < end_ ? text_[pos_ + ahead] : '\0'; }

  bool skip_space_and_comments() {
    while (pos_ < end_) {
      const char c = text_[pos_];
      if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
        ++pos_;
      } else if (c == '#' || (c == '/' && peek(1) == '/')) {
        while (pos_ < end_ && text_[pos_] != '\n') ++pos_;
      } else {
        return true;
      }
    }
    return false;
  }

  Token next() {
    const std::size_t start = pos_;
    const char c = text_[pos_];
    if (is_digit(c) || (c == '.' && is_digit(peek(1)))) return number();
    if (is_identifier_start(c)) {
      while (pos_ < end_ && is_identifier_char(text_[pos_])) ++pos_;
      return Token{TokenKind::Identifier, {start, pos_}};
    }
    if (c == '@') return surface_name();
    TokenKind kind;
    switch (c) {
      case '+': kind = TokenKind::Plus; break;
      case '-': kind = TokenKind::Minus; break;
      case '*': kind = TokenKind::Star; break;
      case '/': kind = TokenKind::Slash; break;
      case '^': kind = TokenKind::Caret; break;
      case '(': kind = TokenKind::LeftParen; break;
      case ')': kind = TokenKind::RightParen; break;
      case ',': kind = TokenKind::Comma; break;
      case ';': kind = TokenKind::Semicolon; break;
      case '=': kind = TokenKind::Equals; break;
      default: unexpected_character(start);
    }
    ++pos_;
    return Token{kind, {start, pos_}};
  }

  // digits [. digits] [e [+-] digits]; the exponent is taken only when digits
  // follow, so that `2e` reads as 2 times the constant e.
  Token number() {
    const std::size_t start = pos_;
    while (is_digit(peek())) ++pos_;
    if (peek() == '.') {
      ++pos_;
      while (is_digit(peek())) ++pos_;
    }
    if (peek() == 'e' || peek() == 'E') {
      const std::size_t sign = (peek(1) == '+' || peek(1) == '-') ? 1 : 0;
      if (is_digit(peek(1 + sign))) {
        pos_ += 1 + sign;
        while (is_digit(peek())) ++pos_;
      }
    }
    const std::string digits = text_.substr(start, pos_ - start);
    double value = 0;
    const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    // from_chars reports subnormal results as out of range; strtod returns them
    if (ec == std::errc::result_out_of_range) value = std::strtod(digits.c_str(), nullptr);
    if (!std::isfinite(value)) throw FormulaError(source_, {start, pos_}, "number out of range");
    return Token{TokenKind::Number, {start, pos_}, value};
  }

  // @ then a library name (letters, digits and '_', words joined by '-' as in
  // bohemian-star) or a quoted path.
  Token surface_name() {
    const std::size_t start = pos_++;
    const bool quoted = peek() == '"';
    if (quoted) {
      const std::size_t close = text_.find('"', pos_ + 1);
      if (close == std::string::npos || close >= end_)
        throw FormulaError(source_, {start, end_}, "unterminated path after '@'");
      pos_ = close + 1;
    } else {
      // '-' joins words ("bohemian-star") but is a minus before anything else ("@torus-0.1")
      while (pos_ < end_ && (is_identifier_char(text_[pos_]) || (text_[pos_] == '-' && is_identifier_start(peek(1))))) ++pos_;
    }
    if (pos_ == start + (quoted ? 3 : 1))
      throw FormulaError(source_, {start, pos_}, "expected a surface name or a quoted .surf path after '@'");
    return Token{TokenKind::SurfaceName, {start, pos_}};
  }

  [[noreturn]] void unexpected_character(std::size_t at) {
    std::size_t stop = at + 1;
    while (stop < end_ && (static_cast<unsigned char>(text_[stop]) & 0xC0U) == 0x80U) ++stop;
    const std::string shown = text_.substr(at, stop - at);
    const bool printable = static_cast<unsigned char>(shown[0]) >= 0x20 && shown[0] != 0x7f;
    throw FormulaError(source_, {at, stop},
                       printable ? "unexpected character '" + shown + "'" : "unexpected control character");
  }

  const SourcePtr& source_;
  const std::string& text_;
  std::size_t pos_;
  std::size_t end_;
};

}  // namespace

std::vector<Token> tokenize(const SourcePtr& source, std::size_t begin, std::size_t end) {
  return Lexer(source, begin, end).run();
}

std::string_view spelling(const SourceText& source, const Token& token) {
  return std::string_view(source.text).substr(token.span.begin, token.span.end - token.span.begin);
}

}  // namespace isocloud::parser
