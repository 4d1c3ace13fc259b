// Running the isocloud program in tests: the command, a scratch folder and
// the files it writes.
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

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

// Environment variables set for a scope, and given back their values (or
// their absence) after it.
class ScopedEnvironment {
 public:
  explicit ScopedEnvironment(std::vector<std::pair<std::string, std::string>> values) {
    for (auto& [name, value] : values) {
      const char* before = std::getenv(name.c_str());
      saved_.push_back({name, before != nullptr ? std::optional<std::string>(before) : std::nullopt});
      setenv(name.c_str(), value.c_str(), 1);
    }
  }
  ~ScopedEnvironment() {
    for (const auto& [name, before] : saved_) {
      if (before) {
        setenv(name.c_str(), before->c_str(), 1);
      } else {
        unsetenv(name.c_str());
      }
    }
  }
  ScopedEnvironment(const ScopedEnvironment&) = delete;
  ScopedEnvironment& operator=(const ScopedEnvironment&) = delete;

 private:
  std::vector<std::pair<std::string, std::optional<std::string>>> saved_;
};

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
