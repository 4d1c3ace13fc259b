// Runs a shell command and captures what it printed, for tests of programs.
#pragma once

#include <string>

namespace isocloud::testing {

struct CommandResult {
  int status;  // the exit status, or -1 when it did not exit normally
  std::string out;
  std::string err;
};

CommandResult run_command(const std::string& command);

// A word quoted for the shell.
std::string shell_quote(const std::string& word);

}  // namespace isocloud::testing
