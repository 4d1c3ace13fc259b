// The viewer's HTTP interface (docs/viewer.md), against `isocloud view` run
// as a user runs it: the same PLY as `isocloud points`, regions, errors,
// limits, concurrent and cancelled requests.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstring>
#include <future>
#include <thread>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/program.h"
#include "support/view_server.h"

using isocloud::testing::run_isocloud;
using isocloud::testing::TempFolder;
using isocloud::testing::ViewServerProcess;

namespace {

struct PlyPoint {
  std::array<float, 3> position;
  unsigned char depth;
};

// The points of a binary PLY as isocloud writes it (28-byte records).
std::vector<PlyPoint> ply_points(const std::string& ply) {
  const std::size_t end = ply.find("end_header\n");
  REQUIRE(end != std::string::npos);
  const std::size_t count_at = ply.find("element vertex ");
  const std::size_t count = std::stoul(ply.substr(count_at + 15));
  const std::size_t body = end + 11;
  REQUIRE(ply.size() == body + 28 * count);
  std::vector<PlyPoint> points(count);
  for (std::size_t i = 0; i < count; ++i) {
    std::memcpy(points[i].position.data(), ply.data() + body + 28 * i, 12);
    points[i].depth = static_cast<unsigned char>(ply[body + 28 * i + 25]);
  }
  return points;
}

bool inside(const std::array<float, 3>& p, const std::array<double, 6>& b, double margin) {
  for (int a = 0; a < 3; ++a) {
    if (p[a] < b[2 * a] - margin || p[a] > b[2 * a + 1] + margin) return false;
  }
  return true;
}

nlohmann::json body_json(const httplib::Result& r) { return nlohmann::json::parse(r->body); }

}  // namespace

TEST_CASE("GET /cloud.ply answers the bytes isocloud points writes for the same request") {
  const ViewServerProcess server;
  httplib::Client client = server.client();
  const TempFolder folder("view-same");
  struct Case {
    std::string query, arguments;
  };
  const std::vector<Case> cases = {
      {"surface=steiner&depth=7", "steiner --depth 7"},
      {"surface=barth&depth=6&test=interval&p.phi=1.5&prune=0", "barth --depth 6 --test interval -D phi=1.5 --no-prune"},
      {"surface=x%5E2%2By%5E2%2Bz%5E2-1&box=-1.5,1.5&depth=6&region=0,1,0,1,0,1",
       "'x^2+y^2+z^2-1' --box -1.5,1.5 --depth 6 --region 0,1,0,1,0,1"},
      // The whole box first, then a part of it three levels deeper: the server resumes the kept octree.
      {"surface=steiner&depth=6", "steiner --depth 6"},
      {"surface=steiner&depth=9&region=0.1,0.3,-0.2,0.2,0,1&half_space=1,1,0,-0.05",
       "steiner --depth 9 --region 0.1,0.3,-0.2,0.2,0,1 --half-space 1,1,0,-0.05"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.query);
    const httplib::Result r = client.Get("/cloud.ply?" + c.query);
    REQUIRE(r);
    CHECK(r->status == 200);
    REQUIRE(run_isocloud("points " + c.arguments + " -o " + (folder / "c.ply")).status == 0);
    const std::string written = isocloud::testing::read_file(folder.path / "c.ply");
    CHECK(r->body.size() == written.size());
    CHECK(r->body == written);
    CHECK(r->get_header_value("X-Isocloud-Points") == std::to_string(ply_points(written).size()));
  }
}

