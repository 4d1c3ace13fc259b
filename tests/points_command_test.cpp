// isocloud points: the engine from the command line.
#include <doctest/doctest.h>

#include <cstring>
#include <filesystem>

#include "support/program.h"

using isocloud::testing::read_file;
using isocloud::testing::run_isocloud;
using isocloud::testing::TempFolder;

namespace {

// The unquoted path of a file in the folder.
std::string file(const TempFolder& dir, const std::string& name) { return (dir.path / name).string(); }

}  // namespace

TEST_CASE("points writes a binary PLY cloud and JSON statistics") {
  TempFolder dir("points");
  const auto r = run_isocloud("points sphere --depth 6 -o " + dir / "s.ply" + " --stats " + dir / "s.json");
  REQUIRE(r.status == 0);
  const std::string ply = read_file(file(dir, "s.ply"));
  REQUIRE(ply.starts_with("ply\nformat binary_little_endian 1.0\n"));
  const std::size_t count_at = ply.find("element vertex ") + 15;
  const long count = std::stol(ply.substr(count_at));
  const std::size_t body = ply.find("end_header\n") + 11;
  CHECK(count > 1000);
  // 6 floats and 4 bytes per point: flags, depth, kind, object
  CHECK(ply.size() - body == static_cast<std::size_t>(count) * 28);
  CHECK(ply.find("property uchar depth\nproperty uchar kind\nproperty uchar object\n") != std::string::npos);
  CHECK(ply[body + 25] == 6);  // the first point's depth
  const std::string stats = read_file(file(dir, "s.json"));
  for (const char* key : {"\"points\"", "\"seconds\"", "\"depths\"", "\"nodes\"", "\"interval_evaluations\"",
                          "\"excluded_by_parent\"", "\"point_evaluations\""})
    CHECK(stats.find(key) != std::string::npos);
}

TEST_CASE("points --color-by writes the field at every point, and the records start 4-byte aligned") {
  TempFolder dir("points");
  // A sphere of radius 1.5: Gaussian curvature 1/r^2 everywhere.
  const auto r = run_isocloud("points 'x^2+y^2+z^2-2.25' --box -2,2 --depth 6 --color-by gauss -o " + dir / "k.ply");
  REQUIRE(r.status == 0);
  const std::string ply = read_file(file(dir, "k.ply"));
  const std::size_t body = ply.find("end_header\n") + 11;
  CHECK(body % 4 == 0);
  CHECK(ply.find("property uchar object\nproperty float field\nend_header\n") != std::string::npos);
  const std::size_t count = std::stoul(ply.substr(ply.find("element vertex ") + 15));
  REQUIRE(count > 1000);
  REQUIRE(ply.size() - body == count * 32);
  for (std::size_t i = 0; i < count; i += 97) {
    float k = 0;
    std::memcpy(&k, ply.data() + body + 32 * i + 28, sizeof k);
    CHECK(k == doctest::Approx(1 / 2.25).epsilon(0.02));
  }
}

TEST_CASE("points --region and --half-space give the whole box's points of the nodes meeting them") {
  TempFolder dir("points");
  REQUIRE(run_isocloud("points steiner --depth 7 --region 0,1,0,1,-1,1 -o " + dir / "r.ply").status == 0);
  REQUIRE(run_isocloud("points steiner --depth 7 --half-space 1,0,0,0 --half-space 0,2,0,0 -o " + dir / "h.ply").status == 0);
  REQUIRE(run_isocloud("points steiner --depth 7 -o " + dir / "w.ply").status == 0);
  const std::string region = read_file(file(dir, "r.ply")), half = read_file(file(dir, "h.ply"));
  CHECK(region == half);
  CHECK(region.size() < read_file(file(dir, "w.ply")).size() / 2);
  const auto bad = run_isocloud("points steiner --depth 5 --half-space 1,0,0 -o " + dir / "x.ply");
  CHECK(bad.status != 0);
  CHECK(bad.err.find("NX,NY,NZ,OFFSET") != std::string::npos);
  CHECK(!std::filesystem::exists(dir.path / "x.ply"));
}

TEST_CASE("points --ascii, every exclusion test, and the engine options") {
  TempFolder dir("points");
  for (const char* options : {"--test interval", "--test mvf --no-prune", "--test affine --render-point center",
                              "--closeness distance --threads 1 --box -1,1,-1,1,-0.5,0.5"}) {
    CAPTURE(std::string(options));
    const auto r = run_isocloud("points steiner --depth 5 --ascii " + std::string(options) + " -o " + dir / "s.ply");
    CHECK(r.status == 0);
    CHECK(read_file(file(dir, "s.ply")).starts_with("ply\nformat ascii 1.0\n"));
  }
}

