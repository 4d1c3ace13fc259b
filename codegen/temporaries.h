// Temporary files that no exit path leaves behind: each is removed by its
// destructor, and, while any is alive, by the handler of SIGINT, SIGTERM and
// SIGHUP (issue 15, item 8), which also kills the child program being run.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <string_view>

namespace isocloud::codegen {

// A new empty file in `folder`, named ".<stem>.<unique>.tmp<extension>",
// created with O_EXCL and mode 0666 less the umask, and open for writing.
class TemporaryFile {
 public:
  // Throws std::runtime_error with the system's reason.
  TemporaryFile(const std::filesystem::path& folder, std::string_view stem, std::string_view extension);
  ~TemporaryFile();  // closes and removes the file, unless released
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;

  const std::filesystem::path& path() const { return path_; }
  int descriptor() const { return fd_; }
  // Closes the descriptor; throws std::runtime_error with the system's reason
  // when the bytes written could not be stored.
  void close();
  // The file is no longer temporary (it was renamed): it stays.
  void release();

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  int slot_ = -1;
};

// While alive, the signal handler above is installed for each of SIGINT,
// SIGTERM and SIGHUP whose action is the default (a program's own handling,
// or ignoring, is kept), and SIGXFSZ and SIGPIPE are ignored, so that a write
// past the file size limit or to a pipe without a reader fails (EFBIG, EPIPE)
// instead of killing the process. Nests, across threads.
class SignalGuard {
 public:
  SignalGuard();
  ~SignalGuard();
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;
};

// A child that the handler kills (SIGKILL) and waits for before removing
// the temporaries, so that it cannot write one after (up to eight at once,
// from any threads). Cleared once it has ended.
void set_running_child(pid_t child);
void clear_running_child(pid_t child);

// Writes all of `bytes` to `fd`. Returns 0 or the errno of the failure.
int write_all(int fd, std::string_view bytes);

}  // namespace isocloud::codegen
