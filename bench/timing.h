// Wall-clock timing for the benchmark tables: the median of repeated runs.
#pragma once

#include <algorithm>
#include <chrono>
#include <vector>

namespace isocloud::bench {

// The median of some figures (not none).
inline double median(std::vector<double> figures) {
  std::sort(figures.begin(), figures.end());
  return figures[figures.size() / 2];
}

// Median seconds of `runs` calls of `work`.
template <class F>
double median_seconds(int runs, F&& work) {
  std::vector<double> seconds;
  for (int i = 0; i < runs; ++i) {
    const auto start = std::chrono::steady_clock::now();
    work();
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return median(seconds);
}

}  // namespace isocloud::bench
