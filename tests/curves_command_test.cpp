// isocloud points and render with --intersect, --only, --show and --explode:
// clouds checked against the known curves and singular sets.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>
#include <sstream>
#include <vector>

#include "support/program.h"

using isocloud::testing::read_file;
using isocloud::testing::run_isocloud;
using isocloud::testing::TempFolder;

namespace {

struct PlyPoint {
  double x, y, z;
  int flags, kind;
};

// The points of an ASCII PLY file as the points command writes it.
std::vector<PlyPoint> read_ascii_ply(const std::filesystem::path& path) {
  std::istringstream in(read_file(path));
  for (std::string line; std::getline(in, line) && line != "end_header";) {
  }
  std::vector<PlyPoint> points;
  double x, y, z, nx, ny, nz;
  int flags, depth, kind, object;
  while (in >> x >> y >> z >> nx >> ny >> nz >> flags >> depth >> kind >> object) points.push_back({x, y, z, flags, kind});
  return points;
}

// A circle in the plane z' = c about the z' axis, radius r, where (x', y', z')
// is (x, y, z) with the axes turned so that z' is `axis`.
struct Circle {
  int axis;  // 0: x, 2: z
  double c, r;
};

// Checks that every point lies within a node diagonal of the circle and
// that the points hit all 360 one-degree bins of its angle.
void check_circle(const std::vector<PlyPoint>& points, const Circle& circle, double node_side) {
  REQUIRE(!points.empty());
  std::set<int> bins;
  double worst = 0;
  for (const PlyPoint& p : points) {
    CHECK(p.kind == 1);
    const double along = circle.axis == 0 ? p.x : p.z;
    const double u = circle.axis == 0 ? p.y : p.x, v = circle.axis == 0 ? p.z : p.y;
    worst = std::max(worst, std::hypot(along - circle.c, std::hypot(u, v) - circle.r));
    bins.insert(static_cast<int>(std::floor((std::atan2(v, u) + std::numbers::pi) * 180 / std::numbers::pi)) % 360);
  }
  CHECK(worst <= std::sqrt(3.0) * node_side);
  CHECK(bins.size() == 360);
}

}  // namespace

TEST_CASE("points --intersect --only curve: two unit spheres 1 apart meet in the circle of radius sqrt(3)/2 at x = 1/2") {
  TempFolder dir("curves");
  const auto r = run_isocloud(R"(points "x^2+y^2+z^2-1" --intersect "(x-1)^2+y^2+z^2-1" --only curve --box -1.5,1.5 )"
                              "--depth 9 --ascii -o " + dir / "c.ply");
  REQUIRE(r.status == 0);
  check_circle(read_ascii_ply(dir.path / "c.ply"), {0, 0.5, std::sqrt(3.0) / 2}, 3.0 / 512);
}

TEST_CASE("points --intersect: a sphere and a cylinder touching along a circle give the whole circle") {
  TempFolder dir("curves");
  // The box is off-centre so that the circle does not run along node faces.
  const auto r = run_isocloud(R"(points "x^2+y^2+z^2-1" --intersect "x^2+y^2-1" --only curve --box -1.3,1.2 )"
                              "--depth 9 --ascii -o " + dir / "t.ply");
  REQUIRE(r.status == 0);
  const std::vector<PlyPoint> points = read_ascii_ply(dir.path / "t.ply");
  check_circle(points, {2, 0, 1}, 2.5 / 512);
  for (const PlyPoint& p : points) CHECK((p.flags & 4) != 0);  // tangent: the gradients are parallel
}

TEST_CASE("points --only singular: the singular set of x*y is the z axis, covered and flagged") {
  TempFolder dir("curves");
  const int depth = 6;
  const double h = 2.0 / 64;
  // Off-centre, so that the axis runs through the nodes rather than along their edges.
  const auto r = run_isocloud("points x*y --box -1.03,0.97 --only singular --depth 6 --ascii -o " + dir / "s.ply");
  REQUIRE(r.status == 0);
  const std::vector<PlyPoint> points = read_ascii_ply(dir.path / "s.ply");
  std::set<long> cells;
  for (const PlyPoint& p : points) {
    CHECK((p.flags & 4) != 0);
    CHECK(p.kind == 0);
    CHECK(std::hypot(p.x, p.y) <= std::sqrt(3.0) * h);
    cells.insert(std::lround(std::floor((p.z + 1.03) / h)));
  }
  CHECK(cells.size() == static_cast<std::size_t>(1 << depth));
  // --only surface is the rest of the surface too, and no curve point
  REQUIRE(run_isocloud("points x*y --box -1.03,0.97 --only surface --depth 6 --ascii -o " + dir / "a.ply").status == 0);
  const std::vector<PlyPoint> all = read_ascii_ply(dir.path / "a.ply");
  CHECK(all.size() > 10 * points.size());
  for (const PlyPoint& p : all) CHECK(p.kind == 0);
}

