#include "session_pool.h"


namespace isocloud::cli {

namespace {

// A session that has served this many different surfaces is replaced by a
// new one when next leased: its graph and compiled kernels only grow (a
// parameter dragged on the page makes a new surface per value).
constexpr int surfaces_per_session = 64;

}  // namespace

struct SessionPool::Entry {
  explicit Entry(const parser::SurfaceLibrary& library) : session(std::make_unique<scene::Session>(library)) {}
  std::unique_ptr<scene::Session> session;
  std::string key;
  bool busy = false;
  std::uint64_t last_used = 0;
  int surfaces = 0;
};

SessionPool::SessionPool(std::size_t capacity, std::chrono::milliseconds wait, parser::SurfaceLibrary library)
    : library_(std::move(library)), capacity_(capacity), wait_(wait) {}
SessionPool::~SessionPool() = default;

SessionPool::Lease::~Lease() {
  if (!pool_) return;
  {
    const std::lock_guard lock(pool_->mutex_);
    entry_->busy = false;
  }
  pool_->freed_.notify_one();
}

scene::Session& SessionPool::Lease::session() { return *entry_->session; }

SessionPool::Entry* SessionPool::idle_entry(const std::string& key) {
  Entry* oldest = nullptr;
  for (const auto& entry : entries_) {
    if (entry->busy) continue;
    if (entry->key == key) return entry.get();
    if (!oldest || entry->last_used < oldest->last_used) oldest = entry.get();
  }
  if (entries_.size() < capacity_)
    return entries_.emplace_back(std::make_unique<Entry>(library_)).get();
  return oldest;
}

SessionPool::Lease SessionPool::lease(const std::string& key, const std::atomic<bool>* cancel) {
  std::unique_lock lock(mutex_);
  Entry* entry = nullptr;
  const auto give_up = std::chrono::steady_clock::now() + wait_;
  // Woken by a freed session, and every 50 ms to see whether the request was cancelled.
  while (!(entry = idle_entry(key))) {
    if (cancel && cancel->load()) throw scene::Cancelled();
    if (std::chrono::steady_clock::now() > give_up) throw ServerBusy("the server is busy: every session is in use; try again");
    freed_.wait_for(lock, std::chrono::milliseconds(50));
  }
  entry->busy = true;
  entry->last_used = ++clock_;
  const bool renew = entry->key != key && ++entry->surfaces > surfaces_per_session;
  entry->key = key;
  lock.unlock();
  // A worn session is replaced outside the lock: building one and tearing the old one down take a while.
  if (renew) {
    entry->session = std::make_unique<scene::Session>(library_);
    entry->surfaces = 0;
  }
  return Lease(*this, *entry);
}

}  // namespace isocloud::cli
