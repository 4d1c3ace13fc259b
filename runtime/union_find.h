// Union-find over the indices of a container of parents (a node's twelve
// edges, a group of loose nodes), with path halving. Internal to runtime/.
#pragma once

#include <cstddef>
#include <numeric>
#include <utility>

namespace isocloud::runtime {

template <class Parents>
class UnionFind {
 public:
  // `parents` sized to the indices; each index starts as its own set.
  explicit UnionFind(Parents parents) : parent_(std::move(parents)) { std::iota(parent_.begin(), parent_.end(), 0); }
  std::size_t find(std::size_t i) {
    while (static_cast<std::size_t>(parent_[i]) != i) i = static_cast<std::size_t>(parent_[i] = parent_[static_cast<std::size_t>(parent_[i])]);
    return i;
  }
  void join(std::size_t a, std::size_t b) { parent_[find(a)] = static_cast<typename Parents::value_type>(find(b)); }

 private:
  Parents parent_;
};

}  // namespace isocloud::runtime
