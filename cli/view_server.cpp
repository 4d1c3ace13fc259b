#include "view_server.h"

#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "client_requests.h"
#include "command_support.h"
#include "isocloud/parser/surface.h"
#include "isocloud/parser/surface_file.h"
#include "isocloud/render/image.h"
#include "isocloud/runtime/ply_writer.h"
#include "points_request.h"
#include "query_words.h"
#include "scene_options.h"
#include "session_pool.h"
#include "web_assets.h"

namespace isocloud::cli {

bool loopback(const std::string& host) { return host == "localhost" || host == "::1" || host.starts_with("127."); }

namespace {

using nlohmann::json;

// Per-request limits beyond the settings': each surface of a request is a
// compile and an engine run, and each session keeps its last image.
constexpr std::size_t max_curves = 16;
constexpr std::size_t max_image_pixels = 2048 * 2048;
constexpr int max_image_passes = 16;

void answer_json(httplib::Response& res, int status, const json& body) {
  res.status = status;
  // A message may quote bytes of the request that are not UTF-8; they are replaced, not refused.
  res.set_content(body.dump(-1, ' ', false, json::error_handler_t::replace), "application/json");
}

// Every handler answers errors as JSON: 400 for what the request got wrong
// (formulas with their line and column), 409 when a newer request of the
// page cancelled it, 503 when the server cannot take it now.
template <class Handler>
httplib::Server::Handler answered(Handler handler) {
  return [handler](const httplib::Request& req, httplib::Response& res) {
    try {
      handler(req, res);
    } catch (const parser::FormulaError& e) {
      answer_json(res, 400, {{"error", e.what()}, {"line", e.position().line}, {"column", e.position().column}});
    } catch (const scene::Cancelled&) {
      answer_json(res, 409, {{"error", "cancelled: a newer request of this page replaced it"}});
    } catch (const ServerBusy& e) {
      answer_json(res, 503, {{"error", e.what()}});
    } catch (const std::bad_alloc&) {
      answer_json(res, 503, {{"error", "out of memory: ask for a smaller depth, region or point budget"}});
    } catch (const CLI::ParseError& e) {
      answer_json(res, 400, {{"error", e.what()}});
    } catch (const std::exception& e) {
      answer_json(res, 400, {{"error", e.what()}});
    }
  };
}

json box_json(const parser::Box& b) { return json::array({b.lo[0], b.hi[0], b.lo[1], b.hi[1], b.lo[2], b.hi[2]}); }
json box_json(const runtime::Box& b) { return box_json(parser::Box{b.lo, b.hi}); }

json surface_json(const parser::Surface& s, const std::vector<parser::Override>& overrides) {
  json parameters = json::array();
  for (const auto& [name, value] : parser::parameter_values(s, overrides)) {
    parameters.push_back({{"name", name}, {"value", value ? json(*value) : json(nullptr)}});
  }
  return {{"name", s.name},
          {"title", s.title},
          {"description", s.description},
          {"box", box_json(s.box)},
          {"view", {{"azimuth", s.view.azimuth}, {"elevation", s.view.elevation}}},
          {"parameters", parameters}};
}

// The surfaces a request computes, as the key of the session that serves it.
std::string surfaces_key(const scene::Scene& scene) {
  std::string key;
  for (const scene::SurfaceSource& s : scene.surfaces) {
    key += s.formula.text;
    for (const std::string& d : s.defines) key += "\n-D" + d;
    key += "\n\n";
  }
  return key;
}

// Each contour's levels, "c1,c2,...", the contours separated by ';'.
std::string levels_header(const std::vector<std::vector<double>>& levels) {
  std::ostringstream out;
  out.precision(17);
  for (std::size_t k = 0; k < levels.size(); ++k) {
    out << (k == 0 ? "" : ";");
    for (std::size_t i = 0; i < levels[k].size(); ++i) out << (i == 0 ? "" : ",") << levels[k][i];
  }
  return out.str();
}

// The library the requests see: on an address other machines reach, it reads no surface files by path.
parser::SurfaceLibrary library_of(const ViewerSettings& settings) {
  parser::SurfaceLibrary library = standard_library();
  if (!loopback(settings.host)) library.refuse_files();
  return library;
}

std::uint64_t seq_of(const QueryPairs& pairs) {
  const std::string text = query_value(pairs, "seq");
  if (text.empty()) return 0;
  try {
    std::size_t used = 0;
    const unsigned long long seq = std::stoull(text, &used);
    if (used == text.size()) return seq;
  } catch (const std::exception&) {
  }
  throw BadRequest("seq=" + text + ": expected a whole number");
}

// A request as the options of the command it mirrors parse it.
template <class Request, class AddOptions>
Request parsed_request(const QueryPairs& pairs, const QueryNames& names, AddOptions add_options) {
  Request request;
  CLI::App app;
  add_options(app, request);
  std::vector<std::string> words = query_words(pairs, names, {"client", "seq"});
  std::reverse(words.begin(), words.end());  // CLI11 takes them in reverse order
  app.parse(words);
  return request;
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

struct ViewServer::State {
  explicit State(ViewerSettings s)
      : settings(std::move(s)), pool(settings.sessions, std::chrono::seconds(30), library_of(settings)) {}

  void check_limits(const scene::Scene& scene, scene::Run& run) const;
  void check_image_limits(const scene::View& view) const;
  void serve_surfaces(httplib::Response& res) const;
  void serve_surface(const httplib::Request& req, httplib::Response& res);
  void serve_cloud(const httplib::Request& req, httplib::Response& res);
  void serve_image(const httplib::Request& req, httplib::Response& res);
  // work(session) on a leased session, cancelled by a newer request of the same client.
  template <class Work>
  decltype(auto) on_session(const QueryPairs& pairs, const scene::Scene& scene, Work&& work);

  ViewerSettings settings;
  httplib::Server http;
  SessionPool pool;
  ClientRequests clients;
  std::atomic<std::uint64_t> images = 0;  // names the temporary files of rendered images
};

void ViewServer::State::check_limits(const scene::Scene& scene, scene::Run& run) const {
  if (scene.curves.size() > max_curves || scene.contours.size() > max_curves)
    throw BadRequest("at most " + std::to_string(max_curves) + " intersect= and " + std::to_string(max_curves) +
                     " contour= in one request");
  if (run.depth > settings.max_depth)
    throw BadRequest("depth " + std::to_string(run.depth) + " is more than the server allows (" +
                     std::to_string(settings.max_depth) + ")");
  run.max_points = std::min(run.max_points, settings.max_points);
}

void ViewServer::State::check_image_limits(const scene::View& view) const {
  if (static_cast<std::size_t>(view.width) * static_cast<std::size_t>(view.height) > max_image_pixels)
    throw BadRequest("an image of " + std::to_string(view.width) + "x" + std::to_string(view.height) +
                     " pixels is more than the server draws (" + std::to_string(max_image_pixels) + " pixels)");
  if (view.antialias > max_image_passes)
    throw BadRequest("aa=" + std::to_string(view.antialias) + " is more than the server draws (" +
                     std::to_string(max_image_passes) + ")");
}

template <class Work>
decltype(auto) ViewServer::State::on_session(const QueryPairs& pairs, const scene::Scene& scene, Work&& work) {
  // The ticket first: a newer request of the page cancels this one while it waits for a session too.
  const ClientRequests::Ticket ticket = clients.start(query_value(pairs, "client"), seq_of(pairs));
  SessionPool::Lease lease = pool.lease(surfaces_key(scene), ticket.flag());
  scene::Session& session = lease.session();
  session.set_cancel_flag(ticket.flag());
  struct Reset {
    scene::Session& s;
    ~Reset() { s.set_cancel_flag(nullptr); }
  } reset{session};
  return std::forward<Work>(work)(session);
}

void ViewServer::State::serve_surfaces(httplib::Response& res) const {
  const parser::SurfaceLibrary library = standard_library();
  json surfaces = json::array();
  for (const std::string& name : library.names()) {
    try {
      surfaces.push_back(surface_json(parser::read_surface_file(*library.find(name)), {}));
    } catch (const std::exception&) {
      // A surface file that does not read is left out of the list; asking for it gives its error.
    }
  }
  answer_json(res, 200, {{"surfaces", surfaces},
                         {"limits", {{"max_depth", settings.max_depth}, {"max_points", settings.max_points}}},
                         {"initial", {{"surface", settings.surface}, {"depth", settings.depth}}}});
}

void ViewServer::State::serve_surface(const httplib::Request& req, httplib::Response& res) {
  const QueryPairs pairs = query_pairs(req.target);
  scene::SurfaceSource source{{"formula", query_value(pairs, "surface")}, {}};
  std::vector<parser::Override> overrides;
  for (const auto& [name, value] : pairs) {
    if (!name.starts_with("p.")) continue;
    source.defines.push_back(name.substr(2) + "=" + value);
    overrides.push_back(parser::parse_override(source.defines.back()));
  }
  if (source.formula.text.empty()) throw BadRequest("the query names no surface (surface=NAME or a formula)");
  scene::Run run;
  const scene::Scene scene = scene::scene_of(source);
  json answer = on_session(pairs, scene, [&](scene::Session& session) {
    const parser::Surface& s = session.load(source).surface;
    json j = surface_json(s, overrides);
    j["box"] = box_json(session.box_of(scene, run));
    j["formula"] = s.text->text.substr(s.formula.begin, s.formula.end - s.formula.begin);
    return j;
  });
  answer_json(res, 200, answer);
}

void ViewServer::State::serve_cloud(const httplib::Request& req, httplib::Response& res) {
  const QueryPairs pairs = query_pairs(req.target);
  PointsRequest request = parsed_request<PointsRequest>(pairs, cloud_query_names(), add_points_request_options);
  check_limits(request.scene, request.run);
  on_session(pairs, request.scene, [&](scene::Session& session) {
    std::ostringstream notes;
    const PointsAnswer answer = compute_points(session, request, notes);
    res.body = runtime::ply_bytes(answer.points, answer.field);
    res.set_header("Content-Type", "application/octet-stream");
    res.set_header("X-Isocloud-Points", std::to_string(answer.points.size()));
    res.set_header("X-Isocloud-Engine-Ms", std::to_string(1000 * answer.cloud.stats.seconds));
    res.set_header("X-Isocloud-Reused", answer.reused ? "1" : "0");
    res.set_header("X-Isocloud-Box", box_text(answer.box));
    res.set_header("X-Isocloud-Depth", std::to_string(request.run.depth));
    res.set_header("X-Isocloud-Stopped", answer.cloud.stats.stopped == runtime::StopReason::Finished
                                             ? "finished" : "point budget");
    if (request.scene.color_by) res.set_header("X-Isocloud-Field-Range", std::to_string(answer.field_range));
    if (!answer.contour_levels.empty()) res.set_header("X-Isocloud-Levels", levels_header(answer.contour_levels));
    std::string said = notes.str();
    std::replace(said.begin(), said.end(), '\n', ' ');
    if (!said.empty()) res.set_header("X-Isocloud-Notes", said);
  });
}

void ViewServer::State::serve_image(const httplib::Request& req, httplib::Response& res) {
  const QueryPairs pairs = query_pairs(req.target);
  ImageRequest request = parsed_request<ImageRequest>(pairs, image_query_names(), add_image_request_options);
  check_limits(request.scene, request.run);
  check_image_limits(request.view);
  check_scene(request.scene);
  // The image library writes files; the PNG is written to a temporary one and read back.
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
      ("isocloud-view-" + std::to_string(getpid()) + "-" + std::to_string(images++) + ".png");
  on_session(pairs, request.scene, [&](scene::Session& session) {
    const scene::ImageResult result = session.image(request.scene, request.run, request.view);
    render::write_image(result.image, file);
    res.set_header("X-Isocloud-Points", std::to_string(result.cloud.points.size()));
    res.set_header("X-Isocloud-Engine-Ms", std::to_string(1000 * result.cloud.stats.seconds));
  });
  res.body = read_file(file);
  std::error_code ignored;
  std::filesystem::remove(file, ignored);
  res.set_header("Content-Type", "image/png");
}

ViewServer::ViewServer(ViewerSettings settings) : state_(std::make_unique<State>(std::move(settings))) {
  State& s = *state_;
  s.http.new_task_queue = [] { return new httplib::ThreadPool(8); };
  // SO_REUSEADDR alone: cpp-httplib's default adds SO_REUSEPORT, with which a
  // second server on a port in use starts as well and takes half its requests.
  s.http.set_socket_options([](socket_t socket) {
    const int yes = 1;
    setsockopt(socket, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  s.http.set_payload_max_length(64 * 1024);
  // What the HTTP layer refuses itself (a target longer than 8 KB: 414) is answered in JSON too.
  s.http.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return;
    const std::string why = res.status == 414 ? "the request's target is longer than 8 KB" : "the server cannot answer this request";
    answer_json(res, res.status, {{"error", "HTTP " + std::to_string(res.status) + ": " + why}});
  });
  s.http.Get("/api/surfaces", answered([&s](const httplib::Request&, httplib::Response& res) { s.serve_surfaces(res); }));
  s.http.Get("/api/surface", answered([&s](const httplib::Request& req, httplib::Response& res) { s.serve_surface(req, res); }));
  s.http.Get("/cloud.ply", answered([&s](const httplib::Request& req, httplib::Response& res) { s.serve_cloud(req, res); }));
  s.http.Get("/render.png", answered([&s](const httplib::Request& req, httplib::Response& res) { s.serve_image(req, res); }));
  s.http.Get(R"(/.*)", [](const httplib::Request& req, httplib::Response& res) {
    const WebAsset* asset = find_web_asset(req.path);
    if (!asset) return answer_json(res, 404, {{"error", "no such page: " + req.path}});
    res.set_content(asset->begin, static_cast<std::size_t>(asset->end - asset->begin), content_type_of(asset->url));
    res.set_header("Cache-Control", "no-cache");
  });
}

ViewServer::~ViewServer() { stop(); }

int ViewServer::bind() {
  State& s = *state_;
  const int port = s.settings.port == 0 ? s.http.bind_to_any_port(s.settings.host)
                                        : (s.http.bind_to_port(s.settings.host, s.settings.port) ? s.settings.port : -1);
  if (port < 0)
    throw std::runtime_error("cannot listen on " + s.settings.host + ":" + std::to_string(s.settings.port) +
                             " (in use, or not an address of this machine)");
  return port;
}

void ViewServer::serve() { state_->http.listen_after_bind(); }

void ViewServer::stop() {
  state_->clients.cancel_all();
  state_->http.stop();
}

}  // namespace isocloud::cli
