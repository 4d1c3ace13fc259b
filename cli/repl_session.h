// The state of an `isocloud repl` session and its commands: the scene
// values being edited, and a scene::Session that keeps the loaded surfaces,
// compiled evaluators, the last point cloud and image, so that a new view or
// colour re-renders without re-running the octree.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "isocloud/scene/session.h"

namespace isocloud::cli {

class ReplSession {
 public:
  explicit ReplSession(std::ostream& out);

  // Runs one command line. Returns false when the session should end.
  // Throws FormulaError or std::runtime_error for a bad command.
  bool execute(const std::string& line);

 private:
  void set_surface(const std::string& formula);
  void set_parameter(const std::string& assignment);
  void set_option(const std::vector<std::string>& words);
  void render(const std::string& output);
  void write_points(const std::string& output);
  void evaluate(const std::string& point);
  void differentiate(const std::vector<std::string>& words);
  void print_stats();
  const scene::LoadedSurface& surface();

  std::ostream& out_;
  scene::Session session_;
  scene::Scene scene_;
  scene::Run run_;
  scene::View view_;
  int threads_ = 0;  // the session's, as set (0: all cores)
};

}  // namespace isocloud::cli
