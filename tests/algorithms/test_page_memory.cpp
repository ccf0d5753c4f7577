// The algorithms' bulk blocks (algorithms/page_memory): mapped apart from the heap, unmapped when
// freed, or kept for the next allocation where a long-lived worker asks for it (DS-16).
#include <doctest/doctest.h>

#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>

#include "algorithms/page_memory.hpp"

using namespace sm;

namespace {

constexpr std::size_t kMiB = std::size_t{1} << 20;

// Whether the page at `p` is mapped (mincore fails with ENOMEM on an unmapped range).
bool mapped(const void* p) {
  unsigned char resident = 0;
  const auto page = reinterpret_cast<std::uintptr_t>(p) & ~static_cast<std::uintptr_t>(::sysconf(_SC_PAGESIZE) - 1);
  return ::mincore(reinterpret_cast<void*>(page), 1, &resident) == 0;
}

}  // namespace

TEST_CASE("DS-16 freed page blocks are unmapped, or kept within a budget and handed out again smallest fit first") {
  algo::keep_freed_pages(0);
  char* a = static_cast<char*>(algo::page_allocate(5 * kMiB));
  CHECK(reinterpret_cast<std::uintptr_t>(a) % (2 * kMiB) == 0);  // aligned for huge pages
  a[0] = 1;
  algo::page_deallocate(a, 5 * kMiB);
  CHECK_FALSE(mapped(a));  // without a budget: back to the kernel at once

  algo::keep_freed_pages(16 * kMiB);
  char* big = static_cast<char*>(algo::page_allocate(8 * kMiB));
  char* small = static_cast<char*>(algo::page_allocate(3 * kMiB));  // 4 MiB mapped
  big[0] = 7;
  algo::page_deallocate(big, 8 * kMiB);
  algo::page_deallocate(small, 3 * kMiB);
  CHECK(mapped(big));
  CHECK(mapped(small));
  // 3 MiB again: the 4 MiB block fits best. 5 MiB: the 8 MiB block, its last 2 MiB unmapped.
  CHECK(algo::page_allocate(3 * kMiB) == small);
  char* again = static_cast<char*>(algo::page_allocate(5 * kMiB));
  CHECK(again == big);
  CHECK(again[0] == 7);  // as it was left: uninitialised memory, as a fresh PageVector's
  CHECK(mapped(big + 5 * kMiB));
  CHECK_FALSE(mapped(big + 6 * kMiB));
  algo::page_deallocate(again, 5 * kMiB);
  algo::page_deallocate(small, 3 * kMiB);

  // Beyond the budget the oldest kept blocks are unmapped; a block larger than it is not kept.
  char* c = static_cast<char*>(algo::page_allocate(12 * kMiB));
  algo::page_deallocate(c, 12 * kMiB);  // kept 6 + 4 + 12 > 16: the oldest, 6 MiB, goes
  CHECK(mapped(c));
  CHECK(mapped(small));
  CHECK_FALSE(mapped(big));
  char* d = static_cast<char*>(algo::page_allocate(20 * kMiB));
  algo::page_deallocate(d, 20 * kMiB);
  CHECK_FALSE(mapped(d));
  // An allocation that failed elsewhere (the worker's new_handler) gives every kept block back.
  CHECK(algo::release_freed_pages());
  CHECK_FALSE(mapped(c));
  CHECK_FALSE(mapped(small));
  CHECK_FALSE(algo::release_freed_pages());  // nothing left to give
  char* e = static_cast<char*>(algo::page_allocate(3 * kMiB));
  algo::page_deallocate(e, 3 * kMiB);
  CHECK(mapped(e));  // the budget still holds
  algo::keep_freed_pages(0);  // and none is kept once the budget is gone
  CHECK_FALSE(mapped(e));
}
