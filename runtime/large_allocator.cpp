#include "isocloud/runtime/large_allocator.h"

#include <sys/mman.h>

#include <cstdlib>

namespace isocloud::runtime {

namespace {

constexpr std::size_t huge_page = std::size_t{2} << 20;
constexpr std::size_t large = 4 * huge_page;  // smaller blocks come from operator new

}  // namespace

void* allocate_large(std::size_t bytes) {
  if (bytes < large) return ::operator new(bytes);
  const std::size_t rounded = (bytes + huge_page - 1) / huge_page * huge_page;
  void* block = std::aligned_alloc(huge_page, rounded);
  if (block == nullptr) throw std::bad_alloc();
  madvise(block, rounded, MADV_HUGEPAGE);  // advice only: its failure changes nothing
  return block;
}

void free_large(void* block, std::size_t bytes) noexcept {
  if (bytes < large) {
    ::operator delete(block);
  } else {
    std::free(block);
  }
}

}  // namespace isocloud::runtime
