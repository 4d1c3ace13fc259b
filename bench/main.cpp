// isocloud-bench: prints benchmark tables; see docs/benchmarks.md.
#include <CLI/CLI.hpp>

#include "commands.h"
#include "isocloud/codegen/kernel_cache.h"

int main(int argc, char** argv) {
  CLI::App app{"isocloud-bench: measured tables for isocloud's targets"};
  app.require_subcommand(1);
  const isocloud::parser::SurfaceLibrary library({ISOCLOUD_SOURCE_SURFACES});
  // Compile times are measured afresh: the kernel cache would serve them.
  isocloud::codegen::set_kernel_cache_enabled(false);
  int status = 0;
  app.add_subcommand("ir", "parse, differentiate and print every library surface")->callback([&] {
    status = isocloud::bench::run_ir_bench(library);
  });
  app.add_subcommand("eval", "compile times and throughput of the compiled evaluators, JIT against cc -O3")->callback([&] {
    status = isocloud::bench::run_eval_bench(library);
  });
  app.add_subcommand("mvf", "how much the mean-value form and affine arithmetic tighten intervals")->callback([&] {
    status = isocloud::bench::run_mvf_bench(library);
  });
  app.add_subcommand("render", "the renderer on 2 million points, and formula to PNG for the paper's surfaces")->callback([&] {
    status = isocloud::bench::run_render_bench(library);
  });
  std::vector<std::string> only;
  CLI::App* tables = app.add_subcommand("tables", "the paper's Tables I-III at depth 9, beside its figures");
  tables->add_option("surfaces", only, "measure only these surfaces");
  tables->callback([&] { status = isocloud::bench::run_tables_bench(library, only); });
  std::vector<std::string> ray_surfaces;
  CLI::App* raycast = app.add_subcommand("raycast", "the paper's Table IV: pruning against interval ray casting");
  raycast->add_option("surfaces", ray_surfaces, "measure only these surfaces");
  raycast->callback([&] { status = isocloud::bench::run_raycast_bench(library, ray_surfaces); });
  std::vector<std::string> formulas = {"gauss(@boy) + 1", "mean(@torus)", "gauss(gauss(@sphere) - 1) - 1"};
  CLI::App* curvature = app.add_subcommand("curvature", "curvature surfaces: compile time per kernel, engine, render");
  curvature->add_option("formulas", formulas, "the formulas to measure");
  curvature->callback([&] { status = isocloud::bench::run_curvature_bench(library, formulas); });
  app.add_subcommand("startup", "start-up, formula to PNG against POV-Ray, and the kernel cache, as users run isocloud")->callback([&] {
    status = isocloud::bench::run_startup_bench();
  });
  app.add_subcommand("compile", "formula text to kernels as formulas grow from 1 KB to 1 MB")->callback([&] {
    status = isocloud::bench::run_compile_bench();
  });
  app.add_subcommand("viewer", "isocloud view's server: a page's first cloud, and a 16x zoom resumed against afresh")->callback([&] {
    status = isocloud::bench::run_viewer_bench(library);
  });
  app.add_subcommand("mesh", "isocloud mesh on the Table III surfaces at depth 8 against marching cubes")->callback([&] {
    status = isocloud::bench::run_mesh_bench(library);
  });
  CLI11_PARSE(app, argc, argv);
  return status;
}
