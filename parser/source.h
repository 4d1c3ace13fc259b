// Source text of formulas and surface files, and the positioned errors that
// point into it.
#pragma once

#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>

namespace isocloud::parser {

// Text with the name it came from: a file path, "formula" for a formula given
// on the command line, "-D name" for a parameter value.
struct SourceText {
  std::string origin;
  std::string text;
};

using SourcePtr = std::shared_ptr<const SourceText>;

SourcePtr make_source(std::string origin, std::string text);

// A range of bytes in a SourceText.
struct Span {
  std::size_t begin = 0;
  std::size_t end = 0;
};

inline Span join(Span a, Span b) { return {a.begin, b.end}; }

struct Position {
  int line;    // 1-based
  int column;  // 1-based, in characters (UTF-8 code points)
};

Position position_of(const SourceText& source, std::size_t offset);

// An error in user input at a place in its source text. what() is the full
// report, compiler style:
//
//   formula:1:7: error: unknown identifier 'foo'
//     x^2 + foo
//           ^~~
class FormulaError : public std::runtime_error {
 public:
  FormulaError(const SourcePtr& source, Span span, const std::string& message);

  const std::string& message() const { return message_; }
  Position position() const { return position_; }
  Span span() const { return span_; }

 private:
  std::string message_;
  Position position_;
  Span span_;
};

}  // namespace isocloud::parser
