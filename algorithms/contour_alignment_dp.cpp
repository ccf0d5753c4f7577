#include "algorithms/contour_alignment_dp.hpp"

#include <algorithm>
#include <atomic>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define SM_DP_AVX2 1
#endif
#include <cmath>
#include <limits>
#include <string>

namespace sm::algo {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// cos of the angle between (ux, uy) and (vx, vy); 0 when either has no length (a repeated point
// has no direction to be smooth or sharp about).
inline double cosine(double ux, double uy, double vx, double vy) {
  const double l = std::sqrt((ux * ux + uy * uy) * (vx * vx + vy * vy));
  return l > 0 ? (ux * vx + uy * vy) / l : 0.0;
}

struct Unit {
  float x, y;
};
// As one reciprocal and two products (not two divisions): the DP's vector code computes it the
// same way, with the same IEEE operations, so the walk back sees the forward pass's values.
inline Unit unit(float dx, float dy) {
  const float l = std::sqrt(dx * dx + dy * dy);
  if (!(l > 0)) return Unit{0, 0};
  const float inv = 1.0f / l;
  return Unit{dx * inv, dy * inv};
}

#if defined(SM_DP_AVX2)
// The same with eight lanes, on machines that have AVX2 (chosen at run time; the build targets
// baseline x86-64). Multiplications, additions and minima only — no fused multiply-add, which
// would round differently — so the results are those of the four-lane and scalar loops.
// ukx, uky and best have room for a multiple of eight c.
__attribute__((target("avx2"))) void best_predecessors_avx2(const float* f, const float* tx, const float* ty,
                                                           std::uint32_t na, const float* ukx, const float* uky,
                                                           std::uint32_t nc, float* best) {
  const std::uint32_t padded = (nc + 7) & ~7u;
  std::uint32_t c = 0;
  for (; c + 32 <= padded; c += 32) {
    const __m256 x0 = _mm256_loadu_ps(ukx + c), x1 = _mm256_loadu_ps(ukx + c + 8), x2 = _mm256_loadu_ps(ukx + c + 16),
                 x3 = _mm256_loadu_ps(ukx + c + 24);
    const __m256 y0 = _mm256_loadu_ps(uky + c), y1 = _mm256_loadu_ps(uky + c + 8), y2 = _mm256_loadu_ps(uky + c + 16),
                 y3 = _mm256_loadu_ps(uky + c + 24);
    __m256 b0 = _mm256_set1_ps(kInf), b1 = b0, b2 = b0, b3 = b0;
    for (std::uint32_t a = 0; a < na; ++a) {
      const __m256 fa = _mm256_set1_ps(f[a]), ta = _mm256_set1_ps(tx[a]), sa = _mm256_set1_ps(ty[a]);
      b0 = _mm256_min_ps(b0, _mm256_add_ps(fa, _mm256_add_ps(_mm256_mul_ps(x0, ta), _mm256_mul_ps(y0, sa))));
      b1 = _mm256_min_ps(b1, _mm256_add_ps(fa, _mm256_add_ps(_mm256_mul_ps(x1, ta), _mm256_mul_ps(y1, sa))));
      b2 = _mm256_min_ps(b2, _mm256_add_ps(fa, _mm256_add_ps(_mm256_mul_ps(x2, ta), _mm256_mul_ps(y2, sa))));
      b3 = _mm256_min_ps(b3, _mm256_add_ps(fa, _mm256_add_ps(_mm256_mul_ps(x3, ta), _mm256_mul_ps(y3, sa))));
    }
    _mm256_storeu_ps(best + c, b0);
    _mm256_storeu_ps(best + c + 8, b1);
    _mm256_storeu_ps(best + c + 16, b2);
    _mm256_storeu_ps(best + c + 24, b3);
  }
  for (; c < padded; c += 8) {
    const __m256 x0 = _mm256_loadu_ps(ukx + c), y0 = _mm256_loadu_ps(uky + c);
    __m256 b0 = _mm256_set1_ps(kInf);
    for (std::uint32_t a = 0; a < na; ++a)
      b0 = _mm256_min_ps(b0, _mm256_add_ps(_mm256_set1_ps(f[a]), _mm256_add_ps(_mm256_mul_ps(x0, _mm256_set1_ps(tx[a])),
                                                                              _mm256_mul_ps(y0, _mm256_set1_ps(ty[a])))));
    _mm256_storeu_ps(best + c, b0);
  }
}

// Asked once; __builtin_cpu_init first, as the feature test may otherwise run before the
// runtime's own CPU detection when called during static initialisation. The wide kernels can be
// turned off (set_contour_dp_kernels), so that tests run the baseline ones on any machine.
std::atomic<bool> wide_kernels{true};

bool has_avx2() {
  static const bool yes = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return yes && wide_kernels.load(std::memory_order_relaxed);
}

bool has_avx512() {
  static const bool yes = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx512f") != 0;
  }();
  return yes && wide_kernels.load(std::memory_order_relaxed);
}

