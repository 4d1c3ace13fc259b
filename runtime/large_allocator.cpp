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
// writes to pages the host has already backed, where fresh ones cost 0.5-1
// GB/s on this project's virtual machines (3% of a repeated Cyclide run).
// Their pages are handed back lazily (MADV_FREE), so the kernel reclaims
// them under memory pressure; a block whose pages cannot be is freed, and
// all are when an allocation fails. The count is bounded.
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
    if (madvise(block, bytes, MADV_FREE) != 0) return std::free(block);
    std::lock_guard lock(mutex_);
    if (blocks_.size() == max_blocks) {
      std::free(blocks_.front().block);
      blocks_.erase(blocks_.begin());
    }
    blocks_.push_back({block, bytes});
  }

  // Gives every kept block back to the system.
  void release() noexcept {
    std::lock_guard lock(mutex_);
    for (const Block& b : blocks_) std::free(b.block);
    blocks_.clear();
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
  if (block == nullptr) {
    freed_blocks().release();  // the kept blocks' address space may be what is missing
    block = std::aligned_alloc(huge_page, rounded);
  }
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
