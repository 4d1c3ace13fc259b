// What `isocloud render` and the REPL share: the render options as typed,
// and the pipeline from a loaded surface and its cloud to an image file.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "formula_options.h"
#include "isocloud/render/renderer.h"
#include "isocloud/runtime/engine.h"

namespace isocloud::cli {

struct RenderSettings {
  std::string size = "1200";  // W or WxH
  std::string view;           // AZ,EL in degrees; empty: the surface's
  std::string look_from;      // X,Y,Z instead of the view
  bool orthographic = false;
  double fov = 30;
  double distance = 0;  // eye to box centre; 0: from the field of view
  int aa = 1;
  std::string color_by;  // gauss, mean or a formula; empty: front and back colours
  std::string clip;      // a formula: keeps where it is <= 0
  std::string clip_box;  // x0,x1,y0,y1,z0,z1 (or x0,x1 for a cube)
  std::string front = "gold", back = "steelblue", singular = "crimson", background = "white";
  double splat = 1;

  void add_to(CLI::App& command);
  // Throws FormulaError or std::runtime_error for a size, view or colour that
  // cannot be used (fields and clipping need the surface, and are checked when rendering).
  void check() const;
};

struct RenderSummary {
  double seconds = 0;  // rendering and writing
  double field_range = 0;  // where --color-by is set
};

// Renders `cloud` of the loaded surface (computed with `engine`) and writes
// it to `output`. Throws FormulaError or std::runtime_error; writes nothing then.
RenderSummary render_to_file(LoadedFormula& surface, const runtime::PointCloud& cloud,
                             const runtime::EngineOptions& engine, const RenderSettings& settings,
                             const std::string& output, int threads);

}  // namespace isocloud::cli
