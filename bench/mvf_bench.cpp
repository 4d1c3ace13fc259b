// isocloud-bench mvf: how much tighter than plain intervals the mean-value
// form and affine arithmetic are, on boxes of octree depths 6, 9 and 12
// placed on each paper surface.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "commands.h"
#include "isocloud/codegen/affine.h"
#include "isocloud/codegen/compiled.h"
#include "isocloud/ir/interpreter.h"
#include "isocloud/parser/surface_file.h"
#include "paper_surfaces.h"

namespace isocloud::bench {

namespace {

using Point = std::array<double, 3>;

// Points on the surface: bisection between random points of opposite sign.
std::vector<Point> surface_points(ir::Interpreter& f, const parser::Box& box, std::size_t count) {
  std::mt19937 rng(9);
  const auto random_point = [&] {
    Point p{};
    for (int a = 0; a < 3; ++a) p[a] = std::uniform_real_distribution<double>(box.lo[a], box.hi[a])(rng);
    return p;
  };
  std::vector<Point> found;
  for (int attempt = 0; attempt < 1000000 && found.size() < count; ++attempt) {
    Point a = random_point(), b = random_point();
    double fa = f(a[0], a[1], a[2]);
    if (!(fa * f(b[0], b[1], b[2]) < 0)) continue;
    for (int i = 0; i < 60; ++i) {
      Point m{};
      for (int k = 0; k < 3; ++k) m[k] = 0.5 * (a[k] + b[k]);
      const double fm = f(m[0], m[1], m[2]);
      if ((fm < 0) == (fa < 0)) {
        a = m;
        fa = fm;
      } else {
        b = m;
      }
    }
    found.push_back(a);
  }
  return found;
}

double width(isocloud_interval i) { return i.hi - i.lo; }

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

void measure(const std::string& name, const parser::SurfaceLibrary& library) {
  const parser::Surface surface = parser::read_surface_file(*library.find(name));
  ir::Graph g;
  const ir::NodeId f = parser::build(surface, g, {});
  const auto compiled = codegen::compile(g, f);
  ir::Interpreter value(ir::Tape(g, std::vector<ir::NodeId>{f}));
  codegen::AffineEvaluator affine(ir::Tape(g, std::vector<ir::NodeId>{f}));
  const std::vector<Point> on_surface = surface_points(value, surface.box, 2000);
  std::mt19937 rng(10);
  std::uniform_real_distribution<double> offset(0, 1);
  std::printf("%-18s", name.c_str());
  for (int depth : {6, 9, 12}) {
    std::vector<double> mvf_ratio, affine_ratio;
    for (const Point& p : on_surface) {
      isocloud_interval side[3];
      for (int a = 0; a < 3; ++a) {
        const double size = std::ldexp(surface.box.hi[a] - surface.box.lo[a], -depth);
        const double lo = p[a] - offset(rng) * size;
        side[a] = isocloud_iv_make(lo, lo + size);
      }
      const double natural = width(compiled->interval(side[0], side[1], side[2]));
      if (!(natural > 0) || std::isinf(natural)) continue;
      mvf_ratio.push_back(width(compiled->mean_value(side[0], side[1], side[2])) / natural);
      affine_ratio.push_back(width(affine(side[0], side[1], side[2])) / natural);
    }
    std::printf(" | %8.3f %8.3f", median(mvf_ratio), median(affine_ratio));
  }
  std::printf("\n");
}

}  // namespace

int run_mvf_bench(const parser::SurfaceLibrary& library) {
  std::printf("Median width over the natural interval's width, on 2000 boxes on each surface\n");
  std::printf("%-18s | %17s | %17s | %17s\n", "", "depth 6", "depth 9", "depth 12");
  std::printf("%-18s | %8s %8s | %8s %8s | %8s %8s\n", "surface", "MVF", "affine", "MVF", "affine", "MVF", "affine");
  for (const std::string& name : comparison_surfaces()) measure(name, library);
  std::printf("Below 1 is tighter. Boxes are the octree cells of that depth (the box's extent / 2^depth), each\n"
              "holding a point of the surface found by bisection.\n");
  return 0;
}

}  // namespace isocloud::bench