// unit_row sixteen lanes at a time (AVX-512, chosen at run time): the same IEEE operations.
__attribute__((target("avx512f"))) void unit_row_avx512(float x0, float y0, const float* xs, const float* ys,
                                                        std::uint32_t n, float scale, float* ux, float* uy,
                                                        float* length) {
  const __m512 vx0 = _mm512_set1_ps(x0), vy0 = _mm512_set1_ps(y0), one = _mm512_set1_ps(1.0f);
  const __m512 vscale = _mm512_set1_ps(scale);
  for (std::uint32_t i = 0; i < n; i += 16) {
    const __mmask16 lanes = n - i >= 16 ? __mmask16(0xffff) : static_cast<__mmask16>((1u << (n - i)) - 1);
    const __m512 dx = _mm512_sub_ps(_mm512_maskz_loadu_ps(lanes, xs + i), vx0);
    const __m512 dy = _mm512_sub_ps(_mm512_maskz_loadu_ps(lanes, ys + i), vy0);
    const __m512 l = _mm512_maskz_sqrt_ps(0xffff, _mm512_add_ps(_mm512_mul_ps(dx, dx), _mm512_mul_ps(dy, dy)));
    const __mmask16 some = _mm512_cmp_ps_mask(l, _mm512_setzero_ps(), _CMP_GT_OQ);
    const __m512 inv = _mm512_div_ps(one, _mm512_mask_blend_ps(some, one, l));
    _mm512_mask_storeu_ps(ux + i, lanes, _mm512_mul_ps(_mm512_maskz_mul_ps(some, dx, inv), vscale));
    _mm512_mask_storeu_ps(uy + i, lanes, _mm512_mul_ps(_mm512_maskz_mul_ps(some, dy, inv), vscale));
    if (length) _mm512_mask_storeu_ps(length + i, lanes, l);
  }
}
#endif

// ux[i], uy[i] = unit(xs[i] − x0, ys[i] − y0) · scale for i < n, and the lengths when `length`
// is given; with the same IEEE operations as unit() (sqrt, one division, two products) and then
// the product by `scale` (κ₂ for the way on, so that the walk back's (u · κ₂) · t is repeated
// exactly; 1, which is exact, for the way back). Four lanes at a time, sixteen with AVX-512.
inline void unit_row(float x0, float y0, const float* xs, const float* ys, std::uint32_t n, float scale, float* ux,
                     float* uy, float* length) {
#if defined(SM_DP_AVX2)
  if (has_avx512()) return unit_row_avx512(x0, y0, xs, ys, n, scale, ux, uy, length);
#endif
  std::uint32_t i = 0;
#if defined(__SSE2__)
  const __m128 vx0 = _mm_set1_ps(x0), vy0 = _mm_set1_ps(y0), zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f);
  const __m128 vscale = _mm_set1_ps(scale);
  for (; i + 4 <= n; i += 4) {
    const __m128 dx = _mm_sub_ps(_mm_loadu_ps(xs + i), vx0), dy = _mm_sub_ps(_mm_loadu_ps(ys + i), vy0);
    const __m128 l = _mm_sqrt_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)));
    const __m128 some = _mm_cmpgt_ps(l, zero);
    const __m128 inv = _mm_div_ps(one, _mm_or_ps(l, _mm_andnot_ps(some, one)));  // 1/1 where l = 0, then masked
    _mm_storeu_ps(ux + i, _mm_mul_ps(_mm_and_ps(some, _mm_mul_ps(dx, inv)), vscale));
    _mm_storeu_ps(uy + i, _mm_mul_ps(_mm_and_ps(some, _mm_mul_ps(dy, inv)), vscale));
    if (length) _mm_storeu_ps(length + i, l);
  }
#endif
  for (; i < n; ++i) {
    const float dx = xs[i] - x0, dy = ys[i] - y0;
    const Unit u = unit(dx, dy);
    ux[i] = u.x * scale, uy[i] = u.y * scale;
    if (length) length[i] = std::sqrt(dx * dx + dy * dy);
  }
}

