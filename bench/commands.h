// The tables that isocloud-bench prints, one function per subcommand.
#pragma once

#include <string>
#include <vector>

#include "isocloud/parser/library.h"

namespace isocloud::bench {

int run_ir_bench(const parser::SurfaceLibrary& library);
int run_eval_bench(const parser::SurfaceLibrary& library);
int run_mvf_bench(const parser::SurfaceLibrary& library);
int run_render_bench(const parser::SurfaceLibrary& library);
// `only`: the surfaces to measure (all of the paper's when empty).
int run_tables_bench(const parser::SurfaceLibrary& library, const std::vector<std::string>& only);

// The paper's Table IV: pruning against interval ray casting (`only`: these surfaces).
int run_raycast_bench(const parser::SurfaceLibrary& library, const std::vector<std::string>& only);

// Formula to PNG per formula, with the JIT's compile time per kernel group.
int run_curvature_bench(const parser::SurfaceLibrary& library, const std::vector<std::string>& formulas);

// The program as users run it: start-up, formula to PNG against POV-Ray, compiling with the kernel cache.
int run_startup_bench();

// Formula text to kernels for polynomials from 1 KB to 1 MB.
int run_compile_bench();

// The viewer's server: a page's first cloud and its PLY, and a 16x zoom resumed against run afresh.
int run_viewer_bench(const parser::SurfaceLibrary& library);

// isocloud mesh on the Table III surfaces at depth 8 against scikit-image's marching cubes.
int run_mesh_bench(const parser::SurfaceLibrary& library);

}  // namespace isocloud::bench
