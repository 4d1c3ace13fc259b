// Running the isocloud program in tests: the command, a scratch folder and
// the files it writes.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/run_command.h"

namespace isocloud::testing {

inline CommandResult run_isocloud(const std::string& arguments) {
  return run_command(shell_quote(ISOCLOUD_PROGRAM) + " " + arguments);
}

// The REPL, its standard input the lines of `script`.
inline CommandResult run_repl(const std::string& script) {
  return run_command("printf '%s' " + shell_quote(script) + " | " + shell_quote(ISOCLOUD_PROGRAM) + " repl");
}

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh folder, removed with what is in it.
struct TempFolder {
  std::filesystem::path path;
  explicit TempFolder(const std::string& name)
      : path(std::filesystem::temp_directory_path() / ("isocloud-" + name + "-" + std::to_string(getpid()))) {
    std::filesystem::create_directories(path);
  }
  ~TempFolder() { std::filesystem::remove_all(path); }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  // The quoted path of a file in the folder, for a command line.
  std::string operator/(const std::string& name) const { return shell_quote((path / name).string()); }
};

}  // namespace isocloud::testing
