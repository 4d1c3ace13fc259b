// isocloud compile: emitted evaluators used by other programs.
#include <doctest/doctest.h>

#include <dlfcn.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "isocloud/codegen/compiled.h"
#include "isocloud/codegen/kernels.h"
#include "isocloud/parser/parser.h"
#include "support/run_command.h"

using namespace isocloud;
using testing::run_command;
using testing::shell_quote;

namespace {

struct TemporaryFolder {
  std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("isocloud-emit-" + std::to_string(getpid()));
  TemporaryFolder() { std::filesystem::create_directories(path); }
  ~TemporaryFolder() { std::filesystem::remove_all(path); }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
};

std::string isocloud_command(const std::string& arguments) { return shell_quote(ISOCLOUD_PROGRAM) + " " + arguments; }

}  // namespace

TEST_CASE("examples/consumer links an emitted shared library through its header") {
  TemporaryFolder dir;
  REQUIRE(run_command(isocloud_command("compile 'x^2+y^2+z^2-1' --name sphere --emit so -o " +
                                       shell_quote(dir / "sphere.so") + " --header"))
              .status == 0);
  CHECK(std::filesystem::exists(dir / "sphere.h"));
  const auto built = run_command("cc -std=c99 -Wall -Werror -I" + shell_quote(dir.path.string()) + " " +
                                 shell_quote(ISOCLOUD_CONSUMER_C) + " " + shell_quote(dir / "sphere.so") +
                                 " -Wl,-rpath," + shell_quote(dir.path.string()) + " -o " + shell_quote(dir / "consumer"));
  REQUIRE(built.status == 0);
  const auto ran = run_command(shell_quote(dir / "consumer"));
  CHECK(ran.status == 0);
  CHECK(ran.out.find("sphere(1,0,0) = 0\n") != std::string::npos);
  CHECK(ran.out.find("sphere_grad(1,0,0) = 0, (2, 0, 0)") != std::string::npos);
}

TEST_CASE("emitted C, compiled by the system compiler, agrees with the JIT") {
  TemporaryFolder dir;
  const std::string formula = "let r2 = x^2 + y^2 + z^2; T(8, x) + sin(r2) / (1 + r2) - min(abs(y), 0.5) + sqrt(r2)^3";
  REQUIRE(run_command(isocloud_command("compile " + shell_quote(formula) + " --name f --emit c -o " + shell_quote(dir / "f.c")))
              .status == 0);
  REQUIRE(run_command("cc -std=c99 -O2 -Wall -Werror -shared -fPIC " + shell_quote(dir / "f.c") + " -o " +
                      shell_quote(dir / "f.so") + " -lm")
              .status == 0);
  void* library = dlopen((dir / "f.so").c_str(), RTLD_NOW);
  REQUIRE(library != nullptr);
  const auto point = reinterpret_cast<codegen::PointFn>(dlsym(library, "f"));
  const auto interval = reinterpret_cast<codegen::IntervalFn>(dlsym(library, "f_interval"));
  const auto mean_value = reinterpret_cast<codegen::IntervalFn>(dlsym(library, "f_mvf"));
  REQUIRE((point != nullptr && interval != nullptr && mean_value != nullptr));
  ir::Graph g;
  const auto jit = codegen::compile(g, parser::parse_formula(g, parser::make_source("f", formula)));
  std::mt19937 rng(91);
  std::uniform_real_distribution<double> t(-1.5, 1.5);
  for (int i = 0; i < 1000; ++i) {
    const double x = t(rng), y = t(rng), z = t(rng);
    CHECK(point(x, y, z) == doctest::Approx((*jit)(x, y, z)).epsilon(1e-13));
    const isocloud_interval box[3] = {{x, x + 0.1}, {y, y + 0.01}, {z, z + 0.2}};
    const isocloud_interval c = interval(box[0], box[1], box[2]);
    const isocloud_interval j = jit->interval(box[0], box[1], box[2]);
    CHECK(c.lo == doctest::Approx(j.lo).epsilon(1e-12));
    CHECK(c.hi == doctest::Approx(j.hi).epsilon(1e-12));
    const isocloud_interval cm = mean_value(box[0], box[1], box[2]);
    const isocloud_interval jm = jit->mean_value(box[0], box[1], box[2]);
    CHECK(cm.lo == doctest::Approx(jm.lo).epsilon(1e-12));
    CHECK(cm.hi == doctest::Approx(jm.hi).epsilon(1e-12));
  }
  dlclose(library);
}

