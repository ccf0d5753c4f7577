#include "model/huge_allocator.hpp"

#include <sys/mman.h>

#include <cstdlib>

namespace sm::model {

namespace {
constexpr std::size_t kHugePage = std::size_t{2} << 20;
// Below this, huge pages would waste more memory than first-touch costs.
constexpr std::size_t kHugeThreshold = std::size_t{4} << 20;
}  // namespace

void* huge_allocate(std::size_t bytes) {
  if (bytes < kHugeThreshold) {
    void* p = std::malloc(bytes == 0 ? 1 : bytes);
    if (!p) throw std::bad_alloc();
    return p;
  }
  const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  void* p = std::aligned_alloc(kHugePage, rounded);
  if (!p) throw std::bad_alloc();
  madvise(p, rounded, MADV_HUGEPAGE);  // advisory: failure only costs speed
  return p;
}

void huge_deallocate(void* p, std::size_t) noexcept { std::free(p); }

}  // namespace sm::model
