// The persistent kernel cache (codegen/kernel_cache.h), as processes use it:
// a second process loads what the first compiled, and gets the same cloud.
#include <doctest/doctest.h>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <vector>

#include "support/program.h"

using isocloud::testing::read_file;
using isocloud::testing::run_command;
using isocloud::testing::shell_quote;
using isocloud::testing::TempFolder;

namespace fs = std::filesystem;

namespace {

// The cache's folder under `home`, given as XDG_CACHE_HOME.
fs::path cache_of(const TempFolder& home) { return home.path / "cache" / "isocloud"; }

// The suite runs with ISOCLOUD_NO_CACHE=1 (tests/CMakeLists.txt): these turn it back on.
std::string with_cache(const TempFolder& home, const std::string& arguments) {
  return "ISOCLOUD_NO_CACHE=0 XDG_CACHE_HOME=" + shell_quote((home.path / "cache").string()) + " " +
         shell_quote(ISOCLOUD_PROGRAM) + " " + arguments;
}

std::vector<fs::path> entries(const fs::path& folder) {
  std::vector<fs::path> found;
  std::error_code error;
  for (const auto& e : fs::directory_iterator(folder, error)) found.push_back(e.path());
  return found;
}

std::uintmax_t bytes_in(const fs::path& folder) {
  std::uintmax_t total = 0;
  for (const fs::path& p : entries(folder)) total += fs::file_size(p);
  return total;
}

// points S at depth 5 into `ply`, its statistics into `json`; true if it succeeded.
bool points(const TempFolder& home, const std::string& surface, const std::string& ply, const std::string& json,
            const std::string& prefix = "", const std::string& flags = "") {
  return run_command(prefix + with_cache(home, "points " + surface + " --depth 5 -o " + home / ply + " --stats " +
                                                   home / json + " " + flags))
             .status == 0;
}

}  // namespace

TEST_CASE("a second process loads the kernels from the cache and computes the same cloud") {
  TempFolder home("cache-reuse");
  REQUIRE(points(home, "boy", "a.ply", "a.json"));
  const std::string first = read_file(home.path / "a.json");
  CHECK(first.find("\"kernel_sets_compiled\": 1") != std::string::npos);
  CHECK(first.find("\"kernel_sets_from_cache\": 0") != std::string::npos);
  REQUIRE(entries(cache_of(home)).size() == 1);
  struct stat folder {};
  REQUIRE(stat(cache_of(home).c_str(), &folder) == 0);
  CHECK((folder.st_mode & 0777) == 0700);

  REQUIRE(points(home, "boy", "b.ply", "b.json"));
  const std::string second = read_file(home.path / "b.json");
  CHECK(second.find("\"kernel_sets_compiled\": 0") != std::string::npos);
  CHECK(second.find("\"kernel_sets_from_cache\": 1") != std::string::npos);
  CHECK(read_file(home.path / "a.ply") == read_file(home.path / "b.ply"));
  CHECK(entries(cache_of(home)).size() == 1);
}

TEST_CASE("--no-cache and ISOCLOUD_NO_CACHE neither use nor fill the cache") {
  TempFolder home("cache-off");
  REQUIRE(points(home, "steiner", "a.ply", "a.json", "", "--no-cache"));
  CHECK(read_file(home.path / "a.json").find("\"cache\": \"off: --no-cache\"") != std::string::npos);
  REQUIRE(run_command("ISOCLOUD_NO_CACHE=1 XDG_CACHE_HOME=" + shell_quote((home.path / "cache").string()) + " " +
                      shell_quote(ISOCLOUD_PROGRAM) + " points steiner --depth 5 -o " + home / "b.ply" + " --stats " +
                      home / "b.json")
              .status == 0);
  CHECK(read_file(home.path / "b.json").find("\"cache\": \"off: ISOCLOUD_NO_CACHE is set\"") != std::string::npos);
  CHECK(!fs::exists(cache_of(home)));
  REQUIRE(points(home, "steiner", "c.ply", "c.json"));
  CHECK(entries(cache_of(home)).size() == 1);
  CHECK(read_file(home.path / "a.ply") == read_file(home.path / "c.ply"));
}

