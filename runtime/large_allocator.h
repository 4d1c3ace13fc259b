// An allocator for the engine's point arrays, which reach hundreds of
// megabytes: large blocks are backed by transparent huge pages (one page
// fault per 2 MiB instead of per 4 KiB, which halves the engine's time on
// surfaces with millions of points), and elements are default-initialised,
// so that resizing before a copy does not write the memory twice. A large
// block may be one freed before, so its elements hold whatever they held
// then, or zeros: each must be written before it is read.
#pragma once

#include <cstddef>
#include <new>

namespace isocloud::runtime {

void* allocate_large(std::size_t bytes);
void free_large(void* block, std::size_t bytes) noexcept;

template <class T>
struct LargeAllocator {
  using value_type = T;

  LargeAllocator() = default;
  template <class U>
  explicit LargeAllocator(const LargeAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) { return static_cast<T*>(allocate_large(n * sizeof(T))); }
  void deallocate(T* p, std::size_t n) noexcept { free_large(p, n * sizeof(T)); }

  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    if constexpr (sizeof...(Args) == 0) {
      ::new (static_cast<void*>(p)) U;
    } else {
      ::new (static_cast<void*>(p)) U(static_cast<Args&&>(args)...);
    }
  }

  template <class U>
  bool operator==(const LargeAllocator<U>&) const noexcept { return true; }
};

}  // namespace isocloud::runtime
