// isocloud render and isocloud repl, run as a user runs them.
#include <doctest/doctest.h>

#include <unistd.h>

#include <filesystem>

#include "support/program.h"

using isocloud::testing::run_isocloud;
using isocloud::testing::run_repl;
using isocloud::testing::TempFolder;

TEST_CASE("render writes the image and a one-line summary") {
  TempFolder dir("render");
  const auto r = run_isocloud("render steiner --depth 6 --size 200x150 --aa 2 --view 40,25 -o " + dir / "s.png");
  REQUIRE(r.status == 0);
  CHECK(r.out.find(" points, engine ") != std::string::npos);
  CHECK(r.out.find(" s, render ") != std::string::npos);
  CHECK(std::filesystem::file_size(dir.path / "s.png") > 1000);
  for (const char* options : {"--color-by gauss --clip 'x + y + z'", "--color-by 'x*y' --orthographic --front red --back '#2040ff'",
                              "--look-from 3,2,1 --clip-box -1,1,-1,1,-1,0 --test interval --no-prune -D r=1.5",
                              "--distance 6 --singular black --background 0.1,0.1,0.1"}) {
    CAPTURE(std::string(options));
    const auto c = run_isocloud("render steiner --depth 6 --size 120 " + std::string(options) + " -o " + dir / "c.exr");
    CHECK(c.status == 0);
    CHECK(c.err.empty());
  }
}

TEST_CASE("render refuses bad requests with a clear message and writes nothing") {
  TempFolder dir("render-bad");
  const std::string out = " -o " + dir / "x.png";
  const struct {
    const char* arguments;
    const char* message;
  } cases[] = {
      {"render sphere --size 0", "--size '0'"},
      {"render sphere --size 10x", "expected W or WxH"},
      {"render sphere --front mauve", "unknown colour 'mauve'"},
      {"render sphere --background 1,nan,1", "unknown colour '1,nan,1'"},
      {"render sphere --size 99999999999", "expected W or WxH"},
      {"render sphere --view 30", "expected AZ,EL"},
      {"render sphere --color-by 'x +* y'", "--color-by:1:"},
      {"render sphere --clip 'sqr(x)'", "did you mean 'sqrt'"},
      {"render sphere --aa 0", "--aa"},
      {"render nosuchsurface", "nosuchsurface"},
      {"render sphere --renderer splats", "--renderer"},
      {"render sphere --distance 0", "--distance '0': must be a positive number"},
      {"render sphere --view 30,20 --look-from 3,2,1", "--view excludes --look-from"},
      {"render sphere --look-at 0,0,0 --frame box", "--look-at excludes --frame"},
      {"render sphere --renderer raycast --eps 0", "--eps"},
      {"render sphere --renderer raycast --eps=-1e-9", "--eps"},
      {"render sphere --renderer raycast --intersect z", "--intersect needs --renderer points"},
  };
  for (const auto& c : cases) {
    CAPTURE(std::string(c.arguments));
    const auto r = run_isocloud(std::string(c.arguments) + " --depth 4" + out);
    CHECK(r.status != 0);
    CHECK(r.err.find(c.message) != std::string::npos);
  }
  // A picture larger than the machine's memory allows is refused before any work (76 bytes a pixel).
  const double memory = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  if (16384.0 * 16384.0 * 76 > 0.75 * memory) {
    const auto huge = run_isocloud("render sphere --depth 4 --size 16384" + out);
    CHECK(huge.status == 1);
    CHECK(huge.err.find("of memory, more than three quarters of this machine's") != std::string::npos);
  }
  const auto unwritable = run_isocloud("render sphere --depth 4 -o /nonexistent/x.png");
  CHECK(unwritable.status != 0);
  CHECK(unwritable.err.find("cannot write '/nonexistent/x.png'") != std::string::npos);
  const auto format = run_isocloud("render sphere --depth 4 -o " + dir / "x.nosuchformat");
  CHECK(format.status != 0);
  CHECK(format.err.find("no image format") != std::string::npos);
  CHECK(std::filesystem::is_empty(dir.path));
}

TEST_CASE("render --renderer raycast ray casts the surface and says what the rays cost") {
  TempFolder dir("raycast");
  const auto r = run_isocloud("render torus --renderer raycast --eps 1e-12 --size 160 --aa 2 --color-by mean -o " + dir / "t.png");
  REQUIRE(r.status == 0);
  CHECK(r.err.empty());
  CHECK(r.out.find(" of 51200 rays hit, ") != std::string::npos);
  CHECK(r.out.find(", ray cast in ") != std::string::npos);
  CHECK(std::filesystem::file_size(dir.path / "t.png") > 1000);
}

TEST_CASE("the REPL, driven from a script, renders twice with a changed view and reuses the cloud") {
  TempFolder dir("repl");
  const std::string script = "surface steiner\n"
                             "set depth 6\n"
                             "set size 160\n"
                             "render " + (dir.path / "a.png").string() + "\n"
                             "bogus command\n"
                             "set depth 99\n"
                             "view 70,35\n"
                             "render " + (dir.path / "b.png").string() + "\n"
                             "set color-by gauss\n"
                             "set look-from 3,2,1\n"
                             "render " + (dir.path / "c.png").string() + "\n"
                             "set color-by none\n"
                             "set look-from none\n"
                             "render " + (dir.path / "d.png").string() + "\n"
                             "show\n"
                             "eval 0.3,0.2,0.1\n"
                             "diff x 0.3,0.2,0.1\n"
                             "surface x^2 + sqr(y)\n"
                             "stats\n"
                             "quit\n";
  const auto r = run_repl(script);
  REQUIRE(r.status == 0);
  const std::size_t first = r.out.find("a.png: "), second = r.out.find("b.png: ");
  REQUIRE(first != std::string::npos);
  REQUIRE(second != std::string::npos);
  CHECK(r.out.find("(engine ", first) < second);
  CHECK(r.out.find("reused the point cloud", second) != std::string::npos);
  for (const char* later : {"c.png: ", "d.png: "}) {
    const std::size_t at = r.out.find(later);
    REQUIRE(at != std::string::npos);
    CHECK(r.out.find("reused the point cloud", at) == r.out.find("(", at) + 1);
  }
  CHECK(r.out.find("error: set color-by") == std::string::npos);  // 'none' is accepted
  CHECK(r.out.find("error: set look-from") == std::string::npos);
  const std::size_t shown = r.out.find("size 160");
  REQUIRE(shown != std::string::npos);
  CHECK(r.out.find("color-by", shown) == std::string::npos);  // switched off again
  CHECK(r.out.find("look-from", shown) == std::string::npos);
  CHECK(r.out.find("unknown command 'bogus'") != std::string::npos);
  CHECK(r.out.find("not in range 2 to 16") != std::string::npos);
  CHECK(r.out.find("f = -0.0011") != std::string::npos);
  CHECK(r.out.find("^~~") != std::string::npos);  // the formula error, with its caret
  CHECK(r.out.find(" points in ") != std::string::npos);  // stats of the cloud kept
  CHECK(std::filesystem::exists(dir.path / "a.png"));
  CHECK(std::filesystem::exists(dir.path / "b.png"));
}