// Dominance by the cheapest predecessor (see solve_contour_dp_from): copies the predecessors a
// of f[0 … n) that can still lower some best[c] into kept_f, kept_x, kept_y and returns how many.
// tx, ty are unit(a − b); sx, sy that of the cheapest, whose cost is `least`. The arrays f, tx,
// ty can be read up to a multiple of four (lanes past n are never kept); the kept arrays have
// room for as many.
inline std::uint32_t undominated(const float* f, const float* tx, const float* ty, std::uint32_t n, float least,
                                 float sx, float sy, float k2, float reach2, float* kept_f, float* kept_x, float* kept_y) {
  std::uint32_t kept = 0;
  std::uint32_t a = 0;
#if defined(__SSE2__)
  const __m128 vleast = _mm_set1_ps(least), vsx = _mm_set1_ps(sx), vsy = _mm_set1_ps(sy), vreach2 = _mm_set1_ps(reach2);
  const __m128 vrel = _mm_set1_ps(1e-6f), vbase = _mm_set1_ps(std::abs(least) + k2), zero = _mm_setzero_ps();
  const __m128 sign = _mm_set1_ps(-0.0f);
  for (; a < n; a += 4) {
    const __m128 fa = _mm_loadu_ps(f + a);
    const __m128 dx = _mm_sub_ps(_mm_loadu_ps(tx + a), vsx), dy = _mm_sub_ps(_mm_loadu_ps(ty + a), vsy);
    const __m128 margin = _mm_add_ps(_mm_mul_ps(vrel, _mm_add_ps(_mm_andnot_ps(sign, fa), vbase)), vrel);
    const __m128 excess = _mm_sub_ps(_mm_sub_ps(fa, vleast), margin);
    const __m128 spread = _mm_mul_ps(vreach2, _mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)));
    const unsigned tail = n - a >= 4 ? 0xfu : (1u << (n - a)) - 1;  // lanes past n hold the next row's values
    const unsigned bits = tail & static_cast<unsigned>(_mm_movemask_ps(
                                     _mm_or_ps(_mm_cmple_ps(excess, zero), _mm_cmple_ps(_mm_mul_ps(excess, excess), spread))));
    // Branch-free (about half are kept, unpredictably): every lane is written, the count
    // advances only for kept ones.
    for (std::uint32_t lane = 0; lane < 4; ++lane) {
      kept_f[kept] = f[a + lane], kept_x[kept] = tx[a + lane], kept_y[kept] = ty[a + lane];
      kept += (bits >> lane) & 1u;
    }
  }
#else
  for (; a < n; ++a) {
    const float dx = tx[a] - sx, dy = ty[a] - sy;
    const float excess = f[a] - least - (1e-6f * (std::abs(f[a]) + (std::abs(least) + k2)) + 1e-6f);
    kept_f[kept] = f[a], kept_x[kept] = tx[a], kept_y[kept] = ty[a];
    kept += (excess <= 0.0f) | (excess * excess <= reach2 * (dx * dx + dy * dy));
  }
#endif
  return kept;
}

#if defined(SM_DP_AVX2)
// The same test sixteen lanes at a time where the CPU has AVX-512 (chosen at run time), the kept
// lanes packed by one compress per sixteen predecessors instead of a store per lane; the same
// operations as the four-lane loop, so the same predecessors are kept. The kept arrays have room
// for sixteen more than n.
__attribute__((target("avx512f"))) std::uint32_t undominated_avx512(const float* f, const float* tx, const float* ty,
                                                                  std::uint32_t n, float least, float sx, float sy,
                                                                  float k2, float reach2, float* kept_f, float* kept_x,
                                                                  float* kept_y) {
  const __m512 vleast = _mm512_set1_ps(least), vsx = _mm512_set1_ps(sx), vsy = _mm512_set1_ps(sy);
  const __m512 vreach2 = _mm512_set1_ps(reach2), vrel = _mm512_set1_ps(1e-6f), vbase = _mm512_set1_ps(std::abs(least) + k2);
  const __m512 zero = _mm512_setzero_ps();
  std::uint32_t kept = 0;
  for (std::uint32_t a = 0; a < n; a += 16) {
    const __mmask16 lanes = n - a >= 16 ? __mmask16(0xffff) : static_cast<__mmask16>((1u << (n - a)) - 1);
    const __m512 fa = _mm512_maskz_loadu_ps(lanes, f + a), xa = _mm512_maskz_loadu_ps(lanes, tx + a),
                 ya = _mm512_maskz_loadu_ps(lanes, ty + a);
    const __m512 dx = _mm512_sub_ps(xa, vsx), dy = _mm512_sub_ps(ya, vsy);
    const __m512 margin = _mm512_add_ps(_mm512_mul_ps(vrel, _mm512_add_ps(_mm512_abs_ps(fa), vbase)), vrel);
    const __m512 excess = _mm512_sub_ps(_mm512_sub_ps(fa, vleast), margin);
    const __m512 spread = _mm512_mul_ps(vreach2, _mm512_add_ps(_mm512_mul_ps(dx, dx), _mm512_mul_ps(dy, dy)));
    const __mmask16 keep = static_cast<__mmask16>(
        lanes & (_mm512_cmp_ps_mask(excess, zero, _CMP_LE_OQ) | _mm512_cmp_ps_mask(_mm512_mul_ps(excess, excess), spread, _CMP_LE_OQ)));
    _mm512_storeu_ps(kept_f + kept, _mm512_maskz_compress_ps(keep, fa));
    _mm512_storeu_ps(kept_x + kept, _mm512_maskz_compress_ps(keep, xa));
    _mm512_storeu_ps(kept_y + kept, _mm512_maskz_compress_ps(keep, ya));
    kept += static_cast<std::uint32_t>(__builtin_popcount(keep));
  }
  return kept;
}

#endif

