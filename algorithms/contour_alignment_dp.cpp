#include "algorithms/contour_alignment_dp.hpp"

#include <algorithm>
#if defined(__SSE2__)
#include <emmintrin.h>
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
inline Unit unit(float dx, float dy) {
  const float l = std::sqrt(dx * dx + dy * dy);
  return l > 0 ? Unit{dx / l, dy / l} : Unit{0, 0};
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

// min over a of f[a] + k2 · (ux · tx[a] + uy · ty[a]): the inner loop of the smoothness step,
// four lanes at a time (min and add are exact, so the result equals the scalar loop's).
inline float best_predecessor(const float* f, const float* tx, const float* ty, std::uint32_t n, float ux, float uy,
                              float k2) {
  float best = kInf;
  std::uint32_t a = 0;
#if defined(__SSE2__)
  __m128 vbest = _mm_set1_ps(kInf);
  const __m128 vux = _mm_set1_ps(ux * k2), vuy = _mm_set1_ps(uy * k2);
  for (; a + 4 <= n; a += 4) {
    const __m128 v = _mm_add_ps(_mm_loadu_ps(f + a),
                                _mm_add_ps(_mm_mul_ps(vux, _mm_loadu_ps(tx + a)), _mm_mul_ps(vuy, _mm_loadu_ps(ty + a))));
    vbest = _mm_min_ps(vbest, v);
  }
  alignas(16) float lanes[4];
  _mm_store_ps(lanes, vbest);
  best = std::min(std::min(lanes[0], lanes[1]), std::min(lanes[2], lanes[3]));
#endif
  for (; a < n; ++a) best = std::min(best, f[a] + ((ux * k2) * tx[a] + (uy * k2) * ty[a]));
  return best;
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
  std::vector<float> tx, ty, fk;
  // The step's cost of f_{j−2} = a given (b, c), for the scalar walk back.
  const auto step_cost = [&](std::size_t j, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    const std::uint32_t ga = begin(j - 2) + a, gb = begin(j - 1) + b, gc = begin(j) + c;
    const Unit u = unit(p.x[gc] - p.x[gb], p.y[gc] - p.y[gb]), t = unit(p.x[ga] - p.x[gb], p.y[ga] - p.y[gb]);
    return layer[j - 1][std::size_t{b} * count(j - 2) + a] + ((u.x * k2) * t.x + (u.y * k2) * t.y);
  };
  for (std::size_t j = 2; j < n; ++j) {
    const std::uint32_t na = count(j - 2), nb = count(j - 1), nc = count(j);
    const std::uint32_t ba = begin(j - 2), bb = begin(j - 1), bc = begin(j);
    const Layer next = layer[j];
    std::fill(next.data, next.data + std::size_t{nc} * nb, kInf);
    tx.resize(na);
    ty.resize(na);
    fk.resize(na);
    for (std::uint32_t b = 0; b < nb; ++b) {
      const std::uint32_t gb = bb + b;
      const float* f = layer[j - 1].data + std::size_t{b} * na;
      if (std::all_of(f, f + na, [](float v) { return v == kInf; })) continue;
      float without = kInf;  // without smoothness the best predecessor does not depend on c
      for (std::uint32_t a = 0; a < na; ++a) without = std::min(without, f[a]);
      // With smoothness, κ₂·cos lies in [−κ₂, κ₂]: a predecessor more than 2κ₂ above the
      // cheapest can never win, whatever c is. Keeping only the others is exact.
      std::uint32_t kept = 0;
      if (k2 != 0)
        for (std::uint32_t a = 0; a < na; ++a) {
          if (!(f[a] <= without + 2 * k2)) continue;
          const Unit t = unit(p.x[ba + a] - p.x[gb], p.y[ba + a] - p.y[gb]);
          fk[kept] = f[a], tx[kept] = t.x, ty[kept] = t.y;
          ++kept;
        }
      for (std::uint32_t c = 0; c < nc; ++c) {
        const std::uint32_t gc = bc + c;
        float best = without;
        if (k2 != 0) {
          const Unit u = unit(p.x[gc] - p.x[gb], p.y[gc] - p.y[gb]);
          best = best_predecessor(fk.data(), tx.data(), ty.data(), kept, u.x, u.y, k2);
        }
        next[std::size_t{c} * nb + b] = best + p.cost[gc] + k1 * dist(gb, gc);
      }
    }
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
