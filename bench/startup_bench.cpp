// isocloud-bench startup: the program as a user runs it, wall clock: the
// quick commands straight and through the checkout's launcher, formula to
// PNG against POV-Ray's polynomial object, and what compiling costs with
// the kernel cache cold and warm (issue 13's targets, each beside its figure).
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "timing.h"

extern char** environ;

namespace isocloud::bench {

namespace {

namespace fs = std::filesystem;

// Runs argv with its output in `out` (or discarded) and returns the wall
// seconds; -1 when it could not be started or failed.
double run_seconds(const std::vector<std::string>& argv, const fs::path& out = "/dev/null") {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&files, 2, "/dev/null", O_WRONLY, 0);
  const auto start = std::chrono::steady_clock::now();
  pid_t pid = 0;
  const bool started = posix_spawnp(&pid, args[0], &files, nullptr, args.data(), environ) == 0;
  posix_spawn_file_actions_destroy(&files);
  int status = 1;
  if (started) waitpid(pid, &status, 0);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return started && WIFEXITED(status) && WEXITSTATUS(status) == 0 ? seconds : -1;
}

double median_run(int runs, const std::vector<std::string>& argv) {
  std::vector<double> seconds;
  for (int i = 0; i < runs; ++i) {
    const double s = run_seconds(argv);
    if (s < 0) return -1;
    seconds.push_back(s);
  }
  return median(seconds);
}

std::string verdict(double seconds, double target) { return seconds < 0 ? "failed" : seconds <= target ? "yes" : "NO"; }

void startup_table() {
  const std::vector<std::vector<std::string>> commands = {
      {"list"}, {"eval", "steiner", "--at", "0.3,0.2,0.1"}, {"diff", "steiner", "--wrt", "grad"}, {"--help"}};
  std::printf("Start-up: quick commands, wall seconds, median of 21 runs (targets: 0.030 straight, 0.050 launched)\n");
  std::printf("%-32s %9s %6s %9s %6s\n", "command", "straight", "met", "launcher", "met");
  for (const auto& words : commands) {
    std::vector<std::string> straight = {ISOCLOUD_PROGRAM}, launched = {ISOCLOUD_LAUNCHER};
    straight.insert(straight.end(), words.begin(), words.end());
    launched.insert(launched.end(), words.begin(), words.end());
    std::string shown;
    for (const std::string& w : words) shown += w + " ";
    const double s = median_run(21, straight), l = median_run(21, launched);
    std::printf("%-32s %9.4f %6s %9.4f %6s\n", shown.c_str(), s, verdict(s, 0.030).c_str(), l, verdict(l, 0.050).c_str());
  }
}

// Steiner's surface (library form, r = 1) as POV-Ray's polynomial object,
// seen as `isocloud render steiner` frames it: 1200x1200, from azimuth 30
// and elevation 25 degrees. POV-Ray draws the surface's sheets; it cannot
// draw the rays.
constexpr const char* steiner_pov = R"(
camera { orthographic location <2.97, 1.58, 1.71> look_at <0, 0, 0> right x*2.2 up y*2.2 }
light_source { <10, 20, 15> color rgb 1 }
background { color rgb 1 }
polynomial { 4, xyz(2,2,0):1, xyz(0,2,2):1, xyz(2,0,2):1, xyz(1,1,1):-1
  clipped_by { box { <-1,-1,-1>, <1,1,1> } }
  pigment { color rgb <0.9, 0.75, 0.1> } finish { phong 0.5 } }
)";

double povray_seconds(const fs::path& folder) {
  const fs::path scene = folder / "steiner.pov";
  std::ofstream(scene) << steiner_pov;
  return median_run(3, {"povray", "-D", "+I" + scene.string(), "+O" + (folder / "pov.png").string(), "+W1200",
                        "+H1200", "+WT2", "-GA"});
}

