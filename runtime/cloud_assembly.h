// The cloud put together while the tasks run: each task's points leave its
// worker's arena for the cloud, in task (Morton) order, as soon as every task
// before it has finished. A worker's arena then holds only the points of its
// tasks still waiting for an earlier one, and starts again from its first
// block when none is waiting: the points are written once to memory fresh
// from the kernel (the cloud's) rather than twice (arenas, then the cloud).
// Pages the host has not backed yet cost 0.35-0.7 GB/s on this project's
// virtual machines, which made the copy at the end a fifth of Chmutov 14th's
// engine time (issue 13).
#pragma once

#include <atomic>
#include <cstddef>
#include <memory>
#include <mutex>
#include <vector>

#include "isocloud/runtime/engine.h"
#include "octree_worker.h"

namespace isocloud::runtime {

class CloudAssembly {
 public:
  // Room for `budget` points is reserved in `points`, where the system
  // allows it, so that the cloud is never moved; only the pages its points
  // are written to become memory.
  CloudAssembly(const std::vector<TaskResult>& results, PointList& points, std::size_t budget);

  // Task t has finished: its points, and those of the finished tasks after
  // it, are copied into the cloud if every task before it is there.
  void finish(std::size_t t);
  // Whether task t's points are in the cloud (its arena's room may be reused).
  bool placed(std::size_t t) const { return placed_[t].load(std::memory_order_acquire); }

 private:
  const std::vector<TaskResult>& results_;
  PointList& points_;
  std::mutex mutex_;
  std::vector<bool> finished_;  // under mutex_
  std::size_t next_ = 0;        // the first task not in the cloud, under mutex_
  std::unique_ptr<std::atomic<bool>[]> placed_;
};

}  // namespace isocloud::runtime
