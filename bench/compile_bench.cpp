// isocloud-bench compile: the cost of getting from formula text to kernels as
// the formula grows from 1 KB to 1 MB, for machine-generated polynomials (the
// input that made compiling hang: issue 15, item 2). Each row is one
// formula; the growth columns are the exponent k of t ~ n^k from the row
// above (k near 1 is linear), the us/i columns the cost per instruction.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>

#include "commands.h"
#include "isocloud/codegen/evaluator.h"
#include "isocloud/codegen/kernels.h"
#include "isocloud/parser/parser.h"

namespace isocloud::bench {

namespace {

// A sum of random monomials c x^i y^j z^k of about `bytes` characters.
std::string random_polynomial(std::size_t bytes, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> coefficient(-99, 99), exponent(0, 6);
  std::string text;
  while (text.size() < bytes) {
    if (!text.empty()) text += " + ";
    text += std::to_string(coefficient(rng)) + "*x^" + std::to_string(exponent(rng)) + "*y^" +
            std::to_string(exponent(rng)) + "*z^" + std::to_string(exponent(rng));
  }
  return text;
}

template <class F>
double seconds(F&& work) {
  const auto start = std::chrono::steady_clock::now();
  work();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

struct Row {
  double parse = 0, sources = 0, jit = 0, interpreter = 0;
  bool refused = false;
  std::size_t instructions = 0;
};

// The engine's kernel set for a formula this long (the mean-value form does
// not apply past max_mean_value_instructions).
const codegen::KernelSet engine_kernels{.gradient = true, .interval = true, .vectorized_intervals = true};

Row measure(const std::string& text) {
  Row row;
  const parser::SourcePtr source = parser::make_source("bench", text);
  row.parse = seconds([&] {
    ir::Graph g;
    parser::parse_formula(g, source);
  });
  {
    ir::Graph g;
    const ir::NodeId f = parser::parse_formula(g, source);
    row.sources = seconds([&] {
      const codegen::KernelSources s = codegen::kernel_sources(g, f, engine_kernels);
      row.instructions = s.value_program.instructions.size() + s.gradient_program.instructions.size() +
                         s.value.instructions().size();
    });
  }
  for (codegen::Backend backend : {codegen::Backend::Jit, codegen::Backend::Interpreter}) {
    ir::Graph g;
    const ir::NodeId f = parser::parse_formula(g, source);
    double& t = backend == codegen::Backend::Jit ? row.jit : row.interpreter;
    t = seconds([&] {
      try {
        codegen::make_evaluator(g, f, engine_kernels, backend);
      } catch (const std::runtime_error&) {
        row.refused = true;
      }
    });
  }
  return row;
}

double growth(double t, double previous_t, double n, double previous_n) {
  return std::log(t / previous_t) / std::log(n / previous_n);
}

}  // namespace

int run_compile_bench() {
  std::printf("Formula text to kernels, random polynomials (one run each, seconds)\n");
  std::printf("%-8s %12s %8s %10s %9s %11s %9s %8s %13s %9s\n", "size", "instructions", "parse", "diff+tape", "JIT",
              "JIT growth", "JIT us/i", "interp", "interp growth", "interp us/i");
  double previous_jit = 0, previous_interp = 0, previous_n = 0;
  for (std::size_t kb : {1, 4, 16, 64, 256, 1024}) {
    const Row r = measure(random_polynomial(kb * 1024, 7));
    const double n = static_cast<double>(r.instructions);
    char jit[32], jit_growth[32] = "", interp_growth[32] = "";
    std::snprintf(jit, sizeof jit, r.refused ? "refused" : "%.3f", r.jit);
    if (previous_n > 0 && !r.refused && previous_jit > 0)
      std::snprintf(jit_growth, sizeof jit_growth, "n^%.2f", growth(r.jit, previous_jit, n, previous_n));
    if (previous_n > 0) std::snprintf(interp_growth, sizeof interp_growth, "n^%.2f", growth(r.interpreter, previous_interp, n, previous_n));
    std::printf("%5zu KB %12zu %8.3f %10.3f %9s %11s %9.0f %8.3f %13s %11.2f\n", kb, r.instructions, r.parse, r.sources, jit,
                jit_growth, r.refused ? 0.0 : 1e6 * r.jit / n, r.interpreter, interp_growth, 1e6 * r.interpreter / n);
    previous_jit = r.refused ? 0 : r.jit;
    previous_interp = r.interpreter;
    previous_n = n;
  }
  std::printf("JIT and interp include parsing's graph, differentiation and tapes; 'refused': past the JIT's\n"
              "limit of %zu instructions, said at once (the interpreter evaluates such formulas).\n",
              codegen::max_compiled_instructions);
  return 0;
}

}  // namespace isocloud::bench
