#include "algorithms/contour_alignment_dp.hpp"

#include <algorithm>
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
// runtime's own CPU detection when called during static initialisation.
bool has_avx2() {
  static const bool yes = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return yes;
}
#endif

// ux[i], uy[i] = unit(xs[i] − x0, ys[i] − y0) for i < n, and the lengths when `length` is given;
// four at a time with the same IEEE operations as unit() (sqrt, one division, two products).
inline void unit_row(float x0, float y0, const float* xs, const float* ys, std::uint32_t n, float* ux, float* uy,
                     float* length) {
  std::uint32_t i = 0;
#if defined(__SSE2__)
  const __m128 vx0 = _mm_set1_ps(x0), vy0 = _mm_set1_ps(y0), zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f);
  for (; i + 4 <= n; i += 4) {
    const __m128 dx = _mm_sub_ps(_mm_loadu_ps(xs + i), vx0), dy = _mm_sub_ps(_mm_loadu_ps(ys + i), vy0);
    const __m128 l = _mm_sqrt_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)));
    const __m128 some = _mm_cmpgt_ps(l, zero);
    const __m128 inv = _mm_div_ps(one, _mm_or_ps(l, _mm_andnot_ps(some, one)));  // 1/1 where l = 0, then masked
    _mm_storeu_ps(ux + i, _mm_and_ps(some, _mm_mul_ps(dx, inv)));
    _mm_storeu_ps(uy + i, _mm_and_ps(some, _mm_mul_ps(dy, inv)));
    if (length) _mm_storeu_ps(length + i, l);
  }
#endif
  for (; i < n; ++i) {
    const float dx = xs[i] - x0, dy = ys[i] - y0;
    const Unit u = unit(dx, dy);
    ux[i] = u.x, uy[i] = u.y;
    if (length) length[i] = std::sqrt(dx * dx + dy * dy);
  }
}

