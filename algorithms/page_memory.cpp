#include "algorithms/page_memory.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <vector>

namespace sm::algo {

namespace {

constexpr std::size_t kHuge = std::size_t{2} << 20;

std::size_t mapped_length(std::size_t bytes) { return (bytes + kHuge - 1) / kHuge * kHuge; }

// Blocks freed while keep_freed_pages() allows it, for the next allocation of their size or less.
struct FreedBlocks {
  struct Block {
    void* p;
    std::size_t length;
  };
  std::mutex mutex;
  std::size_t budget = 0, held = 0;
  std::vector<Block> blocks;  // oldest first

  // The smallest kept block of at least `length`, its tail beyond `length` unmapped.
  void* take(std::size_t length) {
    std::lock_guard lock(mutex);
    auto best = blocks.end();
    for (auto b = blocks.begin(); b != blocks.end(); ++b)
      if (b->length >= length && (best == blocks.end() || b->length < best->length)) best = b;
    if (best == blocks.end()) return nullptr;
    void* p = best->p;
    if (best->length > length) munmap(static_cast<char*>(p) + length, best->length - length);
    held -= best->length;
    blocks.erase(best);
    return p;
  }
  bool keep(void* p, std::size_t length) {
    std::lock_guard lock(mutex);
    if (length > budget) return false;
    blocks.push_back({p, length});
    held += length;
    trim();
    return true;
  }
  // Unmaps every kept block; whether there were any.
  bool release() {
    std::lock_guard lock(mutex);
    const bool had = !blocks.empty();
    for (const auto& b : blocks) munmap(b.p, b.length);
    blocks.clear();
    held = 0;
    return had;
  }
  void trim() {
    while (held > budget) {
      munmap(blocks.front().p, blocks.front().length);
      held -= blocks.front().length;
      blocks.erase(blocks.begin());
    }
  }
};

FreedBlocks& freed() {
  static FreedBlocks blocks;
  return blocks;
}

}  // namespace

void keep_freed_pages(std::size_t budget_bytes) {
  auto& f = freed();
  std::lock_guard lock(f.mutex);
  f.budget = budget_bytes;
  f.trim();
}

bool release_freed_pages() { return freed().release(); }

void* page_allocate(std::size_t bytes) {
  if (bytes < kHuge) {
    void* p = std::malloc(bytes == 0 ? 1 : bytes);
    if (!p) throw std::bad_alloc();
    return p;
  }
  const std::size_t len = mapped_length(bytes);
  if (void* kept = freed().take(len)) return kept;
  void* raw = mmap(nullptr, len + kHuge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED && release_freed_pages()) {  // an address-space limit: the kept blocks go first
    raw = mmap(nullptr, len + kHuge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  }
  if (raw == MAP_FAILED) throw std::bad_alloc();
  const auto base = reinterpret_cast<std::uintptr_t>(raw);
  const auto aligned = (base + kHuge - 1) & ~(kHuge - 1);
  if (aligned > base) munmap(raw, aligned - base);
  if (base + kHuge > aligned) munmap(reinterpret_cast<void*>(aligned + len), base + kHuge - aligned);
  madvise(reinterpret_cast<void*>(aligned), len, MADV_HUGEPAGE);  // advisory: failure costs speed only
  return reinterpret_cast<void*>(aligned);
}

void page_deallocate(void* p, std::size_t bytes) noexcept {
  if (!p) return;
  if (bytes < kHuge) return std::free(p);
  const std::size_t len = mapped_length(bytes);
  if (!freed().keep(p, len)) munmap(p, len);
}

void advise_huge_pages(void* p, std::size_t bytes) {
  if (bytes < 2 * kHuge) return;
  const auto begin = (reinterpret_cast<std::uintptr_t>(p) + kHuge - 1) & ~(kHuge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kHuge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

}  // namespace sm::algo
