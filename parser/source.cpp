#include "isocloud/parser/source.h"

#include <algorithm>

namespace isocloud::parser {

namespace {

bool is_continuation_byte(char c) { return (static_cast<unsigned char>(c) & 0xC0U) == 0x80U; }

std::size_t line_start(const std::string& text, std::size_t offset) {
  const std::size_t newline = offset == 0 ? std::string::npos : text.rfind('\n', offset - 1);
  return newline == std::string::npos ? 0 : newline + 1;
}

// The source line around `offset`, and under it a caret line (tabs kept so
// that the caret lines up) marking [offset, end) on that line.
std::string excerpt(const std::string& text, std::size_t offset, std::size_t end) {
  const std::size_t begin = line_start(text, offset);
  std::size_t stop = text.find('\n', offset);
  if (stop == std::string::npos) stop = text.size();
  std::string marks;
  for (std::size_t i = begin; i < offset; ++i) {
    if (!is_continuation_byte(text[i])) marks += text[i] == '\t' ? '\t' : ' ';
  }
  marks += '^';
  for (std::size_t i = offset + 1; i < std::min(end, stop); ++i) {
    if (!is_continuation_byte(text[i])) marks += '~';
  }
  return "  " + text.substr(begin, stop - begin) + "\n  " + marks;
}

std::string report(const SourceText& source, Span span, const std::string& message) {
  const Position p = position_of(source, span.begin);
  return source.origin + ":" + std::to_string(p.line) + ":" + std::to_string(p.column) + ": error: " +
         message + "\n" + excerpt(source.text, std::min(span.begin, source.text.size()), span.end);
}

}  // namespace

SourcePtr make_source(std::string origin, std::string text) {
  return std::make_shared<const SourceText>(SourceText{std::move(origin), std::move(text)});
}

Position position_of(const SourceText& source, std::size_t offset) {
  offset = std::min(offset, source.text.size());
  const std::size_t begin = line_start(source.text, offset);
  const int line = 1 + static_cast<int>(std::count(source.text.begin(), source.text.begin() +
                                                   static_cast<std::ptrdiff_t>(begin), '\n'));
  int column = 1;
  for (std::size_t i = begin; i < offset; ++i) column += is_continuation_byte(source.text[i]) ? 0 : 1;
  return {line, column};
}

FormulaError::FormulaError(const SourcePtr& source, Span span, const std::string& message)
    : std::runtime_error(report(*source, span, message)),
      message_(message),
      position_(position_of(*source, span.begin)),
      span_(span) {}

}  // namespace isocloud::parser
