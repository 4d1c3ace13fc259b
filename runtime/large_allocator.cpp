#include "isocloud/runtime/large_allocator.h"

#include <sys/mman.h>

#include <cstdint>
#include <new>

namespace isocloud::runtime {

namespace {

constexpr std::size_t huge_page = std::size_t{2} << 20;
constexpr std::size_t large = 4 * huge_page;  // smaller blocks come from operator new

std::size_t whole_pages(std::size_t bytes) { return (bytes + huge_page - 1) / huge_page * huge_page; }

}  // namespace

// Address space only (MAP_NORESERVE): a page is backed when first written, so
// that a cloud may reserve room for its whole point budget.
void* allocate_large(std::size_t bytes) {
  if (bytes < large) return ::operator new(bytes);
  const std::size_t rounded = whole_pages(bytes);
  void* mapped = mmap(nullptr, rounded + huge_page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (mapped == MAP_FAILED) throw std::bad_alloc();
  // Aligned to a huge page, the mapping's ends beyond it given back.
  const auto start = reinterpret_cast<std::uintptr_t>(mapped);
  const std::uintptr_t aligned = (start + huge_page - 1) / huge_page * huge_page;
  if (aligned > start) munmap(mapped, aligned - start);
  if (const std::uintptr_t end = start + rounded + huge_page; end > aligned + rounded)
    munmap(reinterpret_cast<void*>(aligned + rounded), end - (aligned + rounded));
  void* block = reinterpret_cast<void*>(aligned);
  madvise(block, rounded, MADV_HUGEPAGE);  // advice only: its failure changes nothing
  return block;
}

void free_large(void* block, std::size_t bytes) noexcept {
  if (bytes < large) {
    ::operator delete(block);
  } else {
    munmap(block, whole_pages(bytes));
  }
}

}  // namespace isocloud::runtime
