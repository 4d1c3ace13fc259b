#include "support/view_server.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <stdexcept>
#include <vector>

extern char** environ;

namespace isocloud::testing {

ViewServerProcess::ViewServerProcess(const std::string& arguments) {
  int out[2];
  if (pipe(out) != 0) throw std::runtime_error("pipe failed");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, out[0]);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  const std::string command = std::string("exec '") + ISOCLOUD_PROGRAM + "' view " + arguments + " --port 0";
  const char* argv[] = {"/bin/sh", "-c", command.c_str(), nullptr};
  const int failed = posix_spawn(&pid_, "/bin/sh", &actions, nullptr, const_cast<char* const*>(argv), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(out[1]);
  if (failed != 0) throw std::runtime_error("cannot start isocloud view");
  FILE* printed = fdopen(out[0], "r");
  char line[512] = {};
  const bool read = std::fgets(line, sizeof line, printed) != nullptr;
  std::fclose(printed);
  const std::string text = read ? line : "";
  const std::string prefix = "isocloud: serving ";
  if (!text.starts_with(prefix)) throw std::runtime_error("isocloud view printed '" + text + "', not its URL");
  url_ = text.substr(prefix.size());
  while (!url_.empty() && (url_.back() == '\n' || url_.back() == '\r')) url_.pop_back();
  port_ = std::stoi(url_.substr(url_.rfind(':') + 1));
}

ViewServerProcess::~ViewServerProcess() {
  if (pid_ > 0) interrupt();
}

httplib::Client ViewServerProcess::client() const {
  httplib::Client c("127.0.0.1", port_);
  c.set_read_timeout(120, 0);
  c.set_write_timeout(120, 0);
  return c;
}

int ViewServerProcess::interrupt() {
  kill(pid_, SIGINT);
  int status = 0;
  waitpid(pid_, &status, 0);
  pid_ = -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace isocloud::testing
