// Output paths of the commands (issue 15, items 1, 8 and 9): "-" for standard
// output, devices written through, full disks and signals during the write.
#include <doctest/doctest.h>

#include <signal.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include "support/program.h"

using isocloud::testing::read_file;
using isocloud::testing::run_isocloud;
using isocloud::testing::shell_quote;
using isocloud::testing::TempFolder;
namespace fs = std::filesystem;

namespace {

// The entries of `folder` (and of the folders in it), counted.
std::size_t entries(const fs::path& folder) {
  std::size_t n = 0;
  for (auto it = fs::recursive_directory_iterator(folder); it != fs::recursive_directory_iterator(); ++it) ++n;
  return n;
}

// Runs isocloud with `arguments` (and TMPDIR=tmp) as a child, sends it SIGTERM
// once `folder` holds more than `before` entries (the temporary is there: no
// fixed delay), and returns how it ended.
int terminated_while_writing(const std::string& arguments, const fs::path& folder, std::size_t before,
                             const fs::path& tmp) {
  const std::string command = "exec " + shell_quote(ISOCLOUD_PROGRAM) + " " + arguments + " 2>/dev/null";
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    setenv("TMPDIR", tmp.c_str(), 1);
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  while (entries(folder) <= before && waitpid(child, &status, WNOHANG) == 0)
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  kill(child, SIGTERM);
  waitpid(child, &status, 0);
  return status;
}

// A full device (as /dev/full, c 1 7) of the test's own where mknod is
// permitted (as root), so that a writer that replaced devices would replace
// only this one; else /dev/full itself, which a user other than root cannot replace.
std::string full_device(const TempFolder& dir) {
  const fs::path own = dir.path / "full";
  return mknod(own.c_str(), S_IFCHR | 0666, makedev(1, 7)) == 0 ? own.string() : "/dev/full";
}

}  // namespace

TEST_CASE("-o - writes the PLY, the image and emitted C to standard output, the summary to stderr") {
  const auto ply = run_isocloud("points sphere --depth 4 -o -");
  REQUIRE(ply.status == 0);
  CHECK(ply.out.starts_with("ply\nformat binary_little_endian 1.0\n"));
  const auto png = run_isocloud("render sphere --depth 5 --size 32 -o -");
  REQUIRE(png.status == 0);
  CHECK(png.out.starts_with("\x89PNG\r\n\x1a\n"));
  CHECK(png.err.find("points, engine") != std::string::npos);
  const auto c = run_isocloud("compile 'x^2+y^2+z^2-1' --name sphere --emit c -o -");
  REQUIRE(c.status == 0);
  CHECK(c.out.find(" sphere(") != std::string::npos);
}

TEST_CASE("-o - is refused, with a message, for a shared library and with --header") {
  const auto so = run_isocloud("compile 'x-1' --name f --emit so -o -");
  CHECK(so.status == 1);
  CHECK(so.err.find("a shared library cannot be written to standard output") != std::string::npos);
  CHECK(so.out.empty());
  const auto header = run_isocloud("compile 'x-1' --name f --emit c -o - --header");
  CHECK(header.status == 1);
  CHECK(header.err.find("--header needs a file name") != std::string::npos);
}

TEST_CASE("a device given as -o stays a device (mknod c 1 3, as the issue showed it)") {
  TempFolder dir("output-mknod");
  const fs::path device = dir.path / "devnull";
  if (mknod(device.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0) {
    MESSAGE("mknod is not permitted here: the device case is not tested");
    return;
  }
  for (const std::string command : {"points sphere --depth 4 -o ", "render sphere --depth 4 --size 16 -o ",
                                    "compile 'x-1' --name f --emit obj -o "}) {
    CHECK(run_isocloud(command + dir / "devnull").status == 0);
    struct stat s {};
    REQUIRE(lstat(device.c_str(), &s) == 0);
    CHECK(S_ISCHR(s.st_mode));
  }
}

TEST_CASE("a full disk (/dev/full) gives our own message for ll, obj, png and ply") {
  TempFolder dir("output-full");
  const std::string full = full_device(dir);
  for (const std::string command :
       {"compile 'x-1' --name f --emit ll", "compile 'x-1' --name f --emit obj", "render sphere --depth 4 --size 16",
        "points sphere --depth 5", "points sphere --depth 5 --ascii"}) {
    const auto r = run_isocloud(command + " -o " + shell_quote(full));
    CAPTURE(command);
    CHECK(r.status == 1);
    CHECK(r.err.find("isocloud: error: cannot write '" + full + "': No space left on device") != std::string::npos);
    CHECK(r.err.find("LLVM ERROR") == std::string::npos);
  }
}

TEST_CASE("render keeps an existing image's mode and writes through a symbolic link") {
  TempFolder dir("output-render-link");
  REQUIRE(run_isocloud("render sphere --depth 4 --size 16 -o " + dir / "real.png").status == 0);
  REQUIRE(chmod((dir.path / "real.png").c_str(), 0600) == 0);
  fs::create_symlink("real.png", dir.path / "link.png");
  REQUIRE(run_isocloud("render torus --depth 4 --size 16 -o " + dir / "link.png").status == 0);
  CHECK(fs::is_symlink(dir.path / "link.png"));
  CHECK((fs::status(dir.path / "real.png").permissions() & fs::perms::all) ==
        (fs::perms::owner_read | fs::perms::owner_write));
  CHECK(entries(dir.path) == 2);
}

TEST_CASE("SIGTERM during a large PLY write leaves no temporary") {
  TempFolder dir("output-term-ply");
  fs::create_directories(dir.path / "tmp");
  const int status = terminated_while_writing("points sphere --depth 10 --ascii -o " + dir / "big.ply", dir.path,
                                              1, dir.path / "tmp");
  CHECK(WIFSIGNALED(status));
  CHECK(entries(dir.path) == 1);  // tmp, empty
}

TEST_CASE("SIGTERM while the linker runs kills it and leaves no temporary, beside the output or in TMPDIR") {
  TempFolder dir("output-term-so");
  fs::create_directories(dir.path / "tmp");
  // The object file in TMPDIR appears just before cc starts.
  const int status = terminated_while_writing("compile 'x^2+y^2+z^2-1' --name s --emit so -o " + dir / "s.so",
                                              dir.path / "tmp", 0, dir.path / "tmp");
  CHECK(WIFSIGNALED(status));
  CHECK(entries(dir.path) == 1);
}
