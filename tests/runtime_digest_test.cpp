// The engine's clouds on fixed inputs, held to digests recorded from the
// engine: speed work must keep the points the same bytes (positions,
// normals and flags, in order), and a change that moves a point fails here.
// Where a change of the points is meant, the note that makes it says why,
// and its digests are recorded again (printed by a failing case).
#include <doctest/doctest.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "isocloud/parser/parser.h"
#include "isocloud/runtime/engine.h"
#include "isocloud/runtime/surface_compiler.h"
#include "support/library.h"

using namespace isocloud;

namespace {

// FNV-1a, 64 bits, over the points' bytes (CloudPoint has no padding).
std::uint64_t digest(const runtime::PointList& points) {
  static_assert(sizeof(runtime::CloudPoint) == 28);
  std::uint64_t h = 0xcbf29ce484222325;
  const auto* bytes = reinterpret_cast<const unsigned char*>(points.data());
  for (std::size_t i = 0; i < points.size() * sizeof(runtime::CloudPoint); ++i) h = (h ^ bytes[i]) * 0x100000001b3;
  return h;
}

struct Case {
  std::string name;  // a library surface, or a formula over [-1, 1]^3
  std::uint64_t points;
  std::uint64_t digest;
};

// The commands' defaults (mvf, pruning, centroids, closeness by value) at a depth.
runtime::EngineOptions options_at(int depth) {
  runtime::EngineOptions options;
  options.depth = depth;
  options.threads = 2;
  return options;
}

// The cloud of a library surface in its box, or of a formula in [-1, 1]^3.
runtime::PointCloud cloud_of(const std::string& name, const runtime::EngineOptions& settings) {
  ir::Graph graph;
  parser::Box box{{-1, -1, -1}, {1, 1, 1}};
  ir::NodeId root = 0;
  if (testing::source_library().find(name)) {
    const testing::LoadedSurface loaded = testing::load_surface(graph, name);
    box = loaded.surface.box;
    root = loaded.root;
  } else {
    root = parser::parse_formula(graph, parser::make_source("digest", name));
  }
  runtime::EngineOptions options = settings;
  options.box = {box.lo, box.hi};
  return runtime::generate(runtime::compile_surface(graph, root, runtime::ExclusionTest::MeanValue), options);
}

// Prints a changed cloud's figures as a line of a case list, to record again
// where the change is meant.
void report_if_changed(const Case& recorded, const runtime::PointList& points) {
  const std::uint64_t d = digest(points);
  if (points.size() == recorded.points && d == recorded.digest) return;
  std::printf("  {\"%s\", %zu, 0x%016llx},\n", recorded.name.c_str(), points.size(), static_cast<unsigned long long>(d));
}

void check_digests(const Case* cases, std::size_t count, const runtime::EngineOptions& options) {
  for (std::size_t i = 0; i < count; ++i) {
    const runtime::PointCloud cloud = cloud_of(cases[i].name, options);
    report_if_changed(cases[i], cloud.points);
    CAPTURE(cases[i].name);
    CHECK(cloud.points.size() == cases[i].points);
    CHECK(digest(cloud.points) == cases[i].digest);
  }
}

}  // namespace

TEST_CASE("the Table III surfaces' clouds at depth 7 keep their recorded digests") {
  static const Case cases[] = {
      {"mitre", 21682, 0xdb96845edb15c985},         {"cyclide", 47993, 0x63884129fac78183},
      {"steiner", 18633, 0x1990a199408b171d},       {"chmutov8", 221936, 0x0e7b7ba94b7db085},
      {"bohemian-star", 32536, 0xcf6e097badd0a9e5}, {"boy", 30053, 0xf8aadf42251f2d06},
      {"chmutov14", 373520, 0xc1c3aefed0339975},
  };
  check_digests(cases, std::size(cases), options_at(7));
}

TEST_CASE("clouds with quandaries, singular curves and domain edges at depth 7 keep their recorded digests") {
  static const Case cases[] = {
      {"whitney", 34937, 0xd7e14fe429f51791},
      {"cone", 57762, 0x24c41ccb07451451},
      {"x*y*z", 49148, 0xe8610cd416125f3d},
      {"(x^2+y^2+z^2)^2-x*y*z", 896, 0xd8c1921037a5bead},
      {"sqrt(x^2+y^2)-0.5+0.2*z^4", 34058, 0xb1b2f40df8f74245},
      {"sqrt(1-x^2-y^2)-z", 38288, 0x616e497de4d0c60d},
  };
  check_digests(cases, std::size(cases), options_at(7));
}

TEST_CASE("without pruning, at node centres and by distance, the clouds keep their recorded digests") {
  const runtime::EngineOptions defaults = options_at(7);
  runtime::EngineOptions no_pruning = defaults, centres = defaults, distance = defaults;
  no_pruning.prune = false;
  centres.render_point = runtime::RenderPoint::Center;
  distance.closeness = runtime::Closeness::Distance;
  static const Case boy_without_pruning[] = {{"boy", 67484, 0x7717fc273b51cb84}};
  static const Case boy_at_centres[] = {{"boy", 30053, 0x0d15d604d2a7395a}};
  // By distance, 8 fewer points than by value (pruning's measure decides them).
  static const Case bohemian_star_by_distance[] = {{"bohemian-star", 32528, 0xe3e655806d481405}};
  check_digests(boy_without_pruning, 1, no_pruning);
  check_digests(boy_at_centres, 1, centres);
  check_digests(bohemian_star_by_distance, 1, distance);
}

TEST_CASE("a curve where two surfaces meet keeps its recorded digest") {
  ir::Graph graph;
  const ir::NodeId sphere = parser::parse_formula(graph, parser::make_source("digest", "x^2+y^2+z^2-0.8"));
  const ir::NodeId plane = parser::parse_formula(graph, parser::make_source("digest", "x+2*y-z-0.3"));
  const runtime::SurfaceFunctions f = runtime::compile_surface(graph, sphere, runtime::ExclusionTest::MeanValue);
  const runtime::SurfaceFunctions g = runtime::compile_surface(graph, plane, runtime::ExclusionTest::MeanValue);
  runtime::EngineOptions options = options_at(8);
  options.box = {{-1, -1, -1}, {1, 1, 1}};
  const runtime::PointCloud cloud = runtime::generate({{f, g}, runtime::ObjectKind::Curve, 0}, options);
  const Case recorded{"curve", 1612, 0x45bd58bf1bed2465};
  report_if_changed(recorded, cloud.points);
  CHECK(cloud.points.size() == recorded.points);
  CHECK(digest(cloud.points) == recorded.digest);
}
