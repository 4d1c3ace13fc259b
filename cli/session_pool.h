// The viewer server's sessions: a Session is used by one thread at a time
// and keeps what it compiled and the last clouds, so each request leases
// one, preferably the one that last served the same surfaces (whose
// kernels and kept octree it can reuse).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "isocloud/scene/session.h"

namespace isocloud::cli {

// No session came free in time (HTTP 503).
struct ServerBusy : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class SessionPool {
  struct Entry;

 public:
  // At most `capacity` sessions at once, over `library`; a lease waits at most `wait` for one.
  SessionPool(std::size_t capacity, std::chrono::milliseconds wait, parser::SurfaceLibrary library);
  ~SessionPool();

  class Lease {
   public:
    Lease(SessionPool& pool, Entry& entry) : pool_(&pool), entry_(&entry) {}
    Lease(Lease&& other) noexcept : pool_(other.pool_), entry_(other.entry_) { other.pool_ = nullptr; }
    Lease& operator=(Lease&&) = delete;
    ~Lease();
    scene::Session& session();

   private:
    SessionPool* pool_;
    Entry* entry_;
  };

  // A session for requests on the surfaces `key` names: the idle one that
  // last served `key`, else a new one while fewer than `capacity` exist,
  // else the idle one least recently used. Throws ServerBusy after `wait`,
  // and scene::Cancelled as soon as `cancel` is set while it waits.
  Lease lease(const std::string& key, const std::atomic<bool>* cancel);

 private:
  Entry* idle_entry(const std::string& key);

  parser::SurfaceLibrary library_;
  std::size_t capacity_;
  std::chrono::milliseconds wait_;
  std::mutex mutex_;
  std::condition_variable freed_;
  std::vector<std::unique_ptr<Entry>> entries_;
  std::uint64_t clock_ = 0;
};

}  // namespace isocloud::cli