TEST_CASE("a damaged or foreign entry is compiled again and replaced") {
  TempFolder home("cache-damaged");
  REQUIRE(points(home, "steiner", "a.ply", "a.json"));
  REQUIRE(points(home, "sphere", "s.ply", "s.json"));
  const std::vector<fs::path> two = entries(cache_of(home));
  REQUIRE(two.size() == 2);
  SUBCASE("truncated") { fs::resize_file(two[0], 100), fs::resize_file(two[1], 100); }
  SUBCASE("another expression's entry under its name") {
    fs::copy_file(two[0], home.path / "swap"), fs::copy_file(two[1], two[0], fs::copy_options::overwrite_existing),
        fs::copy_file(home.path / "swap", two[1], fs::copy_options::overwrite_existing);
  }
  REQUIRE(points(home, "steiner", "b.ply", "b.json"));
  CHECK(read_file(home.path / "b.json").find("\"kernel_sets_compiled\": 1") != std::string::npos);
  CHECK(read_file(home.path / "a.ply") == read_file(home.path / "b.ply"));
  REQUIRE(points(home, "steiner", "c.ply", "c.json"));
  CHECK(read_file(home.path / "c.json").find("\"kernel_sets_from_cache\": 1") != std::string::npos);
}

TEST_CASE("processes filling the cache at once all succeed, and leave whole entries only") {
  TempFolder home("cache-concurrent");
  std::string script;
  for (int k = 0; k < 4; ++k) script += with_cache(home, "points chmutov8 --depth 5 -o " + home / (std::to_string(k) + ".ply")) + " & ";
  REQUIRE(run_command(script + "wait; for j in $(jobs -p); do wait $j || exit 1; done").status == 0);
  for (int k = 1; k < 4; ++k) CHECK(read_file(home.path / "0.ply") == read_file(home.path / (std::to_string(k) + ".ply")));
  const std::vector<fs::path> left = entries(cache_of(home));
  REQUIRE(left.size() == 1);
  CHECK(left[0].extension() == ".so");
  REQUIRE(points(home, "chmutov8", "x.ply", "x.json"));
  CHECK(read_file(home.path / "x.json").find("\"kernel_sets_from_cache\": 1") != std::string::npos);
}

TEST_CASE("the cache stays within ISOCLOUD_CACHE_MAX_MB, the least recently used going first") {
  TempFolder home("cache-bound");
  const char* const surfaces[] = {"sphere", "steiner", "torus", "cyclide", "mitre"};
  // The bound is half of what the five entries take unbounded, so that some
  // must go whatever size the kernels compile to.
  for (const char* surface : surfaces) REQUIRE(points(home, surface, "p.ply", "p.json"));
  const double megabytes = 0.5 * static_cast<double>(bytes_in(cache_of(home))) / (1024 * 1024);
  fs::remove_all(cache_of(home));
  const std::string bound = "ISOCLOUD_CACHE_MAX_MB=" + std::to_string(megabytes) + " ";
  for (const char* surface : surfaces) REQUIRE(points(home, surface, "p.ply", "p.json", bound));
  CHECK(bytes_in(cache_of(home)) <= static_cast<std::uintmax_t>(megabytes * 1024 * 1024));
  REQUIRE(points(home, "mitre", "p.ply", "p.json", bound));
  CHECK(read_file(home.path / "p.json").find("\"kernel_sets_from_cache\": 1") != std::string::npos);
  REQUIRE(points(home, "sphere", "p.ply", "p.json", bound));
  CHECK(read_file(home.path / "p.json").find("\"kernel_sets_compiled\": 1") != std::string::npos);
}

TEST_CASE("a cache folder that cannot be made leaves the kernels compiled in memory, the same") {
  TempFolder home("cache-unusable");
  std::ofstream(home.path / "not-a-folder") << "a file where the cache's parent should be";
  const std::string run = "ISOCLOUD_NO_CACHE=0 XDG_CACHE_HOME=" + shell_quote((home.path / "not-a-folder").string()) +
                          " " + shell_quote(ISOCLOUD_PROGRAM) + " points steiner --depth 5 -o ";
  REQUIRE(run_command(run + home / "a.ply" + " --stats " + home / "a.json").status == 0);
  CHECK(read_file(home.path / "a.json").find("\"kernel_sets_compiled\": 1") != std::string::npos);
  REQUIRE(points(home, "steiner", "b.ply", "b.json"));
  CHECK(read_file(home.path / "a.ply") == read_file(home.path / "b.ply"));
}
