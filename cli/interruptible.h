// Long stages of a session as the commands run them: a progress bar on a
// terminal, and Ctrl-C as a request to stop.
#pragma once

#include <string>
#include <utility>

#include "interruption.h"
#include "isocloud/scene/session.h"

namespace isocloud::cli {

// Runs work(session) with Ctrl-C stopping it; a stop throws
// std::runtime_error("interrupted; " + on_interrupt), and so does a Ctrl-C
// that came as the work finished (its result is not used).
template <class Work>
decltype(auto) interruptible(scene::Session& session, const std::string& on_interrupt, Work&& work) {
  const Interruption interruption;
  session.set_cancel_flag(interruption.flag());
  session.set_progress(stage_progress_bar());
  struct Reset {
    scene::Session& s;
    ~Reset() {
      finish_progress();
      s.set_cancel_flag(nullptr);
      s.set_progress({});
    }
  } reset{session};
  try {
    decltype(auto) result = std::forward<Work>(work)(session);
    if (interruption.flag()->load()) throw scene::Cancelled();
    return result;
  } catch (const scene::Cancelled&) {
    throw std::runtime_error("interrupted; " + on_interrupt);
  }
}

}  // namespace isocloud::cli