void end_to_end_table(const fs::path& folder) {
  const std::string png = (folder / "s.png").string();
  setenv("XDG_CACHE_HOME", (folder / "cache").c_str(), 1);
  const double cold = run_seconds({ISOCLOUD_PROGRAM, "render", "steiner", "-o", png});
  const double warm = median_run(5, {ISOCLOUD_PROGRAM, "render", "steiner", "-o", png});
  const double launched = median_run(5, {ISOCLOUD_LAUNCHER, "render", "steiner", "-o", png});
  const double uncached = median_run(5, {ISOCLOUD_PROGRAM, "--no-cache", "render", "steiner", "-o", png});
  const double pov = povray_seconds(folder);
  std::printf("\nFormula to PNG: render steiner -o s.png (1200x1200, depth 9), wall seconds (median of 5)\n");
  std::printf("%-44s %8s %10s\n", "run", "seconds", "/ POV-Ray");
  const auto row = [&](const char* name, double s) {
    std::printf("%-44s %8.3f %10s\n", name, s, pov > 0 ? std::to_string(s / pov).substr(0, 5).c_str() : "-");
  };
  row("isocloud, kernels from the cache", warm);
  row("./isocloud launcher, kernels from the cache", launched);
  row("isocloud, first run (cache empty)", cold);
  row("isocloud --no-cache", uncached);
  if (pov > 0) row("POV-Ray 3.7 polynomial, 2 threads", pov);
  else std::printf("POV-Ray: not installed (scripts/install-deps installs it)\n");
  std::printf("targets: under 0.300 s: %s; at most 0.25 of POV-Ray: %s\n", verdict(warm, 0.3).c_str(),
              pov > 0 ? verdict(warm, 0.25 * pov).c_str() : "-");
}

// The compile figures of `points S --stats`, in the cache `folder`.
nlohmann::json compile_stats(const std::string& surface, const fs::path& folder, bool cache) {
  const fs::path stats = folder / "stats.json";
  std::vector<std::string> argv = {ISOCLOUD_PROGRAM, "points", surface, "--depth", "4", "-o", "/dev/null", "--stats",
                                   stats.string()};
  if (!cache) argv.insert(argv.begin() + 1, "--no-cache");
  if (run_seconds(argv) < 0) return nullptr;
  return nlohmann::json::parse(std::ifstream(stats))["compile"];
}

void compile_table(const fs::path& folder) {
  struct Case {
    const char* surface;
    double cold_target;
  };
  const Case cases[] = {{"steiner", 0.2}, {"boy", 0.2}, {"chmutov14", 0.2}, {"gauss(@boy) + 1", 2.0},
                        {"gauss(@steiner) + 1", 2.0}};
  // One cold compile swings by half on this kind of machine: the median of runs, each with a cache of its own.
  constexpr int runs = 5;
  std::printf("\nCompiling the engine's kernels (points S: point, batch, gradient, interval, mean-value), seconds, "
              "median of %d runs, each with an empty cache and then with the one it filled\n", runs);
  std::printf("%-22s %8s %7s %6s %12s %7s\n", "surface", "cold", "target", "met", "second run", "met");
  for (const Case& c : cases) {
    std::vector<double> cold, warm;
    for (int r = 0; r < runs; ++r) {
      const fs::path cache = folder / ("compile-" + std::to_string(&c - cases) + "-" + std::to_string(r));
      setenv("XDG_CACHE_HOME", cache.c_str(), 1);
      const nlohmann::json first = compile_stats(c.surface, folder, true), second = compile_stats(c.surface, folder, true);
      if (first.is_null() || second.is_null()) break;
      cold.push_back(first["seconds"]);
      warm.push_back(second["seconds"]);
    }
    if (warm.size() != static_cast<std::size_t>(runs)) {
      std::printf("%-22s failed\n", c.surface);
      continue;
    }
    const double a = median(cold), b = median(warm);
    std::printf("%-22s %8.3f %7.2f %6s %12.4f %7s\n", c.surface, a, c.cold_target, verdict(a, c.cold_target).c_str(), b,
                verdict(b, 0.005).c_str());
  }
}

}  // namespace

int run_startup_bench() {
  const fs::path folder = fs::temp_directory_path() / ("isocloud-startup-" + std::to_string(getpid()));
  fs::create_directories(folder);
  startup_table();
  end_to_end_table(folder);
  compile_table(folder);
  fs::remove_all(folder);
  return 0;
}

}  // namespace isocloud::bench
