// Lines for the REPL: from the terminal with line editing and history
// (libedit), or plainly from a pipe, so that scripts and tests can drive it.
#pragma once

#include <optional>
#include <string>

namespace isocloud::cli {

class LineReader {
 public:
  LineReader();
  // The next line, or nothing at the end of the input (Ctrl-D).
  std::optional<std::string> read(const std::string& prompt);
  bool interactive() const { return interactive_; }

 private:
  bool interactive_;
};

}  // namespace isocloud::cli
