#include "system.h"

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
  pid_t pid = 0;
  if (posix_spawnp(&pid, args[0], nullptr, nullptr, args.data(), environ) != 0)
    throw std::runtime_error("cannot run '" + argv[0] + "' (a C compiler is needed to " + purpose + ")");
  set_running_child(pid);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  clear_running_child(pid);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("'" + argv[0] + "' failed to " + purpose);
}

void link_objects(const std::vector<std::string>& objects, const std::filesystem::path& library) {
  std::vector<std::unique_ptr<TemporaryFile>> files;
  std::vector<std::string> argv = {"cc", "-shared", "-o", library.string()};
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
