// isocloud-bench: prints benchmark tables; see docs/benchmarks.md.
#include <CLI/CLI.hpp>

#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{"isocloud-bench: measured tables for isocloud's targets"};
  app.require_subcommand(1);
  const isocloud::parser::SurfaceLibrary library({ISOCLOUD_SOURCE_SURFACES});
  int status = 0;
  app.add_subcommand("ir", "parse, differentiate and print every library surface")->callback([&] {
    status = isocloud::bench::run_ir_bench(library);
  });
  CLI11_PARSE(app, argc, argv);
  return status;
}
