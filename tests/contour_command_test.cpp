// Contours from the command line: render and points with --contour, the
// REPL's set and show, and bad input refused with nothing written.
#include <doctest/doctest.h>

#include <array>
#include <filesystem>
#include <string>

#include "support/program.h"

using isocloud::testing::read_file;
using isocloud::testing::run_isocloud;
using isocloud::testing::TempFolder;

TEST_CASE("render draws several contours, each option applying to the latest --contour") {
  TempFolder dir("contour-render");
  const auto r = run_isocloud("render torus --depth 6 --size 160 --contour gauss --levels 0 --contour-space object --contour 'x*y'"
                              " --every 0.25 --contour-width 3 --contour-color red --contour sphere --aa 2 -o " + dir / "t.png");
  CHECK(r.status == 0);
  CHECK(r.err.empty());
  CHECK(std::filesystem::file_size(dir.path / "t.png") > 1000);
}

TEST_CASE("points adds one Contour point per node and level, after the surface's points") {
  TempFolder dir("contour-points");
  const auto count = [&](const std::string& extra, const std::string& name) {
    const auto r = run_isocloud("points torus --depth 6 " + extra + " -o " + dir / name);
    REQUIRE(r.status == 0);
    const std::string ply = read_file((dir.path / name).string());
    const long n = std::stol(ply.substr(ply.find("element vertex ") + 15));
    const std::size_t body = ply.find("end_header\n") + 11;
    long contours = 0;
    for (long i = 0; i < n; ++i) contours += ply[body + static_cast<std::size_t>(i) * 28 + 26] == 2;
    return std::array<long, 2>{n, contours};
  };
  const auto plain = count("", "plain.ply");
  const auto with = count("--contour z --levels -0.2,0.2 --contour gauss --levels 0", "with.ply");
  CHECK(plain[1] == 0);
  CHECK(with[1] > 100);
  CHECK(with[0] == plain[0] + with[1]);
}

TEST_CASE("bad contour options are refused with a clear message, and nothing is written") {
  TempFolder dir("contour-bad");
  const struct {
    const char* arguments;
    const char* message;
  } cases[] = {
      {"render sphere --contour 'x +* y'", "--contour:1:"},
      {"render sphere --contour z --levels 0.5,abc", "--levels:1:"},
      {"render sphere --levels 0.5", "--levels: give --contour FIELD first"},
      {"render sphere --contour z --every=-1", "--every '-1': must be a positive number"},
      {"render sphere --contour z --contour-space paper", "expected image or object"},
      {"render sphere --contour z --contour-width 0", "--contour-width '0'"},
      {"render sphere --contour z --contour-color mauve", "unknown colour 'mauve'"},
      {"points sphere --contour 'sqr(x)'", "did you mean 'sqrt'"},
      {"render sphere --color-by gauss --color-range=-2", "--color-range '-2': must be a positive number"},
  };
  for (const auto& c : cases) {
    CAPTURE(std::string(c.arguments));
    const auto r = run_isocloud(std::string(c.arguments) + " --depth 4 -o " + dir / "x.png");
    CHECK(r.status != 0);
    CHECK(r.err.find(c.message) != std::string::npos);
  }
  CHECK(std::filesystem::is_empty(dir.path));
}

TEST_CASE("the REPL sets contours as the command does and shows them") {
  TempFolder dir("contour-repl");
  const std::string script = "surface sphere\nset depth 5\nset size 96\nset levels 1\nset contour z\nset levels 0.5,-0.5\n"
                             "set contour-space object\nrender " + (dir.path / "a.png").string() + "\nshow\nset contour none\nshow\n";
  const auto r = isocloud::testing::run_repl(script);
  CHECK(r.status == 0);
  CHECK(r.out.find("--levels: give --contour FIELD first") != std::string::npos);
  CHECK(std::filesystem::exists(dir.path / "a.png"));
  const std::size_t shown = r.out.find("contour z, levels 0.5,-0.5, contour-space object, contour-width 1.5");
  CHECK(shown != std::string::npos);
  CHECK(r.out.find("contour z", shown + 1) == std::string::npos);
}

TEST_CASE("--color-range sets the value the colour map saturates at") {
  TempFolder dir("color-range");
  // On the unit sphere K = 1 everywhere: the default range is 1, a given one is kept.
  const auto plain = run_isocloud("render sphere --color-by gauss --depth 5 --size 64 -o " + dir / "a.png");
  const auto given = run_isocloud("render sphere --color-by gauss --color-range 2.5 --depth 5 --size 64 -o " + dir / "b.png");
  REQUIRE(plain.status == 0);
  REQUIRE(given.status == 0);
  CHECK(plain.out.find("saturates at +-1") != std::string::npos);
  CHECK(given.out.find("saturates at +-2.5") != std::string::npos);
  // A field may name a library surface: @sphere is x^2 + y^2 + z^2 - 1, 0 on the unit sphere.
  const auto named = run_isocloud("render sphere --color-by @sphere --color-range 1 --depth 5 --size 64 -o " + dir / "c.png");
  CHECK(named.status == 0);
  const auto misspelt = run_isocloud("render sphere --color-by @sphre --depth 5 --size 64 -o " + dir / "d.png");
  CHECK(misspelt.status != 0);
  CHECK(misspelt.err.find("--color-by:1:1: error: unknown surface 'sphre'") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir.path / "d.png"));
}
