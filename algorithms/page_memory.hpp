#pragma once
// Memory for the algorithms' bulk arrays (the algorithms' side of model/huge_allocator, which
// algorithms/ may not include): huge-page-advised blocks straight from the kernel, and advice
// for arrays allocated elsewhere.

#include <cstddef>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace sm::algo {

// Bulk scratch and edge arrays come straight from the kernel: 2 MiB-aligned with transparent huge
// pages advised (the first touch of fresh pages is what large passes pay for, DESIGN.md), and
// unmapped when freed, so that a phase's temporaries leave the resident set before the next
// phase (glibc keeps freed heap blocks mapped once its mmap threshold has grown). Small blocks
// use malloc.
void* page_allocate(std::size_t bytes);
void page_deallocate(void* p, std::size_t bytes) noexcept;

// From now on, keep up to `budget_bytes` of freed blocks mapped (the oldest unmapped beyond it)
// and hand them out again, smallest fit first: for a process that runs the same work over and
// over (a dataset worker, spec/dataset.md DS-16), where every fresh block costs its pages'
// faults and zeroing again (a tenth of a 100k-vertex task's CPU time). 0, the default: none.
// A block handed out again holds what it held: a PageVector is uninitialised anyway.
void keep_freed_pages(std::size_t budget_bytes);
// Unmaps every kept block now (an allocation elsewhere has failed); whether there were any.
bool release_freed_pages();

// Elements are default-initialised: a vector of n trivial elements is not zeroed.
template <typename T>
struct PageAllocator {
  using value_type = T;
  PageAllocator() = default;
  template <typename U>
  PageAllocator(const PageAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    return static_cast<T*>(page_allocate(n * sizeof(T)));
  }
  void deallocate(T* p, std::size_t n) noexcept { page_deallocate(p, n * sizeof(T)); }
  template <typename U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  template <typename U>
  bool operator==(const PageAllocator<U>&) const noexcept { return true; }
};
template <typename T>
using PageVector = std::vector<T, PageAllocator<T>>;

// Advises transparent huge pages for the whole 2 MiB pages inside [p, p + bytes): the first
// touch of large fresh outputs is what allocating them costs.
void advise_huge_pages(void* p, std::size_t bytes);

}  // namespace sm::algo