// best_predecessors with sixteen lanes of c (AVX-512): one sweep over the kept predecessors
// covers thirty-two c in two registers, so a row of k = 30 is one sweep of half the
// instructions of the eight-lane one. The same operations in the same order.
__attribute__((target("avx512f"))) void best_predecessors_avx512(const float* f, const float* tx, const float* ty,
                                                               std::uint32_t na, const float* ukx, const float* uky,
                                                               std::uint32_t nc, float* best) {
  for (std::uint32_t c = 0; c < nc; c += 32) {
    const __mmask16 low = nc - c >= 16 ? __mmask16(0xffff) : static_cast<__mmask16>((1u << (nc - c)) - 1);
    const __mmask16 high = nc - c >= 32 ? __mmask16(0xffff) : nc - c <= 16 ? __mmask16(0) : static_cast<__mmask16>((1u << (nc - c - 16)) - 1);
    const __m512 x0 = _mm512_maskz_loadu_ps(low, ukx + c), y0 = _mm512_maskz_loadu_ps(low, uky + c);
    const __m512 x1 = _mm512_maskz_loadu_ps(high, ukx + c + 16), y1 = _mm512_maskz_loadu_ps(high, uky + c + 16);
    __m512 b0 = _mm512_set1_ps(kInf), b1 = b0;
    for (std::uint32_t a = 0; a < na; ++a) {
      const __m512 fa = _mm512_set1_ps(f[a]), ta = _mm512_set1_ps(tx[a]), sa = _mm512_set1_ps(ty[a]);
      b0 = _mm512_maskz_min_ps(0xffff, b0, _mm512_add_ps(fa, _mm512_add_ps(_mm512_mul_ps(x0, ta), _mm512_mul_ps(y0, sa))));
      b1 = _mm512_maskz_min_ps(0xffff, b1, _mm512_add_ps(fa, _mm512_add_ps(_mm512_mul_ps(x1, ta), _mm512_mul_ps(y1, sa))));
    }
    _mm512_mask_storeu_ps(best + c, low, b0);
    _mm512_mask_storeu_ps(best + c + 16, high, b1);
  }
}

// The cheapest predecessor of each c of the next step, kept while a step writes its rows: for
// row b, least[c] = min(least[c], row[c]) and at[c] = b where the row is strictly lower (so the
// first b on ties, as a scan in order would find). Four lanes at a time; n a multiple of four.
inline void lower_least(const float* row, std::uint32_t b, std::size_t n, float* least, std::int32_t* at) {
  std::size_t c = 0;
#if defined(__SSE2__)
  const __m128i vb = _mm_set1_epi32(static_cast<std::int32_t>(b));
  for (; c < n; c += 4) {
    const __m128 r = _mm_loadu_ps(row + c), m = _mm_loadu_ps(least + c);
    const __m128i lower = _mm_castps_si128(_mm_cmplt_ps(r, m));
    const __m128i i = _mm_loadu_si128(reinterpret_cast<const __m128i*>(at + c));
    _mm_storeu_ps(least + c, _mm_min_ps(r, m));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(at + c), _mm_or_si128(_mm_and_si128(lower, vb), _mm_andnot_si128(lower, i)));
  }
#endif
  for (; c < n; ++c)
    if (row[c] < least[c]) least[c] = row[c], at[c] = static_cast<std::int32_t>(b);
}

// out[r · rows + c] = in[c · stride + r] for the `rows` × `cols` matrix `in` (rows of `stride`
// floats): 4 × 4 blocks transposed in registers, the edges one by one.
inline void transpose(const float* in, std::uint32_t rows, std::uint32_t cols, std::size_t stride, float* out) {
  std::uint32_t r = 0;
#if defined(__SSE2__)
  for (; r + 4 <= rows; r += 4) {
    std::uint32_t c = 0;
    for (; c + 4 <= cols; c += 4) {
      __m128 r0 = _mm_loadu_ps(in + r * stride + c), r1 = _mm_loadu_ps(in + (r + 1) * stride + c),
             r2 = _mm_loadu_ps(in + (r + 2) * stride + c), r3 = _mm_loadu_ps(in + (r + 3) * stride + c);
      _MM_TRANSPOSE4_PS(r0, r1, r2, r3);
      _mm_storeu_ps(out + std::size_t{c} * rows + r, r0);
      _mm_storeu_ps(out + std::size_t{c + 1} * rows + r, r1);
      _mm_storeu_ps(out + std::size_t{c + 2} * rows + r, r2);
      _mm_storeu_ps(out + std::size_t{c + 3} * rows + r, r3);
    }
    for (; c < cols; ++c)
      for (std::uint32_t i = r; i < r + 4; ++i) out[std::size_t{c} * rows + i] = in[i * stride + c];
  }
#endif
  for (; r < rows; ++r)
    for (std::uint32_t c = 0; c < cols; ++c) out[std::size_t{c} * rows + r] = in[r * stride + c];
}

