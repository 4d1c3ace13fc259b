// codegen::OutputFile, the one writer of every output file (issue 15, items 1,
// 8 and 9): what happens to devices, FIFOs, links, modes and temporaries.
#include <doctest/doctest.h>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "isocloud/codegen/output_file.h"
#include "support/program.h"

using isocloud::codegen::OutputError;
using isocloud::codegen::OutputFile;
using isocloud::codegen::write_output;
using isocloud::testing::read_file;
using isocloud::testing::TempFolder;
namespace fs = std::filesystem;

namespace {

// The names in `folder`, one per line, sorted: a temporary left behind shows.
std::string listing(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  std::string text;
  for (const std::string& name : names) text += name + "\n";
  return text;
}

struct stat status_of(const fs::path& path) {
  struct stat s {};
  REQUIRE(lstat(path.c_str(), &s) == 0);
  return s;
}

}  // namespace

TEST_CASE("an output replaces a regular file whole and leaves no temporary, and a new file gets the umask's mode") {
  TempFolder dir("output-regular");
  const mode_t old_mask = umask(022);
  write_output(dir.path / "new.txt", "one");
  umask(old_mask);
  CHECK(read_file(dir.path / "new.txt") == "one");
  CHECK((status_of(dir.path / "new.txt").st_mode & 07777) == 0644);
  write_output(dir.path / "new.txt", "two");
  CHECK(read_file(dir.path / "new.txt") == "two");
  CHECK(listing(dir.path) == "new.txt\n");
}

TEST_CASE("an output keeps the mode of the file it replaces: 0600, and 0444 (its owner may replace it)") {
  TempFolder dir("output-modes");
  for (const mode_t mode : {mode_t{0600}, mode_t{0444}, mode_t{0751}}) {
    const fs::path path = dir.path / "kept";
    fs::remove(path);
    write_output(path, "old");
    REQUIRE(chmod(path.c_str(), mode) == 0);
    write_output(path, "new");
    CHECK(read_file(path) == "new");
    CHECK((status_of(path).st_mode & 07777) == mode);
  }
}

TEST_CASE("an output through a symbolic link replaces the link's final target, and the link stays") {
  TempFolder dir("output-links");
  fs::create_directories(dir.path / "real");
  write_output(dir.path / "real" / "data", "old");
  fs::create_symlink("real/data", dir.path / "link");
  fs::create_symlink("link", dir.path / "link2");  // a chain, relative
  write_output(dir.path / "link2", "new");
  CHECK(fs::is_symlink(dir.path / "link"));
  CHECK(fs::is_symlink(dir.path / "link2"));
  CHECK(read_file(dir.path / "real" / "data") == "new");
  CHECK(listing(dir.path / "real") == "data\n");
  fs::create_symlink("real/absent", dir.path / "dangling");  // a link to a new file creates it
  write_output(dir.path / "dangling", "made");
  CHECK(fs::is_symlink(dir.path / "dangling"));
  CHECK(read_file(dir.path / "real" / "absent") == "made");
}

TEST_CASE("an output to a character device is written through and the device stays a device") {
  TempFolder dir("output-device");
  const fs::path device = dir.path / "devnull";
  if (mknod(device.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0) {
    MESSAGE("mknod is not permitted here: the device case is not tested");
    return;
  }
  write_output(device, "gone");
  CHECK(S_ISCHR(status_of(device).st_mode));
  CHECK(status_of(device).st_rdev == makedev(1, 3));
  CHECK(listing(dir.path) == "devnull\n");
}

TEST_CASE("an output to a FIFO is written through to its reader, and a staged writer's bytes are copied through") {
  TempFolder dir("output-fifo");
  const fs::path fifo = dir.path / "pipe";
  REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
  for (const bool staged : {false, true}) {
    std::string received;
    std::thread reader([&] { received = read_file(fifo); });
    {
      OutputFile out(fifo);
      if (staged) {
        const fs::path staging = out.staging_path();
        CHECK(staging.parent_path() == fs::absolute(fs::temp_directory_path()));
        write_output(staging, "staged bytes");
      } else {
        out.write("direct bytes");
      }
      out.commit();
    }
    reader.join();
    CHECK(received == (staged ? "staged bytes" : "direct bytes"));
    CHECK(S_ISFIFO(status_of(fifo).st_mode));
  }
  CHECK(listing(dir.path) == "pipe\n");
}

TEST_CASE("an output refuses a folder, and an unfinished one leaves nothing behind") {
  TempFolder dir("output-refusals");
  fs::create_directories(dir.path / "folder");
  CHECK_THROWS_WITH_AS(OutputFile(dir.path / "folder"), doctest::Contains("it is a folder"), OutputError);
  {
    OutputFile out(dir.path / "never.txt");
    out.write("half");
  }
  CHECK(listing(dir.path) == "folder\n");
  CHECK_THROWS_WITH_AS(write_output(dir.path / "absent" / "x", "x"), doctest::Contains("cannot write '"), OutputError);
}

TEST_CASE("a full device (/dev/full) gives our own error with the system's reason") {
  // One of the test's own where mknod is permitted (root), so that a regression
  // would replace only it; else /dev/full, which others than root cannot replace.
  TempFolder dir("output-full");
  fs::path full = dir.path / "full";
  if (mknod(full.c_str(), S_IFCHR | 0666, makedev(1, 7)) != 0) full = "/dev/full";
  OutputFile out(full);
  CHECK_THROWS_WITH_AS(out.write(std::string(100000, 'x')),
                       ("cannot write '" + full.string() + "': No space left on device").c_str(), OutputError);
  CHECK(S_ISCHR(status_of(full).st_mode));
}

TEST_CASE("a write past the file size limit fails with EFBIG (not SIGXFSZ) and removes the temporary") {
  TempFolder dir("output-fsize");
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    const rlimit limit{4096, RLIM_INFINITY};
    setrlimit(RLIMIT_FSIZE, &limit);
    try {
      write_output(dir.path / "big", std::string(100000, 'x'));
    } catch (const OutputError& e) {
      _exit(std::string(e.what()).find("File too large") != std::string::npos ? 7 : 8);
    }
    _exit(9);
  }
  int status = 0;
  waitpid(child, &status, 0);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 7);
  CHECK(listing(dir.path).empty());
}

TEST_CASE("SIGTERM during a write removes the temporary, and the process dies of the signal") {
  TempFolder dir("output-sigterm");
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    std::signal(SIGTERM, SIG_DFL);  // doctest's crash handler is not the program's
    OutputFile out(dir.path / "endless");
    const std::string block(1 << 16, 'x');
    for (int i = 0; i < 100000; ++i) out.write(block);  // until the signal, 6.5 GB at most
    _exit(0);
  }
  // Not a fixed delay: the signal goes once the temporary is there.
  while (listing(dir.path).empty()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  kill(child, SIGTERM);
  int status = 0;
  waitpid(child, &status, 0);
  CHECK(WIFSIGNALED(status));
  CHECK(WTERMSIG(status) == SIGTERM);
  CHECK(listing(dir.path).empty());
}