// min of f[0 … n), n ≥ 1, four lanes at a time (min is exact, so this is the scalar loop's).
inline float minimum(const float* f, std::uint32_t n) {
  float m = kInf;
  std::uint32_t a = 0;
#if defined(__SSE2__)
  __m128 v = _mm_set1_ps(kInf);
  for (; a + 4 <= n; a += 4) v = _mm_min_ps(v, _mm_loadu_ps(f + a));
  v = _mm_min_ps(v, _mm_shuffle_ps(v, v, _MM_SHUFFLE(1, 0, 3, 2)));
  v = _mm_min_ps(v, _mm_shuffle_ps(v, v, _MM_SHUFFLE(2, 3, 0, 1)));
  m = _mm_cvtss_f32(v);
#endif
  for (; a < n; ++a) m = std::min(m, f[a]);
  return m;
}

}  // namespace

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
  // layer[j][c · count(j−1) + b]: the best cost of points 0 … j with f_{j−1} = b, f_j = c
  // (candidate indices local to their point). All layers are kept: walking back recomputes
  // each step's best predecessor instead of storing it, which keeps the forward loop tight.
  // One flat buffer per thread, reused across calls: a contour's layers are megabytes, and
  // fresh pages for every contour would cost more than the DP itself.
  thread_local std::vector<float> storage;
  std::vector<std::size_t> offset(n + 1, 0);
  for (std::size_t j = 1; j < n; ++j) offset[j + 1] = offset[j] + std::size_t{count(j)} * count(j - 1);
  if (storage.size() < offset[n]) storage.resize(offset[n]);
  struct Layer {
    float* data;
    float& operator[](std::size_t i) const { return data[i]; }
  };
  const auto layer_at = [&](std::size_t j) { return Layer{storage.data() + offset[j]}; };
  std::vector<Layer> layer(n, Layer{nullptr});
  for (std::size_t j = 1; j < n; ++j) layer[j] = layer_at(j);
  std::fill(layer[1].data, layer[1].data + std::size_t{count(0)} * count(1), kInf);
  for (std::uint32_t a = 0; a < count(0); ++a)
    for (std::uint32_t b = 0; b < count(1); ++b) {
      const std::uint32_t ga = begin(0) + a, gb = begin(1) + b;
      if (fixed && (ga != fixed[0] || gb != fixed[1])) continue;
      layer[1][std::size_t{b} * count(0) + a] = p.cost[ga] + p.cost[gb] + k1 * dist(ga, gb);
    }
  // Directions between consecutive points' candidates, each computed once per pass: for step j,
  // on[b · count(j) + c] = unit(f_j = c − f_{j−1} = b) and its length (the way on, row b), and
  // back[c · count(j − 1) + b] = unit(b − c) = −unit(c − b) exactly (the way back of step j + 1,
  // row c, contiguous over its predecessors). These are the values step_cost recomputes.
  struct Directions {
    std::vector<float> x, y, length, back_x, back_y;
  };
  Directions back_dirs, on_dirs;
  const auto directions_into = [&](std::size_t j, Directions& d) {
    const std::uint32_t nb = count(j - 1), nc = count(j), bb = begin(j - 1), bc = begin(j);
    const std::size_t size = std::size_t{nb} * nc;
    d.x.resize(size);
    d.y.resize(size);
    d.length.resize(size);
    d.back_x.resize(size);
    d.back_y.resize(size);
    for (std::uint32_t b = 0; b < nb; ++b)
      unit_row(p.x[bb + b], p.y[bb + b], p.x.data() + bc, p.y.data() + bc, nc, d.x.data() + std::size_t{b} * nc,
               d.y.data() + std::size_t{b} * nc, d.length.data() + std::size_t{b} * nc);
    // unit(b − c) from b − c = −(c − b) (negation is exact, the length the same): −unit(c − b) bit
    // for bit, computed in rows rather than scattered from the rows above.
    for (std::uint32_t c = 0; c < nc; ++c)
      unit_row(p.x[bc + c], p.y[bc + c], p.x.data() + bb, p.y.data() + bb, nb, d.back_x.data() + std::size_t{c} * nb,
               d.back_y.data() + std::size_t{c} * nb, nullptr);
  };
  if (n >= 3 && k2 != 0) directions_into(1, back_dirs);
  std::vector<float> tx, ty, fk, ukx, uky, best_of;
  std::vector<std::uint8_t> keep, row_done;
  std::vector<float> by_b;
  // The largest |κ₂·cos| can be in float arithmetic: κ₂ and a margin for the rounding of the unit
  // vectors and the products (a few ulp; 1e-5 relative is ample).
  const float reach = k2 * (1 + 1e-5f) + 1e-6f;
  // The step's cost of f_{j−2} = a given (b, c), for the scalar walk back.
  const auto step_cost = [&](std::size_t j, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    const std::uint32_t ga = begin(j - 2) + a, gb = begin(j - 1) + b, gc = begin(j) + c;
    const Unit u = unit(p.x[gc] - p.x[gb], p.y[gc] - p.y[gb]), t = unit(p.x[ga] - p.x[gb], p.y[ga] - p.y[gb]);
    return layer[j - 1][std::size_t{b} * count(j - 2) + a] + ((u.x * k2) * t.x + (u.y * k2) * t.y);
  };
  for (std::size_t j = 2; j < n; ++j) {
    const std::uint32_t na = count(j - 2), nb = count(j - 1), nc = count(j);
    const std::uint32_t bb = begin(j - 1), bc = begin(j);
    const Layer next = layer[j];
    std::fill(next.data, next.data + std::size_t{nc} * nb, kInf);
    if (k2 != 0) directions_into(j, on_dirs);
    tx.resize(na);
    ty.resize(na);
    fk.resize(na);
    keep.resize(na);
    const std::size_t padded = (std::size_t{nc} + 7) & ~std::size_t{7};  // room for eight lanes
    ukx.assign(padded, 0.0f);
    uky.assign(padded, 0.0f);
    best_of.resize(padded);
    by_b.resize(std::size_t{nb} * nc);
    row_done.assign(nb, 0);
    for (std::uint32_t b = 0; b < nb; ++b) {
      const std::uint32_t gb = bb + b;
      const float* f = layer[j - 1].data + std::size_t{b} * na;
      const float without = minimum(f, na);  // without smoothness the best predecessor does not depend on c
      if (without == kInf) continue;
      if (k2 == 0) {
        for (std::uint32_t c = 0; c < nc; ++c) next[std::size_t{c} * nb + b] = without + p.cost[bc + c] + k1 * dist(gb, bc + c);
        continue;
      }
      // Dominance, exact: with a* the cheapest predecessor, a can lower no best[c] when
      //   f[a] − f[a*] > κ₂ · ‖t_a − t_a*‖,
      // since for every c, κ₂·cos(c − b, a − b) − κ₂·cos(c − b, a* − b) = κ₂·⟨u_c, t_a − t_a*⟩
      // ≤ κ₂·‖t_a − t_a*‖ (‖u_c‖ ≤ 1; t = 0 for a point on b). It keeps about half of the
      // predecessors where the bound ‖t_a − t_a*‖ ≤ 2 (the 2κ₂ rule) kept 95 %. The margin
      // covers float rounding: the sums are of the size of f, so it is relative to |f|.
      // Squared to avoid a root; branch-free (half are dropped, unpredictably): every
      // predecessor is written and the count advances only for kept ones.
      const float* bx = back_dirs.back_x.data() + std::size_t{b} * na;  // unit(a − b), contiguous
      const float* by = back_dirs.back_y.data() + std::size_t{b} * na;
      std::uint32_t cheapest = 0;
      while (!(f[cheapest] == without)) ++cheapest;
      const float sx = bx[cheapest], sy = by[cheapest], reach2 = reach * reach;
      for (std::uint32_t a = 0; a < na; ++a) {
        const float dx = bx[a] - sx, dy = by[a] - sy;
        const float excess = f[a] - without - (1e-6f * (std::abs(f[a]) + std::abs(without) + k2) + 1e-6f);
        keep[a] = (excess <= 0.0f) | (excess * excess <= reach2 * (dx * dx + dy * dy));
      }
      std::uint32_t kept = 0;
      for (std::uint32_t a = 0; a < na; ++a) {
        fk[kept] = f[a], tx[kept] = bx[a], ty[kept] = by[a];
        kept += keep[a];
      }
      const float* ox = on_dirs.x.data() + std::size_t{b} * nc;
      const float* oy = on_dirs.y.data() + std::size_t{b} * nc;
      for (std::uint32_t c = 0; c < nc; ++c) ukx[c] = ox[c] * k2, uky[c] = oy[c] * k2;
      best_predecessors(fk.data(), tx.data(), ty.data(), kept, ukx.data(), uky.data(), nc, best_of.data());
      // The step's other terms, in b-major rows; transposed into the layer below (scattering
      // each row into the layer's c-major order stalls on reading back the vector stores).
      const float* length = on_dirs.length.data() + std::size_t{b} * nc;
      float* row = by_b.data() + std::size_t{b} * nc;
      for (std::uint32_t c = 0; c < nc; ++c) row[c] = best_of[c] + p.cost[bc + c] + k1 * length[c];
      row_done[b] = 1;
    }
    if (k2 != 0)
      for (std::uint32_t c = 0; c < nc; ++c)
        for (std::uint32_t b = 0; b < nb; ++b)
          if (row_done[b]) next[std::size_t{c} * nb + b] = by_b[std::size_t{b} * nc + c];
    if (k2 != 0) std::swap(back_dirs, on_dirs);
  }
  // The last pair, with the closing terms when the first pair is fixed.
  const std::uint32_t nb = count(n - 2), nc = count(n - 1);
  float best = kInf;
  std::uint32_t best_b = 0, best_c = 0;
  for (std::uint32_t b = 0; b < nb; ++b)
    for (std::uint32_t c = 0; c < nc; ++c) {
      float v = layer[n - 1][std::size_t{c} * nb + b];
      if (v == kInf) continue;
      if (close && fixed && n >= 4) {
        const std::uint32_t gb = begin(n - 2) + b, gc = begin(n - 1) + c, g0 = fixed[0], g1 = fixed[1];
        v += k1 * dist(gc, g0);
        v += k2 * static_cast<float>(cosine(p.x[g0] - p.x[gc], p.y[g0] - p.y[gc], p.x[gb] - p.x[gc], p.y[gb] - p.y[gc]));
        v += k2 * static_cast<float>(cosine(p.x[g1] - p.x[g0], p.y[g1] - p.y[g0], p.x[gc] - p.x[g0], p.y[gc] - p.y[g0]));
      }
      if (v < best) best = v, best_b = b, best_c = c;
    }
  // Walk back: at each step the predecessor that attains the minimum (the first, on ties).
  std::vector<std::uint32_t> local(n);
  local[n - 1] = best_c;
  local[n - 2] = best_b;
  for (std::size_t j = n - 1; j >= 2; --j) {
    const std::uint32_t b = local[j - 1], c = local[j], na = count(j - 2);
    float lowest = kInf;
    std::uint32_t at = 0;
    for (std::uint32_t a = 0; a < na; ++a) {
      const float v = k2 == 0 ? layer[j - 1][std::size_t{b} * na + a] : step_cost(j, a, b, c);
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
  const ContourDpResult open = solve_contour_dp_from(p, 0, false, nullptr);
  const std::size_t start = n / 2;
  const std::uint32_t fixed[2] = {open.choice[start], open.choice[(start + 1) % n]};
  ContourDpResult closed = solve_contour_dp_from(p, start, true, fixed);
  return closed.cost <= open.cost ? closed : open;
}

}  // namespace sm::algo
