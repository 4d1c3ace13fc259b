#include "isocloud/runtime/large_allocator.h"

#include <sys/mman.h>

#include <cstdlib>
#include <mutex>
#include <vector>

namespace isocloud::runtime {

namespace {

constexpr std::size_t huge_page = std::size_t{2} << 20;
constexpr std::size_t large = 4 * huge_page;  // smaller blocks come from operator new

// Freed large blocks, kept mapped for the next block of the same size: a
// session that plots again (the REPL, the viewer, a benchmark's runs) then
// writes to pages the host has already backed, which on this project's
// virtual machines cost as much as the engine on surfaces with many points
// (cloud_assembly.h). Their pages are handed back lazily (MADV_FREE), so
// the kernel reclaims them under memory pressure; the count is bounded.
class FreedBlocks {
 public:
  FreedBlocks() { blocks_.reserve(max_blocks); }

  void* take(std::size_t bytes) {
    std::lock_guard lock(mutex_);
    for (auto it = blocks_.begin(); it != blocks_.end(); ++it) {
      if (it->bytes != bytes) continue;
      void* block = it->block;
      blocks_.erase(it);
      return block;
    }
    return nullptr;
  }

  void keep(void* block, std::size_t bytes) noexcept {
    madvise(block, bytes, MADV_FREE);  // advice only: its failure changes nothing
    std::lock_guard lock(mutex_);
    if (blocks_.size() == max_blocks) {
      std::free(blocks_.front().block);
      blocks_.erase(blocks_.begin());
    }
    blocks_.push_back({block, bytes});
  }

 private:
  struct Block {
    void* block;
    std::size_t bytes;
  };
  static constexpr std::size_t max_blocks = 8;
  std::mutex mutex_;
  std::vector<Block> blocks_;  // oldest first; reserved, so keep() does not allocate
};

FreedBlocks& freed_blocks() {
  static FreedBlocks* blocks = new FreedBlocks;  // never destroyed: blocks may be freed during exit
  return *blocks;
}

std::size_t rounded_to_huge_pages(std::size_t bytes) { return (bytes + huge_page - 1) / huge_page * huge_page; }

}  // namespace

void* allocate_large(std::size_t bytes) {
  if (bytes < large) return ::operator new(bytes);
  const std::size_t rounded = rounded_to_huge_pages(bytes);
  if (void* block = freed_blocks().take(rounded)) return block;
  void* block = std::aligned_alloc(huge_page, rounded);
  if (block == nullptr) throw std::bad_alloc();
  madvise(block, rounded, MADV_HUGEPAGE);  // advice only: its failure changes nothing
  return block;
}

void free_large(void* block, std::size_t bytes) noexcept {
  if (bytes < large) {
    ::operator delete(block);
  } else {
    freed_blocks().keep(block, rounded_to_huge_pages(bytes));
  }
}

}  // namespace isocloud::runtime
