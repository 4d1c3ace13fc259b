// Wall-clock timing for the benchmark tables: the median of repeated runs.
#pragma once

#include <algorithm>
#include <chrono>
#include <vector>

namespace isocloud::bench {

// Median seconds of `runs` calls of `work`.
template <class F>
double median_seconds(int runs, F&& work) {
  std::vector<double> seconds;
  for (int i = 0; i < runs; ++i) {
    const auto start = std::chrono::steady_clock::now();
    work();
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(seconds.begin(), seconds.end());
  return seconds[seconds.size() / 2];
}

}  // namespace isocloud::bench