TEST_CASE("points refuses bad requests and writes nothing") {
  TempFolder dir("points");
  const std::string out = " -o " + dir / "x.ply";
  for (const char* bad : {"points sphere --depth 0", "points sphere --depth 17", "points sphere --test box",
                          "points sphere --box 1,0", "points sphere --box 1,2,3", "points nosuchsurface"}) {
    CAPTURE(std::string(bad));
    const auto r = run_isocloud(std::string(bad) + out);
    CHECK(r.status != 0);
    CHECK(!r.err.empty());
  }
  const auto same = run_isocloud("points sphere --depth 4 -o " + dir / "x.ply" + " --stats " + (dir.path / "." / "x.ply").string());
  CHECK(same.status != 0);
  CHECK(same.err.find("-o and --stats name the same file") != std::string::npos);
  CHECK(std::filesystem::is_empty(dir.path));
  const auto r = run_isocloud("points sphere --depth 4 -o /nonexistent/x.ply");
  CHECK(r.status != 0);
  CHECK(r.err.find("cannot write '/nonexistent/x.ply'") != std::string::npos);
}

TEST_CASE("boxes that float coordinates cannot represent at the depth are refused, naming the limit (issue 15, item 6)") {
  TempFolder dir("points");
  const std::pair<const char*, const char*> refused[] = {
      {"--box -1e308,1e308 --depth 4", "the range of the float coordinates"},
      {"--box -2^130,2^130 --depth 4", "the range of the float coordinates"},
      {"--box -2^-160,2^-160 --depth 4", "steps of a float coordinate"},
      {"--box 1000,1000.001 --depth 12", "steps of a float coordinate"}};
  for (const auto& [box, why] : refused) {
    CAPTURE(std::string(box));
    const auto r = run_isocloud(std::string("points sphere ") + box + " -o " + dir / "x.ply");
    CHECK(r.status == 1);
    CHECK(r.err.find(why) != std::string::npos);
  }
  CHECK(std::filesystem::is_empty(dir.path));
  // Far from the origin but coarse enough, and tiny but within float range, are fine.
  CHECK(run_isocloud("points 'x - 1000.5' --box 999,1002 --depth 5 -o " + dir / "far.ply").status == 0);
  CHECK(run_isocloud("points 'x^2+y^2+z^2-1e-60' --box -2e-30,2e-30 --depth 4 -o " + dir / "tiny.ply").status == 0);
}

TEST_CASE("formulas undefined everywhere give no points, through the plotted sign form too (issue 15, item 5)") {
  TempFolder dir("points");
  for (const char* formula : {"0/0", "0/0 + x", "sqrt(-1) + x", "log(-1 - x^2)"}) {
    CAPTURE(std::string(formula));
    const auto r = run_isocloud(std::string("points '") + formula + "' --box -1,1 --depth 4 -o " + dir / "x.ply" +
                                " --stats " + dir / "s.json");
    CHECK(r.status == 0);
    CHECK(read_file(dir.path / "s.json").find("\"points\": 0,") != std::string::npos);
  }
}

TEST_CASE("a point budget gives a partial cloud and says so") {
  TempFolder dir("points");
  const auto r = run_isocloud("points sphere --depth 8 --max-points 500 -o " + dir / "s.ply");
  CHECK(r.status == 0);
  CHECK(r.err.find("the point budget was reached (--max-points sets it)") != std::string::npos);
  CHECK(r.err.find("the cloud is partial") != std::string::npos);
  // The default budget is the documented 50 million, and --help says so.
  CHECK(run_isocloud("points --help").out.find("=50000000") != std::string::npos);
}

TEST_CASE("points writes the same cloud with every back end, and refuses an unknown one") {
  TempFolder dir("points");
  const std::string jit = dir / "jit.ply";
  REQUIRE(run_isocloud("points steiner --depth 6 --backend jit -o " + jit).status == 0);
  for (const char* backend : {"interpreter", "emitted-c"}) {
    CAPTURE(std::string(backend));
    const std::string other = dir / (std::string(backend) + ".ply");
    REQUIRE(run_isocloud("points steiner --depth 6 --backend " + std::string(backend) + " -o " + other).status == 0);
    CHECK(read_file(other) == read_file(jit));
  }
  const auto r = run_isocloud("points steiner --backend gpu -o " + dir / "x.ply");
  CHECK(r.status != 0);
  CHECK(r.err.find("--backend") != std::string::npos);
}

TEST_CASE("eval gives the same value and gradient with every back end") {
  const std::string at = " --at 0.3,0.2,0.1 --grad";
  const auto jit = run_isocloud("eval boy" + at);
  REQUIRE(jit.status == 0);
  for (const char* backend : {"interpreter", "emitted-c"}) {
    const auto other = run_isocloud("eval boy" + at + " --backend " + backend);
    CHECK(other.status == 0);
    CHECK(other.out == jit.out);
  }
}
