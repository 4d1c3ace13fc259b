// isocloud view [SURFACE]: the surface in the browser, served from a local
// web server until Ctrl-C (docs/viewer.md).
#include <spawn.h>
#include <sys/wait.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <memory>
#include <thread>

#include "command_support.h"
#include "commands.h"
#include "interruption.h"
#include "view_server.h"

extern char** environ;

namespace isocloud::cli {

namespace {

struct ViewOptions {
  ViewerSettings settings;
  bool open = false;
};

// The page in the desktop's browser, where there is one to open it with.
void open_in_browser(const std::string& url) {
  pid_t pid = 0;
  const char* argv[] = {"xdg-open", url.c_str(), nullptr};
  if (posix_spawnp(&pid, "xdg-open", nullptr, nullptr, const_cast<char* const*>(argv), environ) != 0) {
    std::cerr << "isocloud: cannot open a browser (no xdg-open); open " << url << " yourself\n";
    return;
  }
  std::thread([pid] { waitpid(pid, nullptr, 0); }).detach();
}

void run_view(const ViewOptions& o) {
  if (o.settings.depth > o.settings.max_depth)
    throw std::runtime_error("--depth " + std::to_string(o.settings.depth) + " is more than --max-depth " +
                             std::to_string(o.settings.max_depth));
  // The first surface is read now, so that a bad one fails before the server starts.
  parser::SurfaceLibrary library = standard_library();
  if (!loopback(o.settings.host)) library.refuse_files();
  scene::Session check(std::move(library), 1);
  check.load({{"formula", o.settings.surface}, {}});
  ViewServer server(o.settings);
  const int port = server.bind();
  const std::string url = "http://" + (o.settings.host == "0.0.0.0" ? std::string("127.0.0.1") : o.settings.host) + ":" +
                          std::to_string(port) + "/";
  std::cout << "isocloud: serving " << url << std::endl;
  std::cerr << "isocloud: press Ctrl-C to stop\n";
  std::signal(SIGPIPE, SIG_IGN);  // a page closed mid-answer must not end the server
  if (o.open) open_in_browser(url);
  const Interruption interruption;
  std::atomic<bool> served = false;
  // Ctrl-C cancels the running requests and stops the server; stop() is
  // repeated until serve() returns, in case it came before the server listened.
  std::thread watcher([&] {
    while (!served.load()) {
      if (interruption.flag()->load()) server.stop();
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  });
  server.serve();
  served.store(true);
  watcher.join();
  std::cerr << "isocloud: stopped\n";
}

}  // namespace

void add_view_command(CLI::App& app) {
  auto o = std::make_shared<ViewOptions>();
  CLI::App* command = app.add_subcommand("view", "Explore a surface in the browser: a local web server for the viewer page");
  command->add_option("surface", o->settings.surface, "the surface shown first: a name, formula or .surf file (default steiner)");
  command->add_option("--port", o->settings.port, "the port to listen on (0: any free one; default 8080)")->check(CLI::Range(0, 65535));
  command->add_option("--host", o->settings.host, "the address to listen on (default 127.0.0.1: this machine only)");
  command->add_flag("--open", o->open, "open the page in the desktop's browser");
  command->add_option("--depth", o->settings.depth, "the depth of the first cloud (default 8)")
      ->check(CLI::Range(runtime::min_plot_depth, runtime::max_plot_depth));
  command->add_option("--max-depth", o->settings.max_depth, "the deepest a request may ask for (default 16)")
      ->check(CLI::Range(runtime::min_plot_depth, runtime::max_plot_depth));
  command->add_option("--max-points", o->settings.max_points, "the point budget of one request (default 8000000)")
      ->check(CLI::Range(std::size_t{1}, runtime::max_point_budget));
  command->callback([o] { run_view(*o); });
}

}  // namespace isocloud::cli
