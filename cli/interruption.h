// Long work on a terminal: a progress bar on stderr (only when it is a TTY)
// and Ctrl-C turned into a request to stop, which the engine polls.
#pragma once

#include <atomic>
#include <functional>
#include <string>

#include "isocloud/scene/session.h"

namespace isocloud::cli {

// While alive, SIGINT sets the flag instead of what it did before (killing
// the process, or nothing at the REPL's prompt), which comes back after.
class Interruption {
 public:
  Interruption();
  ~Interruption();
  Interruption(const Interruption&) = delete;
  Interruption& operator=(const Interruption&) = delete;

  const std::atomic<bool>* flag() const;

 private:
  void (*previous_)(int);
};

// A progress callback drawing "subdividing [#####     ] 50%" on stderr when it is
// a terminal, and doing nothing
// otherwise. finish_progress clears the line.
std::function<void(scene::Stage, double)> stage_progress_bar();
void finish_progress();

// Why a run stopped early, as the commands say it; empty when it finished.
std::string stop_reason_text(runtime::StopReason reason);

}  // namespace isocloud::cli
