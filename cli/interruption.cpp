#include "interruption.h"

#include <unistd.h>

#include <csignal>
#include <cstdio>

namespace isocloud::cli {

namespace {

std::atomic<bool> interrupted{false};

extern "C" void on_interrupt(int) { interrupted.store(true); }

}  // namespace

Interruption::Interruption() : previous_(std::signal(SIGINT, on_interrupt)) { interrupted.store(false); }

Interruption::~Interruption() { std::signal(SIGINT, previous_); }

const std::atomic<bool>* Interruption::flag() const { return &interrupted; }

std::function<void(scene::Stage, double)> stage_progress_bar() {
  if (isatty(STDERR_FILENO) == 0) return {};
  return [last = -1, last_stage = scene::Stage::Subdivide](scene::Stage stage, double fraction) mutable {
    const int percent = static_cast<int>(fraction * 100);
    if (percent == last && stage == last_stage) return;
    last = percent;
    last_stage = stage;
    const int filled = percent / 5;
    std::fprintf(stderr, "\r%s [%s%s] %3d%%", stage == scene::Stage::Raycast ? "ray casting" : "subdividing", std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(20 - filled), ' ').c_str(), percent);
    std::fflush(stderr);
  };
}

std::string stop_reason_text(runtime::StopReason reason) {
  switch (reason) {
    case runtime::StopReason::Finished: return "";
    case runtime::StopReason::Cancelled: return "cancelled";
    case runtime::StopReason::PointBudget: return "the point budget was reached (--max-points sets it)";
  }
  return "";
}

void finish_progress() {
  if (isatty(STDERR_FILENO) != 0) std::fprintf(stderr, "\r\033[K");
}

}  // namespace isocloud::cli
