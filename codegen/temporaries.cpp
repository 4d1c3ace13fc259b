#include "temporaries.h"

#include <fcntl.h>
#include <limits.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <mutex>
#include <random>
#include <stdexcept>
#include <string>

namespace isocloud::codegen {

namespace fs = std::filesystem;

namespace {

// The registry the handler reads: fixed storage, no allocation, so that it is
// async-signal-safe. A slot is Free, Filling (being written, not yet to be
// read) or Live (its path is complete).
enum SlotState : int { Free, Filling, Live };
struct Slot {
  std::atomic<int> state{Free};
  char path[PATH_MAX]{};
};
constexpr int slot_count = 64;
constinit Slot slots[slot_count];  // zero: in .bss, no start-up cost
// The children being run, which the handler kills: a compile's and the cache
// writer's linker may run at once (cache_writer.h).
constexpr int child_count = 8;
constinit std::atomic<pid_t> running_children[child_count];

int take_slot(const std::string& path) {
  if (path.size() >= PATH_MAX) throw std::runtime_error("the path is too long");
  for (int i = 0; i < slot_count; ++i) {
    int expected = Free;
    if (!slots[i].state.compare_exchange_strong(expected, Filling)) continue;
    std::memcpy(slots[i].path, path.c_str(), path.size() + 1);
    slots[i].state.store(Live);
    return i;
  }
  throw std::runtime_error("too many temporary files at once");
}

const char interrupted_note[] = "isocloud: interrupted; nothing written\n";

extern "C" void remove_temporaries_and_die(int signal) {
  const int saved = errno;
  for (std::atomic<pid_t>& running : running_children) {
    if (const pid_t child = running.load(); child > 0) {
      kill(child, SIGKILL);
      waitpid(child, nullptr, 0);
    }
  }
  bool removed = false;
  for (Slot& slot : slots)
    if (slot.state.load() == Live) removed = unlink(slot.path) == 0 || removed;
  if (removed) [[maybe_unused]] const ssize_t ignored = ::write(STDERR_FILENO, interrupted_note, sizeof interrupted_note - 1);
  // The default action, delivered when the handler returns (the signal is blocked until then).
  struct sigaction default_action {};
  default_action.sa_handler = SIG_DFL;
  sigaction(signal, &default_action, nullptr);
  raise(signal);
  errno = saved;
}

constexpr int fatal_signals[] = {SIGINT, SIGTERM, SIGHUP};
// Ignored while writing, so that a write past the size limit (SIGXFSZ) or to
// a pipe whose reader has gone (SIGPIPE) fails as any write does.
constexpr int ignored_signals[] = {SIGXFSZ, SIGPIPE};
std::mutex guard_mutex;
int guard_depth = 0;
struct sigaction saved_actions[std::size(fatal_signals) + std::size(ignored_signals)];  // in that order

void install_guard() {
  struct sigaction ours {};
  ours.sa_handler = remove_temporaries_and_die;
  sigemptyset(&ours.sa_mask);
  for (std::size_t i = 0; i < std::size(fatal_signals); ++i) {
    sigaction(fatal_signals[i], nullptr, &saved_actions[i]);
    if (saved_actions[i].sa_handler == SIG_DFL) sigaction(fatal_signals[i], &ours, nullptr);
  }
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  for (std::size_t i = 0; i < std::size(ignored_signals); ++i)
    sigaction(ignored_signals[i], &ignore, &saved_actions[std::size(fatal_signals) + i]);
}

void remove_guard() {
  for (std::size_t i = 0; i < std::size(fatal_signals); ++i)
    if (saved_actions[i].sa_handler == SIG_DFL) sigaction(fatal_signals[i], &saved_actions[i], nullptr);
  for (std::size_t i = 0; i < std::size(ignored_signals); ++i)
    sigaction(ignored_signals[i], &saved_actions[std::size(fatal_signals) + i], nullptr);
}

std::string unique_word() {
  static std::atomic<unsigned> counter{0};
  thread_local std::mt19937_64 random{std::random_device{}()};
  return std::to_string(getpid()) + "-" + std::to_string(counter.fetch_add(1)) + "-" + std::to_string(random() % 1000000);
}

}  // namespace

TemporaryFile::TemporaryFile(const fs::path& folder, std::string_view stem, std::string_view extension) {
  const fs::path absolute_folder = fs::absolute(folder);
  for (int attempt = 0; fd_ < 0; ++attempt) {
    path_ = absolute_folder / ("." + std::string(stem) + "." + unique_word() + ".tmp" + std::string(extension));
    // Registered before the file exists: a signal that came between the two
    // would otherwise leave the file behind (any thread may take it).
    slot_ = take_slot(path_.string());
    fd_ = open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ < 0) {
      const int error = errno;
      slots[slot_].state.store(Free);
      slot_ = -1;
      if (error != EEXIST || attempt == 100) throw std::runtime_error(std::strerror(error));
    }
  }
}

TemporaryFile::~TemporaryFile() {
  if (fd_ >= 0) ::close(fd_);
  if (slot_ < 0) return;
  unlink(path_.c_str());
  slots[slot_].state.store(Free);
}

void TemporaryFile::close() {
  if (fd_ < 0) return;
  const int result = ::close(fd_);
  fd_ = -1;
  if (result != 0 && errno != EINTR) throw std::runtime_error(std::strerror(errno));
}

void TemporaryFile::release() {
  if (slot_ >= 0) slots[slot_].state.store(Free);
  slot_ = -1;
}

SignalGuard::SignalGuard() {
  const std::lock_guard lock(guard_mutex);
  if (guard_depth++ == 0) install_guard();
}

SignalGuard::~SignalGuard() {
  const std::lock_guard lock(guard_mutex);
  if (--guard_depth == 0) remove_guard();
}

void set_running_child(pid_t child) {
  for (std::atomic<pid_t>& running : running_children) {
    pid_t none = 0;
    if (running.compare_exchange_strong(none, child)) return;
  }
}

void clear_running_child(pid_t child) {
  for (std::atomic<pid_t>& running : running_children) {
    pid_t mine = child;
    if (running.compare_exchange_strong(mine, 0)) return;
  }
}

int write_all(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return errno;
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
  return 0;
}

}  // namespace isocloud::codegen