TEST_CASE("a region at a greater depth is denser there, and holds only points of nodes meeting it") {
  const ViewServerProcess server;
  httplib::Client client = server.client();
  const std::array<double, 6> region = {-0.2, 0.2, -0.2, 0.2, 0.3, 0.7};  // around a piece of Steiner's ray on the z axis
  const httplib::Result base = client.Get("/cloud.ply?surface=steiner&depth=7");
  const httplib::Result fine = client.Get("/cloud.ply?surface=steiner&depth=10&region=-0.2,0.2,-0.2,0.2,0.3,0.7");
  REQUIRE(base);
  REQUIRE(fine);
  REQUIRE(fine->status == 200);
  CHECK(fine->get_header_value("X-Isocloud-Box") == "-1,1,-1,1,-1,1");
  std::size_t coarse_inside = 0;
  for (const PlyPoint& p : ply_points(base->body)) coarse_inside += inside(p.position, region, 0) ? 1 : 0;
  const std::vector<PlyPoint> refined = ply_points(fine->body);
  const double node_diagonal = std::sqrt(3.0) * 2.0 / 1024;
  std::size_t fine_inside = 0;
  for (const PlyPoint& p : refined) {
    CHECK(p.depth == 10);
    CHECK(inside(p.position, region, node_diagonal));
    fine_inside += inside(p.position, region, 0) ? 1 : 0;
  }
  CHECK(coarse_inside > 100);
  // Three levels deeper: surface points grow about 64 times, ray points 8 times.
  CHECK(fine_inside > 20 * coarse_inside);
}

TEST_CASE("bad requests are answered 400 with a JSON message, and the server stays up") {
  const ViewServerProcess server("steiner --max-depth 10");
  httplib::Client client = server.client();
  const auto refused = [&](const std::string& target, const std::string& says) {
    CAPTURE(target);
    const httplib::Result r = client.Get(target);
    REQUIRE(r);
    CHECK(r->status == 400);
    CHECK(r->get_header_value("Content-Type") == "application/json");
    const nlohmann::json j = body_json(r);
    CHECK(j["error"].get<std::string>().find(says) != std::string::npos);
    return j;
  };
  const nlohmann::json formula = refused("/cloud.ply?surface=x%5E2%2B*y&depth=5", "missing operand");
  CHECK(formula["line"] == 1);
  CHECK(formula["column"] == 5);
  CHECK(formula["error"].get<std::string>().find('^') != std::string::npos);
  refused("/cloud.ply?surface=nosuchname(x)&depth=5", "nosuchname");
  refused("/cloud.ply?surface=steiner&depth=11", "more than the server allows (10)");
  refused("/cloud.ply?surface=steiner&depth=deep", "--depth");
  refused("/cloud.ply?surface=steiner&colour=red", "unknown query parameter 'colour'");
  refused("/cloud.ply?surface=steiner&box=1,0", "--box");
  refused("/cloud.ply?surface=steiner&p.nope=1", "nope");
  refused("/cloud.ply?surface=st%zz", "malformed %-escape");
  refused("/cloud.ply?depth=5", "names no surface");
  refused("/api/surface?surface=x%2B", "formula:1:");
  refused("/cloud.ply?surface=x%FF&depth=4", "unexpected character");  // not UTF-8: still a JSON message
  std::string curves;
  for (int k = 0; k < 17; ++k) curves += "&intersect=z-0." + std::to_string(k);
  refused("/cloud.ply?surface=steiner&depth=4" + curves, "at most 16 intersect=");
  // A target beyond the HTTP layer's 8 KB (a long pasted formula) is refused whole, in JSON too.
  const httplib::Result long_target = client.Get("/cloud.ply?surface=" + std::string(9000, 'x') + "&depth=5");
  REQUIRE(long_target);
  CHECK(long_target->status == 414);
  CHECK(body_json(long_target)["error"].get<std::string>().find("414") != std::string::npos);
  const httplib::Result missing = client.Get("/no/such/page");
  REQUIRE(missing);
  CHECK(missing->status == 404);
  const httplib::Result page = client.Get("/");
  REQUIRE(page);
  CHECK(page->status == 200);
  CHECK(page->get_header_value("Content-Type").starts_with("text/html"));
  CHECK(page->body.find("three") != std::string::npos);
}

