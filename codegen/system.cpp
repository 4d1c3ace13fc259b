#include "system.h"

#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "temporaries.h"

extern char** environ;

namespace isocloud::codegen {

void run_program(const std::vector<std::string>& argv, const std::string& purpose) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  // The fatal signals wait while the child starts and is recorded: a handler
  // that ran in between could not kill it (temporaries.h), and the child
  // would write its output after the handler removed the temporaries. The
  // child gets this thread's mask as it was.
  sigset_t fatal, previous;
  sigemptyset(&fatal);
  for (const int s : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&fatal, s);
  pthread_sigmask(SIG_BLOCK, &fatal, &previous);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setsigmask(&attributes, &previous);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGMASK);
  pid_t pid = 0;
  const bool started = posix_spawnp(&pid, args[0], nullptr, &attributes, args.data(), environ) == 0;
  posix_spawnattr_destroy(&attributes);
  if (started) set_running_child(pid);
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  if (!started) throw std::runtime_error("cannot run '" + argv[0] + "', which is needed to " + purpose);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  clear_running_child(pid);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("'" + argv[0] + "' failed to " + purpose);
}

void link_objects(const std::vector<std::string>& objects, const std::filesystem::path& library) {
  std::vector<std::unique_ptr<TemporaryFile>> files;
  // ld itself rather than the cc driver, which costs twice as long (0.046 s
  // against 0.022 s a link) to add start files that kernels do not need.
  std::vector<std::string> argv = {"ld", "-shared", "-o", library.string()};
  for (const std::string& object : objects) {
    files.push_back(std::make_unique<TemporaryFile>(std::filesystem::temp_directory_path(),
                                                    "isocloud-" + library.stem().string(), ".o"));
    if (const int error = write_all(files.back()->descriptor(), object); error != 0)
      throw std::runtime_error(std::strerror(error));
    files.back()->close();
    argv.push_back(files.back()->path().string());
  }
  argv.push_back("-lm");
  run_program(argv, "link a shared library");
}

}  // namespace isocloud::codegen
