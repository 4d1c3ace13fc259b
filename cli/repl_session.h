// The state of an `isocloud repl` session and its commands. The compiled
// evaluators and the last point cloud are kept, and reused for as long as
// the surface, its parameters and the engine settings stay the same: a new
// view or colour re-renders without re-running the octree.
#pragma once

#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "engine_options.h"
#include "formula_options.h"
#include "isocloud/runtime/engine.h"
#include "isocloud/runtime/surface_functions.h"
#include "render_settings.h"

namespace isocloud::cli {

class ReplSession {
 public:
  explicit ReplSession(std::ostream& out);
  ~ReplSession();

  // Runs one command line. Returns false when the session should end.
  // Throws FormulaError or std::runtime_error for a bad command.
  bool execute(const std::string& line);

 private:
  struct Computed;  // the loaded surface, its evaluators and its cloud

  void set_surface(const std::string& formula);
  void set_parameter(const std::string& assignment);
  void set_option(const std::vector<std::string>& words);
  void render(const std::string& output);
  void write_points(const std::string& output);
  void evaluate(const std::string& point);
  void differentiate(const std::vector<std::string>& words);
  void show() const;
  void print_stats();

  LoadedFormula& surface();
  const runtime::PointCloud& cloud(bool& reused);

  std::ostream& out_;
  FormulaOptions formula_;
  EngineSettings engine_;
  RenderSettings render_;
  std::unique_ptr<Computed> computed_;
};

}  // namespace isocloud::cli
