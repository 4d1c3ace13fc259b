// The tables that isocloud-bench prints, one function per subcommand.
#pragma once

#include "isocloud/parser/library.h"

namespace isocloud::bench {

int run_ir_bench(const parser::SurfaceLibrary& library);
int run_eval_bench(const parser::SurfaceLibrary& library);
int run_mvf_bench(const parser::SurfaceLibrary& library);
int run_tables_bench(const parser::SurfaceLibrary& library);

}  // namespace isocloud::bench
