#include "cloud_assembly.h"

#include <algorithm>
#include <new>

namespace isocloud::runtime {

CloudAssembly::CloudAssembly(const std::vector<TaskResult>& results, PointList& points, std::size_t budget)
    : results_(results), points_(points), finished_(results.size(), false),
      placed_(std::make_unique<std::atomic<bool>[]>(results.size())) {
  try {
    points_.reserve(std::min(budget, points_.max_size()));
  } catch (const std::bad_alloc&) {
    // The system would not map that much (a budget beyond its memory, or a
    // limit on address space): the cloud grows as it fills, copied as it does.
  }
}

// The copies are made under the lock, so that growing the cloud (where its
// room could not be reserved) never moves it under another copy; the other
// thread meanwhile goes on computing.
void CloudAssembly::finish(std::size_t t) {
  std::lock_guard lock(mutex_);
  finished_[t] = true;
  for (; next_ < results_.size() && finished_[next_]; ++next_) {
    std::size_t n = 0;
    for (const auto& span : results_[next_].points) n += span.size();
    const std::size_t at = points_.size();
    points_.resize(at + n);
    auto to = points_.begin() + static_cast<std::ptrdiff_t>(at);
    for (const auto& span : results_[next_].points) to = std::copy(span.begin(), span.end(), to);
    placed_[next_].store(true, std::memory_order_release);
  }
}

}  // namespace isocloud::runtime