// out[c] = best[c] + cost[c] + k1 · length[c]: the step's other terms, four lanes at a time in
// the scalar expression's order.
inline void add_step_terms(const float* best, const float* cost, const float* length, float k1, std::uint32_t n,
                           float* out) {
  std::uint32_t c = 0;
#if defined(__SSE2__)
  const __m128 vk1 = _mm_set1_ps(k1);
  for (; c + 4 <= n; c += 4)
    _mm_storeu_ps(out + c, _mm_add_ps(_mm_add_ps(_mm_loadu_ps(best + c), _mm_loadu_ps(cost + c)),
                                      _mm_mul_ps(vk1, _mm_loadu_ps(length + c))));
#endif
  for (; c < n; ++c) out[c] = best[c] + cost[c] + k1 * length[c];
}

}  // namespace

void set_contour_dp_kernels(ContourDpKernels kernels) {
#if defined(SM_DP_AVX2)
  wide_kernels.store(kernels == ContourDpKernels::widest, std::memory_order_relaxed);
#else
  (void)kernels;
#endif
}

std::string ContourDpProblem::validate() const {
  if (first.empty()) return "a contour DP needs its candidate offsets";
  if (first.front() != 0 || first.back() != cost.size() || x.size() != cost.size() || y.size() != cost.size())
    return "candidate arrays disagree in size";
  for (std::size_t i = 0; i + 1 < first.size(); ++i)
    if (first[i + 1] <= first[i]) return "contour point " + std::to_string(i) + " has no candidate";
  if (!(continuity >= 0 && smoothness >= 0)) return "κ₁ and κ₂ must be non-negative";
  return {};
}

double contour_dp_objective(const ContourDpProblem& p, std::span<const std::uint32_t> f) {
  const std::size_t n = f.size();
  double total = 0;
  for (std::size_t i = 0; i < n; ++i) total += p.cost[f[i]];
  const auto dist = [&](std::uint32_t a, std::uint32_t b) { return std::hypot(double{p.x[a]} - p.x[b], double{p.y[a]} - p.y[b]); };
  // cos(f_c − f_b, f_a − f_b): the angle at b of a → b → c.
  const auto turn = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    return cosine(double{p.x[c]} - p.x[b], double{p.y[c]} - p.y[b], double{p.x[a]} - p.x[b], double{p.y[a]} - p.y[b]);
  };
  for (std::size_t i = 1; i < n; ++i) total += p.continuity * dist(f[i], f[i - 1]);
  for (std::size_t i = 2; i < n; ++i) total += p.smoothness * turn(f[i - 2], f[i - 1], f[i]);
  if (p.closed && n >= 4) {
    total += p.continuity * dist(f[0], f[n - 1]);
    total += p.smoothness * turn(f[n - 2], f[n - 1], f[0]);
    total += p.smoothness * turn(f[n - 1], f[0], f[1]);
  }
  return total;
}

namespace {

// The smoothness step for one f_{j−1} = b, vectorised over f_j = c:
//   best[c] = min over a of f[a] + ((ukx[c] · tx[a]) + (uky[c] · ty[a]))
// with ukx, uky = κ₂ · unit(c − b) and tx, ty = unit(a − b). Four lanes of c at a time, sixteen c
// per sweep over a so that the predecessors' values are broadcast once per sixteen c. The
// operations and their order are the scalar expression's (no fused multiply-add), so every
// best[c] equals the scalar loop's bit for bit, which the walk back relies on.
// ukx, uky and best have room for a multiple of four c (padding lanes are computed and ignored).
// (best_predecessors picks this or the eight-lane version.)
inline void best_predecessors_sse(const float* f, const float* tx, const float* ty, std::uint32_t na, const float* ukx,
                                  const float* uky, std::uint32_t nc, float* best) {
  std::uint32_t c = 0;
#if defined(__SSE2__)
  const std::uint32_t padded = (nc + 3) & ~3u;
  for (; c + 16 <= padded; c += 16) {
    const __m128 x0 = _mm_loadu_ps(ukx + c), x1 = _mm_loadu_ps(ukx + c + 4), x2 = _mm_loadu_ps(ukx + c + 8),
                 x3 = _mm_loadu_ps(ukx + c + 12);
    const __m128 y0 = _mm_loadu_ps(uky + c), y1 = _mm_loadu_ps(uky + c + 4), y2 = _mm_loadu_ps(uky + c + 8),
                 y3 = _mm_loadu_ps(uky + c + 12);
    __m128 b0 = _mm_set1_ps(kInf), b1 = b0, b2 = b0, b3 = b0;
    for (std::uint32_t a = 0; a < na; ++a) {
      const __m128 fa = _mm_set1_ps(f[a]), ta = _mm_set1_ps(tx[a]), sa = _mm_set1_ps(ty[a]);
      b0 = _mm_min_ps(b0, _mm_add_ps(fa, _mm_add_ps(_mm_mul_ps(x0, ta), _mm_mul_ps(y0, sa))));
      b1 = _mm_min_ps(b1, _mm_add_ps(fa, _mm_add_ps(_mm_mul_ps(x1, ta), _mm_mul_ps(y1, sa))));
      b2 = _mm_min_ps(b2, _mm_add_ps(fa, _mm_add_ps(_mm_mul_ps(x2, ta), _mm_mul_ps(y2, sa))));
      b3 = _mm_min_ps(b3, _mm_add_ps(fa, _mm_add_ps(_mm_mul_ps(x3, ta), _mm_mul_ps(y3, sa))));
    }
    _mm_storeu_ps(best + c, b0);
    _mm_storeu_ps(best + c + 4, b1);
    _mm_storeu_ps(best + c + 8, b2);
    _mm_storeu_ps(best + c + 12, b3);
  }
  for (; c < padded; c += 4) {
    const __m128 x0 = _mm_loadu_ps(ukx + c), y0 = _mm_loadu_ps(uky + c);
    __m128 b0 = _mm_set1_ps(kInf);
    for (std::uint32_t a = 0; a < na; ++a)
      b0 = _mm_min_ps(b0, _mm_add_ps(_mm_set1_ps(f[a]), _mm_add_ps(_mm_mul_ps(x0, _mm_set1_ps(tx[a])),
                                                                   _mm_mul_ps(y0, _mm_set1_ps(ty[a])))));
    _mm_storeu_ps(best + c, b0);
  }
#endif
  for (; c < nc; ++c) {
    float v = kInf;
    for (std::uint32_t a = 0; a < na; ++a) v = std::min(v, f[a] + (ukx[c] * tx[a] + uky[c] * ty[a]));
    best[c] = v;
  }
}

inline void best_predecessors(const float* f, const float* tx, const float* ty, std::uint32_t na, const float* ukx,
                              const float* uky, std::uint32_t nc, float* best) {
#if defined(SM_DP_AVX2)
  if (has_avx512()) return best_predecessors_avx512(f, tx, ty, na, ukx, uky, nc, best);
  if (has_avx2()) return best_predecessors_avx2(f, tx, ty, na, ukx, uky, nc, best);
#endif
  best_predecessors_sse(f, tx, ty, na, ukx, uky, nc, best);
}

}  // namespace

