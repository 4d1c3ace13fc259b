#include "cache_writer.h"

#include <pthread.h>

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <system_error>
#include <thread>

#include "isocloud/codegen/kernel_cache.h"

namespace isocloud::codegen {

namespace {

void run_and_drop_errors(const std::function<void()>& write) {
  try {
    write();
  } catch (...) {
    // An entry that cannot be written is not made: later processes compile again.
  }
}

class CacheWriter {
 public:
  CacheWriter();

  // At exit: the queued writes are done, and the thread joined.
  ~CacheWriter() {
    {
      std::lock_guard lock(mutex_);
      closing_ = true;
    }
    queued_->notify_all();
    if (thread_) thread_->join();
  }

  void add(std::function<void()> write) {
    {
      std::unique_lock lock(mutex_);
      try {
        if (!thread_) thread_ = std::make_unique<std::thread>([this] { run(); });
        // Each waiting write holds a temporary file (of the 64 that may be
        // alive at once: temporaries.h), so many compiles in a row wait here
        // for the writes before them, as they did for their own before.
        changed_->wait(lock, [this] { return writes_.size() < max_waiting; });
        writes_.push_back(std::move(write));
        queued_->notify_all();
        return;
      } catch (const std::system_error&) {
        // No thread to be had: the write is done here and now.
      }
    }
    run_and_drop_errors(write);
  }

  void finish() {
    std::unique_lock lock(mutex_);
    changed_->wait(lock, [this] { return writes_.empty() && !writing_; });
  }

  // Around a fork: the mutex is held across it, so that the child's copy is
  // not left locked by a thread the child does not have; the child forgets
  // the parent's thread, writes and condition variables without destroying
  // them (the writes' temporary files are the parent's).
  void before_fork() { mutex_.lock(); }
  void after_fork_in_parent() { mutex_.unlock(); }
  void after_fork_in_child() {
    static_cast<void>(new std::deque<std::function<void()>>(std::move(writes_)));
    writes_.clear();
    static_cast<void>(thread_.release());
    static_cast<void>(queued_.release());
    static_cast<void>(changed_.release());
    queued_ = std::make_unique<std::condition_variable>();
    changed_ = std::make_unique<std::condition_variable>();
    writing_ = false;
    mutex_.unlock();
  }

 private:
  void run() {
    std::unique_lock lock(mutex_);
    for (;;) {
      queued_->wait(lock, [this] { return closing_ || !writes_.empty(); });
      if (writes_.empty()) return;
      std::function<void()> write = std::move(writes_.front());
      writes_.pop_front();
      writing_ = true;
      changed_->notify_all();  // room for a waiting add()
      lock.unlock();
      run_and_drop_errors(write);
      write = nullptr;  // what it holds (a temporary file) goes before finish() returns
      lock.lock();
      writing_ = false;
      changed_->notify_all();
    }
  }

  static constexpr std::size_t max_waiting = 4;
  std::mutex mutex_;
  // A write added; a write taken or done. Made anew in a forked child, whose
  // copies may count the parent's thread as a waiter.
  std::unique_ptr<std::condition_variable> queued_ = std::make_unique<std::condition_variable>(),
                                           changed_ = std::make_unique<std::condition_variable>();
  std::deque<std::function<void()>> writes_;
  bool writing_ = false, closing_ = false;
  std::unique_ptr<std::thread> thread_;
};

CacheWriter& cache_writer() {
  static CacheWriter writer;
  return writer;
}

CacheWriter::CacheWriter() {
  pthread_atfork([] { cache_writer().before_fork(); }, [] { cache_writer().after_fork_in_parent(); },
                 [] { cache_writer().after_fork_in_child(); });
}

}  // namespace

void write_entry_later(std::function<void()> write) { cache_writer().add(std::move(write)); }

void finish_kernel_cache_writes() { cache_writer().finish(); }

}  // namespace isocloud::codegen
