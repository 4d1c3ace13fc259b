// The JIT's point, batch and gradient kernels against the interpreter back
// end, which runs the same scalar programs one instruction at a time: equal
// to the bit (docs/backends.md). How close those programs are to the
// formula as written is tests/codegen_polynomial_test.cpp's matter.
#include <doctest/doctest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <thread>
#include <tuple>

#include "isocloud/codegen/compiled.h"
#include "isocloud/codegen/evaluator.h"
#include "isocloud/codegen/kernel_cache.h"
#include "isocloud/ir/printer.h"
#include "support/library.h"
#include "support/program.h"
#include "support/random_expressions.h"

using namespace isocloud;

namespace {

// The kernel cache's entries in `folder`.
std::size_t cache_entries(const std::filesystem::path& folder) {
  std::size_t entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(folder)) entries += e.path().extension() == ".so";
  return entries;
}

bool agree(double jit, double reference) {
  return std::isnan(reference) ? std::isnan(jit) : jit == reference;
}

// Checks every scalar kernel of f at `points` against the interpreter.
void check_scalar_kernels(ir::Graph& g, ir::NodeId f, const std::vector<std::array<double, 3>>& points) {
  const auto compiled = codegen::compile(g, f);
  const codegen::Kernels& k = compiled->kernels();
  const auto reference =
      codegen::make_evaluator(g, f, {.gradient = true, .interval = false, .mean_value = false}, codegen::Backend::Interpreter);
  const std::size_t n = points.size();
  std::vector<double> x(n), y(n), z(n), batch(n), value(n), gx(n), gy(n), gz(n);
  for (std::size_t i = 0; i < n; ++i) std::tie(x[i], y[i], z[i]) = std::tuple(points[i][0], points[i][1], points[i][2]);
  k.batch()(n, x.data(), y.data(), z.data(), batch.data());
  k.gradient_batch()(n, x.data(), y.data(), z.data(), value.data(), gx.data(), gy.data(), gz.data());
  for (std::size_t i = 0; i < n; ++i) {
    double expected[4];
    expected[0] = reference->gradient(x[i], y[i], z[i], expected + 1);
    double g3[3];
    const double v = k.gradient()(x[i], y[i], z[i], g3);
    const bool ok = agree(k.point()(x[i], y[i], z[i]), expected[0]) && agree(batch[i], expected[0]) &&
                    agree(v, expected[0]) && agree(value[i], expected[0]) && agree(g3[0], expected[1]) &&
                    agree(g3[1], expected[2]) && agree(g3[2], expected[3]) && agree(gx[i], expected[1]) &&
                    agree(gy[i], expected[2]) && agree(gz[i], expected[3]);
    if (!ok) {
      FAIL_CHECK(ir::to_formula(g, f, " ") << " at " << x[i] << "," << y[i] << "," << z[i] << ": " << k.point()(x[i], y[i], z[i])
                                             << " vs " << expected[0]);
      return;
    }
  }
}

std::vector<std::array<double, 3>> random_points(std::mt19937& rng, double lo, double hi, int n) {
  std::uniform_real_distribution<double> t(lo, hi);
  std::vector<std::array<double, 3>> points(static_cast<std::size_t>(n));
  for (auto& p : points) p = {t(rng), t(rng), t(rng)};
  return points;
}

}  // namespace

TEST_CASE("JIT point, batch and gradient kernels agree with the interpreter on every library surface") {
  std::mt19937 rng(71);
  for (const std::string& name : testing::source_library().names()) {
    CAPTURE(name);
    ir::Graph g;
    const testing::LoadedSurface s = testing::load_surface(g, name);
    std::vector<std::array<double, 3>> points;
    for (int i = 0; i < 1000; ++i) {
      std::array<double, 3> p{};
      for (int a = 0; a < 3; ++a) p[a] = std::uniform_real_distribution<double>(s.surface.box.lo[a], s.surface.box.hi[a])(rng);
      points.push_back(p);
    }
    check_scalar_kernels(g, s.root, points);
  }
}

TEST_CASE("property: JIT scalar kernels agree with the interpreter on random polynomials") {
  std::mt19937 rng(72);
  for (int i = 0; i < 500; ++i) {
    ir::Graph g;
    const ir::NodeId f = testing::random_expression(g, rng, {.max_depth = 6, .functions = false});
    check_scalar_kernels(g, f, random_points(rng, -2, 2, 37));
  }
}