ContourDpResult solve_contour_dp_from(const ContourDpProblem& p, std::size_t start, bool close,
                                      const std::uint32_t* fixed) {
  const std::size_t n = p.points();
  ContourDpResult out;
  out.choice.assign(n, 0);
  if (n == 0) return out;
  const auto point = [&](std::size_t j) { return (start + j) % n; };
  const auto begin = [&](std::size_t j) { return p.first[point(j)]; };
  const auto count = [&](std::size_t j) { return p.first[point(j) + 1] - p.first[point(j)]; };
  if (n == 1) {
    const std::uint32_t b = begin(0);
    out.choice[0] = b + static_cast<std::uint32_t>(std::min_element(p.cost.begin() + b, p.cost.begin() + b + count(0)) -
                                                   (p.cost.begin() + b));
    out.cost = contour_dp_objective(p, out.choice);
    return out;
  }
  const float k1 = p.continuity, k2 = p.smoothness;
  const auto dist = [&](std::uint32_t a, std::uint32_t b) {
    const float dx = p.x[a] - p.x[b], dy = p.y[a] - p.y[b];
    return std::sqrt(dx * dx + dy * dy);
  };
  // layer[j][c · count(j − 1) + b]: the best cost of points 0 … j with f_{j−1} = b, f_j = c
  // (candidate indices local to their point), in rows of one c: the next step reads the
  // predecessors F(a, b) of its b as one contiguous row. A step computes rows of one b and
  // transposes them into its layer, four by four. All layers are kept: walking back recomputes
  // each step's best predecessor instead of storing it, which keeps the forward loop tight. One
  // flat buffer per thread, reused across calls: a contour's layers are megabytes, and fresh
  // pages for every contour would cost more than the DP itself.
  thread_local std::vector<float> storage;
  // The cheapest predecessor of every b of the coming step, and its value (see lower_least).
  std::vector<float> least, next_least;
  std::vector<std::int32_t> least_at, next_least_at;
  std::vector<std::size_t> offset(n + 1, 0);
  for (std::size_t j = 1; j < n; ++j) offset[j + 1] = offset[j] + std::size_t{count(j)} * count(j - 1);
  // (+ 16: the four-lane kernels read a row's last vector whole.)
  if (storage.size() < offset[n] + 16) storage.resize(offset[n] + 16);
  const auto layer = [&](std::size_t j) { return storage.data() + offset[j]; };
  {
    float* first_pair = layer(1);
    const std::uint32_t n0 = count(0), n1 = count(1);
    std::fill(first_pair, first_pair + std::size_t{n0} * n1, kInf);
    for (std::uint32_t a = 0; a < n0; ++a)
      for (std::uint32_t b = 0; b < n1; ++b) {
        const std::uint32_t ga = begin(0) + a, gb = begin(1) + b;
        if (fixed && (ga != fixed[0] || gb != fixed[1])) continue;
        first_pair[std::size_t{b} * n0 + a] = p.cost[ga] + p.cost[gb] + k1 * dist(ga, gb);
      }
    least.assign((std::size_t{n1} + 3) & ~std::size_t{3}, kInf);
    least_at.assign(least.size(), 0);
    for (std::uint32_t b = 0; b < n1; ++b)
      for (std::uint32_t a = 0; a < n0; ++a) {
        const float v = first_pair[std::size_t{b} * n0 + a];
        if (v < least[b]) least[b] = v, least_at[b] = static_cast<std::int32_t>(a);
      }
  }
  // Directions between candidates, once per step j, computed as unit() and the walk back compute
  // them: the way on, way[b · stride + c] = κ₂ · unit(f_j = c − f_{j−1} = b), and its
  // length; the way back, back[b · stride + a] = unit(f_{j−2} = a − b). Rows of one b, padded to
  // a multiple of sixteen lanes; what the padding lanes hold is computed with and ignored.
  struct Directions {
    std::size_t stride = 0;
    std::vector<float> x, y, length;
    void rows(std::uint32_t count, std::uint32_t width, bool lengths) {
      stride = (std::size_t{width} + 15) & ~std::size_t{15};
      const std::size_t size = std::max(x.size(), std::size_t{count} * stride);
      x.resize(size, 0.0f);
      y.resize(size, 0.0f);
      if (lengths) length.resize(size, 0.0f);
    }
  };
  const auto directions_into = [&](Directions& d, std::uint32_t from, std::uint32_t from_count, std::uint32_t to,
                                   std::uint32_t to_count, float scale, bool lengths) {
    d.rows(from_count, to_count, lengths);
    for (std::uint32_t b = 0; b < from_count; ++b)
      unit_row(p.x[from + b], p.y[from + b], p.x.data() + to, p.y.data() + to, to_count, scale, d.x.data() + b * d.stride,
               d.y.data() + b * d.stride, lengths ? d.length.data() + b * d.stride : nullptr);
  };
  Directions way, back;
  std::vector<float> tx, ty, fk, best_of, rows;
  // The largest |κ₂·cos| can be in float arithmetic: κ₂ and a margin for the rounding of the unit
  // vectors and the products (a few ulp; 1e-5 relative is ample).
  const float reach = k2 * (1 + 1e-5f) + 1e-6f;
  for (std::size_t j = 2; j < n; ++j) {
    const std::uint32_t na = count(j - 2), nb = count(j - 1), nc = count(j);
    const std::uint32_t bb = begin(j - 1), bc = begin(j);
    const float* previous = layer(j - 1);
    float* next = layer(j);
    if (k2 != 0) {
      directions_into(way, bb, nb, bc, nc, k2, true);
      directions_into(back, bb, nb, begin(j - 2), na, 1.0f, false);
    }
    const std::size_t padded_a = (std::size_t{na} + 15) & ~std::size_t{15};
    const std::size_t row_stride = (std::size_t{nc} + 3) & ~std::size_t{3};
    rows.resize(std::max(rows.size(), std::size_t{nb} * row_stride));
    tx.resize(padded_a + 16);  // the compaction writes whole vectors before it counts the kept lanes
    ty.resize(padded_a + 16);
    fk.resize(padded_a + 16);
    best_of.resize((std::size_t{nc} + 7) & ~std::size_t{7});  // room for eight lanes
    next_least.assign(row_stride, kInf);
    next_least_at.assign(row_stride, 0);
    for (std::uint32_t b = 0; b < nb; ++b) {
      const std::uint32_t gb = bb + b;
      float* row = rows.data() + std::size_t{b} * row_stride;
      const float* f = previous + std::size_t{b} * na;  // F(a, b)
      // Without smoothness the best predecessor does not depend on c.
      const float without = least[b];
      if (without == kInf) {  // b is unreachable (a fixed first pair): so is every (b, c)
        std::fill(row, row + nc, kInf);
        continue;
      }
      if (k2 == 0) {
        for (std::uint32_t c = 0; c < nc; ++c) row[c] = without + p.cost[bc + c] + k1 * dist(gb, bc + c);
        std::fill(row + nc, row + row_stride, kInf);
        lower_least(row, b, row_stride, next_least.data(), next_least_at.data());
        continue;
      }
      // Dominance, exact: with a* the cheapest predecessor, a can lower no best[c] when
      //   f[a] − f[a*] > κ₂ · ‖t_a − t_a*‖,
      // since for every c, κ₂·cos(c − b, a − b) − κ₂·cos(c − b, a* − b) = κ₂·⟨u_c, t_a − t_a*⟩
      // ≤ κ₂·‖t_a − t_a*‖ (‖u_c‖ ≤ 1; t = 0 for a point on b). It keeps about half of the
      // predecessors where the bound ‖t_a − t_a*‖ ≤ 2 (the 2κ₂ rule) kept 95 %. The margin
      // covers float rounding: the sums are of the size of f, so it is relative to |f|.
      const float* back_x = back.x.data() + b * back.stride;
      const float* back_y = back.y.data() + b * back.stride;
      const auto cheapest = static_cast<std::uint32_t>(least_at[b]);
      const float sx = back_x[cheapest], sy = back_y[cheapest];
      const std::uint32_t kept =
#if defined(SM_DP_AVX2)
          has_avx512() ? undominated_avx512(f, back_x, back_y, na, without, sx, sy, k2, reach * reach, fk.data(),
                                            tx.data(), ty.data()) :
#endif
                       undominated(f, back_x, back_y, na, without, sx, sy, k2, reach * reach, fk.data(), tx.data(),
                                   ty.data());
      best_predecessors(fk.data(), tx.data(), ty.data(), kept, way.x.data() + b * way.stride,
                        way.y.data() + b * way.stride, nc, best_of.data());
      add_step_terms(best_of.data(), p.cost.data() + bc, way.length.data() + b * way.stride, k1, nc, row);
      std::fill(row + nc, row + row_stride, kInf);
      lower_least(row, b, row_stride, next_least.data(), next_least_at.data());
    }
    transpose(rows.data(), nb, nc, row_stride, next);
    std::swap(least, next_least);
    std::swap(least_at, next_least_at);
  }
  // The last pair, with the closing terms when the first pair is fixed.
  const std::uint32_t nb = count(n - 2), nc = count(n - 1);
  float best = kInf;
  std::uint32_t best_b = 0, best_c = 0;
  for (std::uint32_t b = 0; b < nb; ++b)
    for (std::uint32_t c = 0; c < nc; ++c) {
      float v = layer(n - 1)[std::size_t{c} * nb + b];
      if (v == kInf) continue;
      if (close && fixed && n >= 4) {
        const std::uint32_t gb = begin(n - 2) + b, gc = begin(n - 1) + c, g0 = fixed[0], g1 = fixed[1];
        v += k1 * dist(gc, g0);
        v += k2 * static_cast<float>(cosine(p.x[g0] - p.x[gc], p.y[g0] - p.y[gc], p.x[gb] - p.x[gc], p.y[gb] - p.y[gc]));
        v += k2 * static_cast<float>(cosine(p.x[g1] - p.x[g0], p.y[g1] - p.y[g0], p.x[gc] - p.x[g0], p.y[gc] - p.y[g0]));
      }
      if (v < best) best = v, best_b = b, best_c = c;
    }
  // Walk back: at each step the predecessor that attains the minimum (the first, on ties), each
  // value computed as the forward pass did: F(a, b) + ((κ₂·u.x)·t.x + (κ₂·u.y)·t.y).
  std::vector<std::uint32_t> local(n);
  local[n - 1] = best_c;
  local[n - 2] = best_b;
  for (std::size_t j = n - 1; j >= 2; --j) {
    const std::uint32_t b = local[j - 1], c = local[j], na = count(j - 2);
    const std::uint32_t gb = begin(j - 1) + b, gc = begin(j) + c, ba = begin(j - 2);
    const float* previous = layer(j - 1);
    float ukx = 0, uky = 0;
    if (k2 != 0) {
      const Unit u = unit(p.x[gc] - p.x[gb], p.y[gc] - p.y[gb]);
      ukx = u.x * k2, uky = u.y * k2;
      tx.resize(std::max<std::size_t>(tx.size(), na)), ty.resize(std::max<std::size_t>(ty.size(), na));
      unit_row(p.x[gb], p.y[gb], p.x.data() + ba, p.y.data() + ba, na, 1.0f, tx.data(), ty.data(), nullptr);
    }
    float lowest = kInf;
    std::uint32_t at = 0;
    for (std::uint32_t a = 0; a < na; ++a) {
      const float f = previous[std::size_t{b} * na + a];
      const float v = k2 == 0 ? f : f + (ukx * tx[a] + uky * ty[a]);
      if (v < lowest) lowest = v, at = a;
    }
    local[j - 2] = at;
  }
  for (std::size_t j = 0; j < n; ++j) out.choice[point(j)] = begin(j) + local[j];
  out.cost = contour_dp_objective(p, out.choice);
  return out;
}

ContourDpResult solve_contour_dp(const ContourDpProblem& p) {
  const std::size_t n = p.points();
  if (!p.closed || n < 4) return solve_contour_dp_from(p, 0, false, nullptr);
  // Two consecutive points of one candidate each (on the frame's border, or with no edge
  // within δ) force the pair there: one pass started at them is the exact optimum of the closed
  // objective. Most of a frame's contour points are on such contours (64 % on the benchmark's
  // frames: the large objects reach the border).
  const auto candidates = [&](std::size_t i) { return p.first[i + 1] - p.first[i]; };
  for (std::size_t i = 0; i < n; ++i)
    if (candidates(i) == 1 && candidates((i + 1) % n) == 1) {
      const std::uint32_t forced[2] = {p.first[i], p.first[(i + 1) % n]};
      return solve_contour_dp_from(p, i, true, forced);
    }
  const ContourDpResult open = solve_contour_dp_from(p, 0, false, nullptr);
  const std::size_t start = n / 2;
  const std::uint32_t fixed[2] = {open.choice[start], open.choice[(start + 1) % n]};
  ContourDpResult closed = solve_contour_dp_from(p, start, true, fixed);
  return closed.cost <= open.cost ? closed : open;
}

}  // namespace sm::algo