TEST_CASE("emitted C compiles without a warning under -Wall -Wextra -pedantic, with gcc and with clang") {
  const TemporaryFolder dir;
  // One variable only (unused parameters), discontinuous f (no interval gradient in the ray kernel), few operations.
  for (const char* formula : {"x", "x^2 + y^2 - 1", "sin(x) + sqrt(y) z - atan2(y, z)", "T(5, x) + abs(y)^1.5 + min(x, z)",
                              "sign(x) y + max(z, 0.2)"}) {
    CAPTURE(formula);
    REQUIRE(run_command(isocloud_command("compile " + shell_quote(formula) + " --name f --emit c -o " + shell_quote(dir / "f.c")))
                .status == 0);
    for (const char* compiler : {"cc", "clang-19"}) {
      CAPTURE(compiler);
      const auto built = run_command(std::string(compiler) + " -std=c99 -Wall -Wextra -pedantic -Werror -c " +
                                     shell_quote(dir / "f.c") + " -o " + shell_quote(dir / "f.o"));
      CHECK(built.status == 0);
      CHECK(built.err.empty());
    }
  }
}

TEST_CASE("every emitted format is written, and bad requests write nothing") {
  TemporaryFolder dir;
  for (const char* format : {"c", "h", "ll", "obj", "so"}) {
    CAPTURE(std::string(format));
    const std::string out = dir / (std::string("steiner.") + format);
    CHECK(run_command(isocloud_command("compile steiner --name steiner --emit " + std::string(format) + " -o " + shell_quote(out)))
              .status == 0);
    CHECK(std::filesystem::file_size(out) > 100);
  }
  CHECK(run_command("nm " + shell_quote(dir / "steiner.obj") + " | grep -q ' T steiner_interval_batch'").status == 0);
  // isocloud compile emits every kernel the header declares, the ray kernel included
  CHECK(run_command("nm " + shell_quote(dir / "steiner.obj") + " | grep -q ' T steiner_ray_batch'").status == 0);
  CHECK(run_command("grep -q '^void steiner_ray_batch(' " + shell_quote(dir / "steiner.c")).status == 0);
  const auto bad_name = run_command(isocloud_command("compile steiner --name 2x --emit c -o " + shell_quote(dir / "bad.c")));
  CHECK(bad_name.status != 0);
  CHECK(bad_name.err.find("not a C identifier") != std::string::npos);
  const auto bad_path = run_command(isocloud_command("compile steiner --name s --emit so -o /nonexistent/s.so"));
  CHECK(bad_path.status != 0);
  CHECK(bad_path.err.find("cannot write '/nonexistent/s.so'") != std::string::npos);
  const auto same = run_command(isocloud_command("compile steiner --name s --emit c --header -o " + shell_quote(dir / "same.h")));
  CHECK(same.status != 0);
  CHECK(same.err.find("-o and --header name the same file") != std::string::npos);
  CHECK(std::distance(std::filesystem::directory_iterator(dir.path), {}) == 5);  // nothing half-written
}

TEST_CASE("names that would clash with C, its library or the emitted header are refused") {
  TemporaryFolder dir;
  const std::pair<const char*, const char*> refused[] = {
      {"sin", "a function of the C library"},  {"sqrt", "a function of the C library"},
      {"exp2", "a function of the C library"}, {"cosf", "a function of the C library"},
      {"NAN", "a macro of <math.h>"},          {"M_PI", "a macro of <math.h>"},
      {"isocloud_interval", "prefix"},         {"ISOCLOUD_IV", "prefix"},
      {"_f", "reserved"},                      {"f__g", "reserved"},
      {"while", "not a C identifier"},         {"main", "a program's entry point"},
      {"size_t", "not a C identifier"}};
  for (const auto& [name, why] : refused) {
    CAPTURE(std::string(name));
    for (const char* format : {"c", "so"}) {
      const std::string out = dir / (std::string("k.") + format);
      const auto r = run_command(isocloud_command("compile steiner --name " + std::string(name) + " --emit " + format +
                                                  " -o " + shell_quote(out)));
      CHECK(r.status == 1);
      CHECK(r.err.find(why) != std::string::npos);
      CHECK_FALSE(std::filesystem::exists(out));
    }
  }
  for (const char* name : {"sphere", "sin_surface", "steiner2", "Boy"}) {
    CAPTURE(std::string(name));
    CHECK(run_command(isocloud_command("compile steiner --name " + std::string(name) + " --emit c -o " +
                                       shell_quote(dir / "ok.c"))).status == 0);
  }
}