TEST_CASE("contour levels chosen on a cloud come back in a header, and asking for them gives the same cloud") {
  const ViewServerProcess server;
  httplib::Client client = server.client();
  const httplib::Result chosen = client.Get("/cloud.ply?surface=steiner&depth=6&contour=z");
  REQUIRE(chosen);
  const std::string levels = chosen->get_header_value("X-Isocloud-Levels");
  CHECK(std::count(levels.begin(), levels.end(), ',') == 9);  // ten levels over z's range
  const httplib::Result given = client.Get("/cloud.ply?surface=steiner&depth=6&contour=z&levels=" + levels);
  REQUIRE(given);
  CHECK(given->get_header_value("X-Isocloud-Levels") == levels);
  CHECK(given->body == chosen->body);
}

TEST_CASE("a point budget stops a request with a partial cloud and says so") {
  const ViewServerProcess server("--max-points 5000");
  httplib::Client client = server.client();
  const httplib::Result r = client.Get("/cloud.ply?surface=steiner&depth=8");
  REQUIRE(r);
  CHECK(r->status == 200);
  CHECK(r->get_header_value("X-Isocloud-Stopped") == "point budget");
  CHECK(ply_points(r->body).size() <= 5000 + 64);
}

namespace {

// A request long enough (several seconds on 2 cores) to be still running
// when a quick one has been answered, sent on a thread of its own as
// `seq` 1 of client `slow`: its HTTP status, -1 without an answer.
std::future<int> long_request(const ViewServerProcess& server) {
  return std::async(std::launch::async, [&server] {
    httplib::Client c = server.client();
    const httplib::Result r = c.Get("/cloud.ply?surface=chmutov14&depth=12&prune=0&client=slow&seq=1");
    return r ? r->status : -1;
  });
}

}  // namespace

TEST_CASE("a second request is answered while the first still runs") {
  const ViewServerProcess server;
  std::future<int> slow = long_request(server);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  httplib::Client client = server.client();
  const httplib::Result quick = client.Get("/cloud.ply?surface=x%5E2%2By%5E2%2Bz%5E2-1&depth=5&box=-1.5,1.5");
  REQUIRE(quick);
  CHECK(quick->status == 200);
  CHECK(slow.wait_for(std::chrono::seconds(0)) == std::future_status::timeout);
  // Then a newer request of the slow one's client cancels it.
  const httplib::Result newer = client.Get("/cloud.ply?surface=steiner&depth=4&client=slow&seq=2");
  REQUIRE(newer);
  CHECK(newer->status == 200);
  CHECK(slow.get() == 409);
}

TEST_CASE("a newer request of the same page cancels its older one, whenever the older started") {
  const ViewServerProcess server;
  std::future<int> older = long_request(server);
  httplib::Client client = server.client();
  const httplib::Result newer = client.Get("/cloud.ply?surface=steiner&depth=5&client=slow&seq=2");
  REQUIRE(newer);
  CHECK(newer->status == 200);
  CHECK(older.get() == 409);
  // A request older than one already started is cancelled at once; another page's is not.
  const httplib::Result stale = client.Get("/cloud.ply?surface=chmutov8&depth=9&client=slow&seq=1");
  REQUIRE(stale);
  CHECK(stale->status == 409);
  CHECK(body_json(stale)["error"].get<std::string>().find("cancelled") != std::string::npos);
  const httplib::Result other = client.Get("/cloud.ply?surface=steiner&depth=5&client=other&seq=1");
  REQUIRE(other);
  CHECK(other->status == 200);
}

TEST_CASE("Ctrl-C stops the server at once, cancelling a running request") {
  ViewServerProcess server;
  std::future<int> running = long_request(server);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  CHECK(server.interrupt() == 0);
  const int status = running.get();
  CHECK((status == 409 || status == -1));
}

