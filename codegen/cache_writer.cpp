#include "cache_writer.h"

#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

#include "isocloud/codegen/kernel_cache.h"

namespace isocloud::codegen {

namespace {

class CacheWriter {
 public:
  // At exit: the queued writes are done, and the thread joined.
  ~CacheWriter() {
    {
      std::lock_guard lock(mutex_);
      closing_ = true;
    }
    queued_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

  void add(std::function<void()> write) {
    std::lock_guard lock(mutex_);
    writes_.push_back(std::move(write));
    if (!thread_.joinable()) thread_ = std::thread([this] { run(); });
    queued_.notify_all();
  }

  void finish() {
    std::unique_lock lock(mutex_);
    done_.wait(lock, [this] { return writes_.empty() && !writing_; });
  }

 private:
  void run() {
    std::unique_lock lock(mutex_);
    for (;;) {
      queued_.wait(lock, [this] { return closing_ || !writes_.empty(); });
      if (writes_.empty()) return;
      std::function<void()> write = std::move(writes_.front());
      writes_.pop_front();
      writing_ = true;
      lock.unlock();
      try {
        write();
      } catch (...) {
        // A cache entry that cannot be written is not made: later processes compile again.
      }
      lock.lock();
      writing_ = false;
      done_.notify_all();
    }
  }

  std::mutex mutex_;
  std::condition_variable queued_, done_;
  std::deque<std::function<void()>> writes_;
  bool writing_ = false, closing_ = false;
  std::thread thread_;
};

CacheWriter& cache_writer() {
  static CacheWriter writer;
  return writer;
}

}  // namespace

void write_entry_later(std::function<void()> write) { cache_writer().add(std::move(write)); }

void finish_kernel_cache_writes() { cache_writer().finish(); }

}  // namespace isocloud::codegen
