#pragma once
// zstd contexts owned by RAII: a bad_alloc (or any early return) between creating a context
// and the end of its use frees it (spec/format.md FMT-8).

#include <zstd.h>

#include <memory>

namespace sm::format {

struct ZstdCContextFree {
  void operator()(ZSTD_CCtx* c) const noexcept { ZSTD_freeCCtx(c); }
};
struct ZstdDContextFree {
  void operator()(ZSTD_DCtx* d) const noexcept { ZSTD_freeDCtx(d); }
};
using ZstdCContext = std::unique_ptr<ZSTD_CCtx, ZstdCContextFree>;
using ZstdDContext = std::unique_ptr<ZSTD_DCtx, ZstdDContextFree>;

inline ZstdCContext make_zstd_compressor() {
  ZstdCContext c(ZSTD_createCCtx());
  if (!c) throw std::bad_alloc();
  return c;
}
inline ZstdDContext make_zstd_decompressor() {
  ZstdDContext d(ZSTD_createDCtx());
  if (!d) throw std::bad_alloc();
  return d;
}

}  // namespace sm::format