TEST_CASE("a server open to other machines reads library surfaces but no files by path") {
  const ViewServerProcess open("--host 0.0.0.0");
  httplib::Client client = open.client();
  for (const std::string surface : {"%2Fetc%2Fpasswd", "examples%2Fsurfaces%2Ftorus.surf", "%40%22examples%2Fsurfaces%2Ftorus.surf%22%2Bz"}) {
    CAPTURE(surface);
    const httplib::Result r = client.Get("/cloud.ply?depth=4&surface=" + surface);
    REQUIRE(r);
    CHECK(r->status == 400);
    CHECK(body_json(r)["error"].get<std::string>().find("surface files are not read here") != std::string::npos);
  }
  const httplib::Result named = client.Get("/cloud.ply?depth=4&surface=torus");
  REQUIRE(named);
  CHECK(named->status == 200);
  // On this machine's address alone, the files a user names are read.
  const ViewServerProcess local;
  httplib::Client here = local.client();
  const httplib::Result file = here.Get("/cloud.ply?depth=4&surface=" + std::string(ISOCLOUD_SOURCE_SURFACES) + "%2Ftorus.surf");
  REQUIRE(file);
  CHECK(file->status == 200);
}

TEST_CASE("a second server on a port in use is refused") {
  const ViewServerProcess server;
  const std::string port = std::to_string(server.port());
  // `timeout`: were it to start, it would serve until killed.
  const isocloud::testing::CommandResult r =
      isocloud::testing::run_command("timeout 20 " + isocloud::testing::shell_quote(ISOCLOUD_PROGRAM) + " view --port " + port);
  CHECK(r.status == 1);
  CHECK(r.err.find("cannot listen on 127.0.0.1:" + port) != std::string::npos);
  CHECK(r.out.empty());
}

TEST_CASE("the surface list and one surface's description") {
  const ViewServerProcess server("boy");
  httplib::Client client = server.client();
  const httplib::Result list = client.Get("/api/surfaces");
  REQUIRE(list);
  const nlohmann::json j = body_json(list);
  CHECK(j["initial"]["surface"] == "boy");
  bool barth_phi = false;
  for (const nlohmann::json& s : j["surfaces"]) {
    if (s["name"] != "barth") continue;
    REQUIRE(s["parameters"].size() == 1);
    CHECK(s["parameters"][0]["name"] == "phi");
    barth_phi = std::abs(s["parameters"][0]["value"].get<double>() - (1 + std::sqrt(5.0)) / 2) < 1e-12;
  }
  CHECK(barth_phi);
  const httplib::Result one = client.Get("/api/surface?surface=barth&p.phi=2");
  REQUIRE(one);
  const nlohmann::json b = body_json(one);
  CHECK(b["parameters"][0]["value"] == 2.0);
  CHECK(b["formula"].get<std::string>().find("phi") != std::string::npos);
  const httplib::Result typed = client.Get("/api/surface?surface=x%5E2%2By%5E2%2Bz%5E2-9");
  REQUIRE(typed);
  CHECK(body_json(typed)["name"] == "");
}

TEST_CASE("GET /render.png is a PNG of the asked size, within the server's limits, and Ctrl-C stops the server cleanly") {
  ViewServerProcess server;
  httplib::Client client = server.client();
  const httplib::Result r = client.Get("/render.png?surface=steiner&depth=7&width=320&height=240&eye=3,2,1.5&target=0,0,0&fov=40");
  REQUIRE(r);
  CHECK(r->status == 200);
  CHECK(r->get_header_value("Content-Type") == "image/png");
  REQUIRE(r->body.size() > 24);
  CHECK(r->body.substr(1, 3) == "PNG");
  const auto be32 = [&](std::size_t at) {
    const auto* b = reinterpret_cast<const unsigned char*>(r->body.data() + at);
    return (b[0] << 24) | (b[1] << 16) | (b[2] << 8) | b[3];
  };
  CHECK(be32(16) == 320);
  CHECK(be32(20) == 240);
  const httplib::Result huge = client.Get("/render.png?surface=steiner&depth=5&width=4000&height=4000");
  REQUIRE(huge);
  CHECK(huge->status == 400);
  CHECK(body_json(huge)["error"].get<std::string>().find("more than the server draws") != std::string::npos);
  CHECK(server.interrupt() == 0);
}
