// The local web server of `isocloud view` (docs/viewer.md): the page and
// three.js from the program's own bytes, the library's surfaces as JSON,
// clouds as the PLY `isocloud points` writes (GET /cloud.ply, on a region
// of the box for refinement on zoom) and images as `isocloud render` draws
// them (GET /render.png). Requests run concurrently, each on a leased session.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include "isocloud/runtime/engine.h"

namespace isocloud::cli {

struct ViewerSettings {
  // On an address other than a loopback one, requests may name library
  // surfaces and formulas but no surface files (parser::SurfaceLibrary::refuse_files).
  std::string host = "127.0.0.1";
  int port = 8080;  // 0: any free port
  // Per-request limits: a deeper request is refused (400); a cloud stops at
  // the point budget (partial, X-Isocloud-Stopped: point budget).
  int max_depth = runtime::max_plot_depth;
  std::size_t max_points = 8'000'000;
  std::size_t sessions = 4;             // requests computing at once
  std::string surface = "steiner";      // what the page shows first
  int depth = 8;
};

// Whether `host` is an address of this machine alone (127.x.x.x, ::1, localhost).
bool loopback(const std::string& host);

class ViewServer {
 public:
  explicit ViewServer(ViewerSettings settings);
  ~ViewServer();
  ViewServer(const ViewServer&) = delete;
  ViewServer& operator=(const ViewServer&) = delete;

  // Binds settings.host:port; returns the port bound. Throws std::runtime_error if it cannot.
  int bind();
  // Serves until stop() is called (from another thread).
  void serve();
  // Cancels the running requests, refuses new ones and ends serve() once
  // they have answered; call it again if serve() had not started listening.
  void stop();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace isocloud::cli
