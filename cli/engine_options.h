// The engine's options as the commands that run it (points, render, the
// REPL) take them.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "isocloud/parser/surface.h"
#include "isocloud/runtime/engine.h"

namespace isocloud::cli {

struct EngineSettings {
  int depth = 9;
  std::string box;  // empty: the surface's
  std::string test = "mvf";
  bool no_prune = false;
  std::string render_point = "centroid";
  std::string closeness = "value";
  int threads = 0;
  std::size_t max_points = runtime::default_point_budget;

  void add_to(CLI::App& command);
  bool operator==(const EngineSettings&) const = default;
};

// The box option, or else the surface's box; throws FormulaError for a bad box.
runtime::Box engine_box(const std::string& option, const parser::Box& surface_box);

runtime::EngineOptions engine_options(const EngineSettings& settings, const parser::Box& surface_box);

// Why a run stopped early, as the commands say it; empty when it finished.
std::string stop_reason_text(runtime::StopReason reason);

// Runs the engine with a progress bar on a terminal and Ctrl-C as a request
// to stop, which throws std::runtime_error("interrupted; " + on_interrupt).
runtime::PointCloud run_engine(const runtime::SurfaceFunctions& surface, runtime::EngineOptions options,
                               const std::string& on_interrupt);

}  // namespace isocloud::cli
