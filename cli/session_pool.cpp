#include "session_pool.h"

#include "command_support.h"

namespace isocloud::cli {

namespace {

// A session that has served this many different surfaces is replaced by a
// new one when next leased: its graph and compiled kernels only grow (a
// parameter dragged on the page makes a new surface per value).
constexpr int surfaces_per_session = 64;

}  // namespace

struct SessionPool::Entry {
  std::unique_ptr<scene::Session> session = std::make_unique<scene::Session>(standard_library());
  std::string key;
  bool busy = false;
  std::uint64_t last_used = 0;
  int surfaces = 0;
};

SessionPool::SessionPool(std::size_t capacity, std::chrono::milliseconds wait) : capacity_(capacity), wait_(wait) {}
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
  if (entries_.size() < capacity_) return entries_.emplace_back(std::make_unique<Entry>()).get();
  return oldest;
}

SessionPool::Lease SessionPool::lease(const std::string& key) {
  std::unique_lock lock(mutex_);
  Entry* entry = nullptr;
  if (!freed_.wait_for(lock, wait_, [&] { return (entry = idle_entry(key)) != nullptr; }))
    throw ServerBusy("the server is busy: every session is in use; try again");
  if (entry->key != key) {
    entry->key = key;
    if (++entry->surfaces > surfaces_per_session) *entry = Entry{std::make_unique<scene::Session>(standard_library()), key};
  }
  entry->busy = true;
  entry->last_used = ++clock_;
  return Lease(*this, *entry);
}

}  // namespace isocloud::cli