TEST_CASE("points --show adds the intersecting surface's own points") {
  TempFolder dir("curves");
  REQUIRE(run_isocloud("points sphere --intersect z --show --depth 6 --ascii -o " + dir / "s.ply").status == 0);
  std::size_t on_plane = 0, curve = 0;
  for (const PlyPoint& p : read_ascii_ply(dir.path / "s.ply")) {
    on_plane += p.kind == 0 && std::fabs(p.z) < 0.1 && std::hypot(p.x, p.y) > 1.2;
    curve += p.kind == 1;
  }
  CHECK(on_plane > 100);
  CHECK(curve > 50);
}

TEST_CASE("bad --intersect, --explode and --only requests say why, fail, and write nothing") {
  TempFolder dir("curves");
  struct Bad {
    std::string command, says;
  };
  const std::vector<Bad> bad = {
      {R"(points sphere --intersect "x - 5")", "--intersect 'x - 5' does not meet the box"},
      {R"(render sphere --intersect "x - 5")", "--intersect 'x - 5' does not meet the box"},
      {R"(points sphere --intersect "x +* 2")", "--intersect:1:4"},
      {"render sphere --explode 1", "--explode needs --clip"},
      {"render sphere --intersect x^2+y^2+z^2-1", "is the surface it meets"},
      {"points sphere --only edges", "--only: edges not in {contour,curve,singular,surface}"},
  };
  for (const Bad& b : bad) {
    CAPTURE(b.command);
    const auto r = run_isocloud(b.command + " --depth 5 -o " + dir / "out.ply");
    CHECK(r.status != 0);
    CHECK(r.err.find(b.says) != std::string::npos);
  }
  CHECK(std::filesystem::is_empty(dir.path));
}

TEST_CASE("an --intersect surface that meets the box but not the surface is a warning, and the rest is written") {
  TempFolder dir("curves");
  const auto r = run_isocloud(R"(points sphere --intersect "x^2+y^2+z^2-0.25" --depth 5 -o )" + dir / "s.ply");
  CHECK(r.status == 0);
  CHECK(r.err.find("warning: --intersect 'x^2+y^2+z^2-0.25' does not meet the surface") != std::string::npos);
  CHECK(std::filesystem::exists(dir.path / "s.ply"));
}

TEST_CASE("render --intersect --show --curve-color --explode draws an image") {
  TempFolder dir("curves");
  const auto r = run_isocloud("render torus --intersect y --show --curve-color red --show-front teal --clip z --explode 0.5 "
                              "--depth 6 --size 64 -o " + dir / "t.png");
  CHECK(r.status == 0);
  CHECK(std::filesystem::exists(dir.path / "t.png"));
}

TEST_CASE("the REPL sets and clears intersections, shown surfaces and explosions, and shows them") {
  TempFolder dir("curves-repl");
  const std::string script = "set depth 5\n"
                             "set size 64\n"
                             "set intersect y\n"
                             "set show on\n"
                             "set clip z\n"
                             "set explode 0.5\n"
                             "show\n"
                             "render " + (dir.path / "a.png").string() + "\n"
                             "set explode none\n"
                             "set show off\n"
                             "render " + (dir.path / "b.png").string() + "\n"
                             "set intersect none\n"
                             "show\n"
                             "quit\n";
  const auto r = isocloud::testing::run_repl(script);
  REQUIRE(r.status == 0);
  const std::size_t first = r.out.find("explode 0.5\nintersect y\nshow on\n");
  REQUIRE(first != std::string::npos);
  const std::size_t b = r.out.find("b.png: ");
  REQUIRE(b != std::string::npos);
  CHECK(r.out.find("intersect y", b) == std::string::npos);  // forgotten
  CHECK(r.out.find("error") == std::string::npos);  // the REPL reports errors and goes on
  CHECK(std::filesystem::exists(dir.path / "a.png"));
  CHECK(std::filesystem::exists(dir.path / "b.png"));
}
