#include "algorithms/page_memory.hpp"

#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>

namespace sm::algo {

void* page_allocate(std::size_t bytes) {
  constexpr std::size_t kHuge = std::size_t{2} << 20;
  if (bytes < kHuge) {
    void* p = std::malloc(bytes == 0 ? 1 : bytes);
    if (!p) throw std::bad_alloc();
    return p;
  }
  const std::size_t len = (bytes + kHuge - 1) / kHuge * kHuge;
  void* raw = mmap(nullptr, len + kHuge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) throw std::bad_alloc();
  const auto base = reinterpret_cast<std::uintptr_t>(raw);
  const auto aligned = (base + kHuge - 1) & ~(kHuge - 1);
  if (aligned > base) munmap(raw, aligned - base);
  if (base + kHuge > aligned) munmap(reinterpret_cast<void*>(aligned + len), base + kHuge - aligned);
  madvise(reinterpret_cast<void*>(aligned), len, MADV_HUGEPAGE);  // advisory: failure costs speed only
  return reinterpret_cast<void*>(aligned);
}

void page_deallocate(void* p, std::size_t bytes) noexcept {
  constexpr std::size_t kHuge = std::size_t{2} << 20;
  if (!p) return;
  if (bytes < kHuge)
    std::free(p);
  else
    munmap(p, (bytes + kHuge - 1) / kHuge * kHuge);
}

void advise_huge_pages(void* p, std::size_t bytes) {
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  if (bytes < 2 * kHuge) return;
  const auto begin = (reinterpret_cast<std::uintptr_t>(p) + kHuge - 1) & ~(kHuge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kHuge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

}  // namespace sm::algo