TEST_CASE("property: JIT scalar kernels agree with the interpreter on random expressions with functions") {
  std::mt19937 rng(73);
  for (int i = 0; i < 1000; ++i) {
    ir::Graph g;
    const ir::NodeId f = testing::random_expression(g, rng, {.max_depth = 5, .functions = true});
    check_scalar_kernels(g, f, random_points(rng, -2, 2, 37));
  }
}

TEST_CASE("compiling the same expression twice reuses the code") {
  ir::Graph g;
  const ir::NodeId f = g.add(g.pow_int(g.x(), 3), g.y());
  const auto first = codegen::compile(g, f);
  ir::Graph other;
  const auto second = codegen::compile(other, other.add(other.pow_int(other.x(), 3), other.y()));
  CHECK(first.get() == second.get());
  CHECK((*first)(2, 1, 0) == 9);
}

// The cache's entries all name their kernels alike; in the process that
// compiles them they run from the JIT, each set apart (jit_engine.h).
TEST_CASE("kernel sets compiled into the cache run side by side at once, and their entries are written") {
  const testing::TempFolder home("jit-cache");
  const testing::ScopedEnvironment cache_on({{"XDG_CACHE_HOME", home.path.string()}, {"ISOCLOUD_NO_CACHE", "0"}});
  ir::Graph g;
  const ir::NodeId sphere = g.add(g.add(g.pow_int(g.x(), 2), g.pow_int(g.y(), 2)), g.add(g.pow_int(g.z(), 2), g.constant(-1)));
  const ir::NodeId wave = g.sub(g.mul(g.apply(ir::Op::Sin, g.x()), g.y()), g.z());
  const auto first = codegen::compile(g, sphere);
  const auto second = codegen::compile(g, wave);
  const codegen::KernelSet values{.gradient = false, .interval = false, .mean_value = false};
  const auto sphere_reference = codegen::make_evaluator(g, sphere, values, codegen::Backend::Interpreter);
  const auto wave_reference = codegen::make_evaluator(g, wave, values, codegen::Backend::Interpreter);
  CHECK((*first)(0.5, 0.25, 2) == sphere_reference->point(0.5, 0.25, 2));
  CHECK((*second)(0.5, 0.25, 2) == wave_reference->point(0.5, 0.25, 2));
  CHECK((*second)(0.5, 0.25, 2) != (*first)(0.5, 0.25, 2));
  codegen::finish_kernel_cache_writes();
  CHECK(cache_entries(home.path / "isocloud") == 2);
}

// The writing thread is the parent's alone: a child forked while it works
// leaves the parent's entry to it and writes its own (cache_writer.h).
TEST_CASE("a process forked while a cache entry is written writes its own, and the parent's is written too") {
  const testing::TempFolder home("jit-cache-fork");
  const testing::ScopedEnvironment cache_on({{"XDG_CACHE_HOME", home.path.string()}, {"ISOCLOUD_NO_CACHE", "0"}});
  ir::Graph g;
  const auto parents = codegen::compile(g, g.add(g.pow_int(g.x(), 4), g.y()));
  const pid_t child = fork();
  if (child == 0) {
    alarm(60);  // a child that hangs fails the test instead of the suite
    const auto childs = codegen::compile(g, g.add(g.pow_int(g.x(), 5), g.z()));
    codegen::finish_kernel_cache_writes();
    _exit((*childs)(2, 0, 1) == 33 ? 0 : 1);
  }
  int status = -1;
  REQUIRE(waitpid(child, &status, 0) == child);
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  codegen::finish_kernel_cache_writes();
  CHECK((*parents)(2, 1, 0) == 17);
  CHECK(cache_entries(home.path / "isocloud") == 2);
}

TEST_CASE("compiled kernels may be called from several threads at once") {
  ir::Graph g;
  const ir::NodeId f = g.add(g.chebyshev(8, g.x()), g.apply(ir::Op::Sin, g.y()));
  const auto compiled = codegen::compile(g, f);
  std::vector<double> sums(4, 0.0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < 20000; ++i) sums[t] += (*compiled)(i * 1e-5, 0.5, 0);
    });
  }
  for (auto& th : threads) th.join();
  for (double s : sums) CHECK(s == sums[0]);
}
