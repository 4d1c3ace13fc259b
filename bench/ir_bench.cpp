// isocloud-bench ir: for every library surface, the cost of the front end:
// parsing, differentiation up to the Gaussian curvature, and printing it, with
// the DAG sizes that the compiled evaluators will have to handle.
#include <cstdio>
#include <string>

#include "commands.h"
#include "isocloud/ir/curvature.h"
#include "isocloud/ir/printer.h"
#include "isocloud/ir/tape.h"
#include "isocloud/parser/library.h"
#include "isocloud/parser/surface_file.h"
#include "timing.h"

namespace isocloud::bench {

namespace {

struct Row {
  std::size_t nodes_f = 0, nodes_all = 0, printed_chars = 0;
  double parse_ms = 0, curvature_ms = 0, print_ms = 0;
};

Row measure(const parser::Surface& surface) {
  Row row;
  row.parse_ms = 1e3 * median_seconds(21, [&] {
    ir::Graph g;
    parser::build(surface, g, {});
  });
  ir::Graph g;
  const ir::NodeId f = parser::build(surface, g, {});
  row.nodes_f = ir::reachable(g, std::vector<ir::NodeId>{f}).size();
  row.curvature_ms = 1e3 * median_seconds(21, [&] {
    ir::Graph scratch;
    const ir::NodeId root = parser::build(surface, scratch, {});
    ir::Differentiator d(scratch);
    ir::gaussian_curvature(d, root);
  }) - row.parse_ms;
  ir::Differentiator d(g);
  const ir::NodeId k = ir::gaussian_curvature(d, f);
  std::vector<ir::NodeId> roots = {f, k};
  for (ir::NodeId c : d.gradient(f)) roots.push_back(c);
  for (const auto& r : d.hessian(f)) roots.insert(roots.end(), r.begin(), r.end());
  row.nodes_all = ir::reachable(g, roots).size();
  std::string text;
  row.print_ms = 1e3 * median_seconds(21, [&] { text = ir::to_formula(g, k, " "); });
  row.printed_chars = text.size();
  return row;
}

}  // namespace

int run_ir_bench(const parser::SurfaceLibrary& library) {
  std::printf("Front end per surface (median of 21 runs, one thread)\n");
  std::printf("%-15s %8s %10s %9s %14s %10s %12s\n", "surface", "f nodes", "+grad,H,K", "parse ms", "grad+H+K ms",
              "print K ms", "K chars");
  for (const std::string& name : library.names()) {
    const Row r = measure(parser::read_surface_file(*library.find(name)));
    std::printf("%-15s %8zu %10zu %9.3f %14.3f %10.3f %12zu\n", name.c_str(), r.nodes_f, r.nodes_all, r.parse_ms,
                r.curvature_ms, r.print_ms, r.printed_chars);
  }
  return 0;
}

}  // namespace isocloud::bench
