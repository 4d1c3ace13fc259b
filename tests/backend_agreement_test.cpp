// The engine's output with the interpreter and with the JIT: on every
// library surface, the same point cloud. docs/backends.md says why it must
// be the same to the bit (the back ends compute the same numbers), and what
// difference the test would still tolerate.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "isocloud/ir/interpreter.h"
#include "isocloud/runtime/engine.h"
#include "isocloud/runtime/surface_compiler.h"
#include "support/library.h"

using namespace isocloud;

namespace {

using Position = std::array<float, 3>;

std::vector<Position> positions(const runtime::PointCloud& cloud) {
  std::vector<Position> p;
  for (const runtime::CloudPoint& q : cloud.points) p.push_back({q.position[0], q.position[1], q.position[2]});
  std::sort(p.begin(), p.end());
  return p;
}

// The points of one sorted list that the other lacks.
std::vector<Position> missing_from(const std::vector<Position>& a, const std::vector<Position>& b) {
  std::vector<Position> d;
  std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(d));
  return d;
}

// Whether a corner of the plotting node around p has |f| within rounding of
// zero: a node where the back ends could honestly decide differently.
bool near_zero_corner(const ir::Graph& g, ir::NodeId f, const runtime::Box& box, int depth, const Position& p) {
  std::array<double, 3> lo{}, side{};
  for (int a = 0; a < 3; ++a) {
    side[a] = (box.hi[a] - box.lo[a]) / std::ldexp(1.0, depth);
    lo[a] = box.lo[a] + side[a] * std::floor((p[a] - box.lo[a]) / side[a]);
  }
  double smallest = INFINITY, largest = 0;
  for (int corner = 0; corner < 8; ++corner) {
    std::array<double, 3> q{};
    for (int a = 0; a < 3; ++a) q[a] = lo[a] + ((corner >> a) & 1 ? side[a] : 0.0);
    const double v = std::fabs(ir::evaluate(g, f, q[0], q[1], q[2]));
    smallest = std::min(smallest, v);
    largest = std::max(largest, v);
  }
  return smallest <= 1e-9 * std::max(1.0, largest);
}

// The interpreter takes 15 to 25 s on each of these at depth 7 (against 1 to
// 7 s for the JIT, compile time included) and about 20 s on all the others
// together, so they are tests of their own.
const std::vector<std::string> slow_surfaces = {"chmutov8-expanded", "chmutov9", "chmutov14-expanded"};

void check_engine_agreement(const std::string& name) {
  ir::Graph g;
  const testing::LoadedSurface s = testing::load_surface(g, name);
  runtime::EngineOptions options;
  options.box = {s.surface.box.lo, s.surface.box.hi};
  options.depth = 7;
  const auto run = [&](codegen::Backend b) {
    return positions(runtime::generate(runtime::compile_surface(g, s.root, runtime::ExclusionTest::MeanValue, b), options));
  };
  const std::vector<Position> jit = run(codegen::Backend::Jit), interpreted = run(codegen::Backend::Interpreter);
  std::vector<Position> differing = missing_from(jit, interpreted);
  const std::vector<Position> extra = missing_from(interpreted, jit);
  differing.insert(differing.end(), extra.begin(), extra.end());
  MESSAGE(name << ": " << jit.size() << " points, " << differing.size() << " differ");
  CHECK(!jit.empty());
  CHECK_MESSAGE(static_cast<double>(differing.size()) < 1e-3 * static_cast<double>(jit.size()), name);
  for (const Position& p : differing) CHECK_MESSAGE(near_zero_corner(g, s.root, options.box, 7, p), name);
}

}  // namespace

TEST_CASE("the engine finds the same points with the interpreter as with the JIT on library surfaces") {
  for (const std::string& name : testing::source_library().names()) {
    if (std::find(slow_surfaces.begin(), slow_surfaces.end(), name) == slow_surfaces.end()) check_engine_agreement(name);
  }
}

TEST_CASE("the same points with the interpreter as with the JIT on chmutov8-expanded") {
  check_engine_agreement("chmutov8-expanded");
}

TEST_CASE("the same points with the interpreter as with the JIT on chmutov9") { check_engine_agreement("chmutov9"); }

TEST_CASE("the same points with the interpreter as with the JIT on chmutov14-expanded") {
  check_engine_agreement("chmutov14-expanded");
}
