// isocloud points: the engine from the command line.
#include <doctest/doctest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/run_command.h"

using isocloud::testing::run_command;
using isocloud::testing::shell_quote;

namespace {

std::string isocloud_command(const std::string& arguments) { return shell_quote(ISOCLOUD_PROGRAM) + " " + arguments; }

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Folder {
  std::filesystem::path path = std::filesystem::temp_directory_path() / ("isocloud-points-" + std::to_string(getpid()));
  Folder() { std::filesystem::create_directories(path); }
  ~Folder() { std::filesystem::remove_all(path); }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
};

}  // namespace

TEST_CASE("points writes a binary PLY cloud and JSON statistics") {
  Folder dir;
  const auto r = run_command(isocloud_command("points sphere --depth 6 -o " + shell_quote(dir / "s.ply") + " --stats " +
                                              shell_quote(dir / "s.json")));
  REQUIRE(r.status == 0);
  const std::string ply = read_file(dir / "s.ply");
  REQUIRE(ply.starts_with("ply\nformat binary_little_endian 1.0\n"));
  const std::size_t count_at = ply.find("element vertex ") + 15;
  const long count = std::stol(ply.substr(count_at));
  const std::size_t body = ply.find("end_header\n") + 11;
  CHECK(count > 1000);
  CHECK(ply.size() - body == static_cast<std::size_t>(count) * 25);  // 6 floats and a byte per point
  const std::string stats = read_file(dir / "s.json");
  for (const char* key : {"\"points\"", "\"seconds\"", "\"depths\"", "\"nodes\"", "\"interval_evaluations\"",
                          "\"point_evaluations\""})
    CHECK(stats.find(key) != std::string::npos);
}

TEST_CASE("points --ascii, every exclusion test, and the engine options") {
  Folder dir;
  for (const char* options : {"--test interval", "--test mvf --no-prune", "--test affine --render-point center",
                              "--closeness distance --threads 1 --box -1,1,-1,1,-0.5,0.5"}) {
    CAPTURE(std::string(options));
    const auto r = run_command(isocloud_command("points steiner --depth 5 --ascii " + std::string(options) + " -o " +
                                                shell_quote(dir / "s.ply")));
    CHECK(r.status == 0);
    CHECK(read_file(dir / "s.ply").starts_with("ply\nformat ascii 1.0\n"));
  }
}

TEST_CASE("points refuses bad requests and writes nothing") {
  Folder dir;
  const std::string out = " -o " + shell_quote(dir / "x.ply");
  for (const char* bad : {"points sphere --depth 0", "points sphere --depth 17", "points sphere --test box",
                          "points sphere --box 1,0", "points sphere --box 1,2,3", "points nosuchsurface"}) {
    CAPTURE(std::string(bad));
    const auto r = run_command(isocloud_command(std::string(bad) + out));
    CHECK(r.status != 0);
    CHECK(!r.err.empty());
  }
  CHECK(std::filesystem::is_empty(dir.path));
  const auto r = run_command(isocloud_command("points sphere --depth 4 -o /nonexistent/x.ply"));
  CHECK(r.status != 0);
  CHECK(r.err.find("cannot write '/nonexistent/x.ply'") != std::string::npos);
}

TEST_CASE("a point budget gives a partial cloud and says so") {
  Folder dir;
  const auto r = run_command(isocloud_command("points sphere --depth 8 --max-points 500 -o " + shell_quote(dir / "s.ply")));
  CHECK(r.status == 0);
  CHECK(r.err.find("the cloud is partial") != std::string::npos);
}
