#include "algorithms/scene_sdf.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

#include "algorithms/marching_cubes.hpp"

namespace sm::algo::scene {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

float length2(float x, float y) { return std::sqrt(x * x + y * y); }

float capped_cone(const Eigen::Vector3f& q, float r1, float r2, float hh) {
  const float qx = length2(q.x(), q.y()), qy = q.z();
  const float k1x = r2, k1y = hh, k2x = r2 - r1, k2y = 2 * hh;
  const float cax = qx - std::min(qx, qy < 0 ? r1 : r2), cay = std::abs(qy) - hh;
  const float t = std::clamp(((k1x - qx) * k2x + (k1y - qy) * k2y) / (k2x * k2x + k2y * k2y), 0.0f, 1.0f);
  const float cbx = qx - k1x + k2x * t, cby = qy - k1y + k2y * t;
  const float s = (cbx < 0 && cay < 0) ? -1.0f : 1.0f;
  return s * std::sqrt(std::min(cax * cax + cay * cay, cbx * cbx + cby * cby));
}

}  // namespace

float primitive_distance(const Primitive& p, const Eigen::Vector3f& x) {
  const Eigen::Vector3f q = p.rotation.transpose() * (x - p.center);
  const Eigen::Vector4f& a = p.params;
  switch (p.shape) {
    case Shape::box: {
      const Eigen::Vector3f d = q.cwiseAbs() - (a.head<3>().array() - a[3]).matrix();
      return d.cwiseMax(0.0f).norm() + std::min(d.maxCoeff(), 0.0f) - a[3];
    }
    case Shape::cylinder: {
      const float dr = length2(q.x(), q.y()) - (a[0] - a[2]), dz = std::abs(q.z()) - (a[1] - a[2]);
      return std::min(std::max(dr, dz), 0.0f) + length2(std::max(dr, 0.0f), std::max(dz, 0.0f)) - a[2];
    }
    case Shape::cone:
      return capped_cone(q, a[0], a[1], a[2]);
    case Shape::ellipsoid:
      return (q.cwiseQuotient(a.head<3>()).norm() - 1.0f) * a.head<3>().minCoeff();
    case Shape::capsule: {
      const float z = q.z() - std::clamp(q.z(), -a[1], a[1]);
      return std::sqrt(q.x() * q.x() + q.y() * q.y() + z * z) - a[0];
    }
    case Shape::torus:
      return length2(length2(q.x(), q.y()) - a[0], q.z()) - a[1];
  }
  return kInf;
}

Eigen::AlignedBox3f primitive_bounds(const Primitive& p) {
  const Eigen::Vector4f& a = p.params;
  Eigen::Vector3f half = Eigen::Vector3f::Zero();
  switch (p.shape) {
    case Shape::box: half = a.head<3>(); break;
    case Shape::cylinder: half = {a[0], a[0], a[1]}; break;
    case Shape::cone: half = {std::max(a[0], a[1]), std::max(a[0], a[1]), a[2]}; break;
    case Shape::ellipsoid: half = a.head<3>(); break;
    case Shape::capsule: half = {a[0], a[0], a[1] + a[0]}; break;
    case Shape::torus: half = {a[0] + a[1], a[0] + a[1], a[1]}; break;
  }
  const Eigen::Vector3f extent = p.rotation.cwiseAbs() * half;
  return {p.center - extent, p.center + extent};
}

Eigen::Vector3f primitive_normal(const Primitive& p, const Eigen::Vector3f& x) {
  constexpr float e = 5e-4f;  // tetrahedral central differences: four evaluations
  const Eigen::Vector3f k0(1, -1, -1), k1(-1, -1, 1), k2(-1, 1, -1), k3(1, 1, 1);
  const Eigen::Vector3f g = k0 * primitive_distance(p, x + e * k0) + k1 * primitive_distance(p, x + e * k1) +
                            k2 * primitive_distance(p, x + e * k2) + k3 * primitive_distance(p, x + e * k3);
  const float n = g.norm();
  return n > 0 ? Eigen::Vector3f(g / n) : Eigen::Vector3f::UnitZ();
}

void SceneSdf::add_solid(const Primitive& body, std::span<const Primitive> holes) {
  Solid s;
  s.first = static_cast<std::uint32_t>(prims.size());
  s.count = static_cast<std::uint32_t>(1 + holes.size());
  s.bounds = primitive_bounds(body);
  prims.push_back(body);
  prims.insert(prims.end(), holes.begin(), holes.end());
  solids.push_back(s);
}

float SceneSdf::solid_distance(std::uint32_t s, const Eigen::Vector3f& x) const {
  const Solid& solid = solids[s];
  float d = primitive_distance(prims[solid.first], x);
  for (std::uint32_t i = solid.first + 1; i < solid.first + solid.count; ++i)
    if (prims[i].detail >= resolution || prims[i].detail == 0.0f) d = std::max(d, -primitive_distance(prims[i], x));
  return d;
}

float SceneSdf::solid_distance(std::uint32_t s, const Eigen::Vector3f& x, std::uint32_t& attaining) const {
  const Solid& solid = solids[s];
  float d = primitive_distance(prims[solid.first], x);
  attaining = solid.first;
  for (std::uint32_t i = solid.first + 1; i < solid.first + solid.count; ++i) {
    if (prims[i].detail < resolution && prims[i].detail != 0.0f) continue;
    const float cut = -primitive_distance(prims[i], x);
    if (cut > d) {
      d = cut;
      attaining = i;
    }
  }
  return d;
}

float SceneSdf::distance(std::span<const std::uint32_t> use, const Eigen::Vector3f& x) const {
  float d = kInf;
  for (const std::uint32_t s : use) d = std::min(d, solid_distance(s, x));
  return d;
}

float SceneSdf::nearest(std::span<const std::uint32_t> use, const Eigen::Vector3f& x, std::uint32_t& prim) const {
  float d = kInf;
  prim = std::numeric_limits<std::uint32_t>::max();
  for (const std::uint32_t s : use) {
    std::uint32_t a = 0;
    const float v = solid_distance(s, x, a);
    if (v < d) {
      d = v;
      prim = a;
    }
  }
  return d;
}

namespace {

struct BandPart {
  std::vector<Eigen::Vector3i> blocks;
  std::vector<std::uint32_t> counts, candidates;
};

// Octree descent over blocks: a node survives when its centre is within its half-diagonal (plus
// one cell, so that every end of a crossed edge is evaluated exactly) of the surface; the solids
// kept are those whose bounds come near the node and that can be nearest somewhere inside it.
void descend(const SceneSdf& sdf, const Lattice& L, const Eigen::Vector3i& block_count, const Eigen::Vector3i& lo,
             int size, std::span<const std::uint32_t> parent, BandPart& out) {
  const double bw = L.h * L.block_size;
  const Eigen::Vector3d lattice_max = L.origin + L.h * (L.dims - Eigen::Vector3i::Ones()).cast<double>();
  const Eigen::Vector3f lo_w = (L.origin + bw * lo.cast<double>()).cast<float>();
  const Eigen::Vector3f hi_w = (L.origin + bw * (lo.array() + size).matrix().cast<double>()).cwiseMin(lattice_max).cast<float>();
  const float h = static_cast<float>(L.h);
  Eigen::AlignedBox3f box(lo_w.cwiseMax(L.observed.min() - Eigen::Vector3f::Constant(h)),
                          hi_w.cwiseMin(L.observed.max() + Eigen::Vector3f::Constant(h)));
  if (box.isEmpty()) return;
  const Eigen::AlignedBox3f reach(box.min() - Eigen::Vector3f::Constant(2 * h), box.max() + Eigen::Vector3f::Constant(2 * h));
  const Eigen::Vector3f c = box.center();
  const float r = 0.5f * box.diagonal().norm();
  std::vector<std::uint32_t> near;
  std::vector<float> value;
  float f = kInf;
  for (const std::uint32_t s : parent) {
    if (!sdf.solids[s].bounds.intersects(reach)) continue;
    near.push_back(s);
    value.push_back(sdf.solid_distance(s, c));
    f = std::min(f, value.back());
  }
  if (near.empty() || std::abs(f) > r + 1.01f * h) return;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < near.size(); ++i)
    if (value[i] - r <= f + r + 1e-6f) near[kept++] = near[i];
  near.resize(kept);
  if (size == 1) {
    out.blocks.push_back(lo);
    out.counts.push_back(static_cast<std::uint32_t>(near.size()));
    out.candidates.insert(out.candidates.end(), near.begin(), near.end());
    return;
  }
  const int half = size / 2;
  for (int d = 0; d < 8; ++d) {
    const Eigen::Vector3i child = lo + half * Eigen::Vector3i(d & 1, (d >> 1) & 1, (d >> 2) & 1);
    if ((child.array() < block_count.array()).all()) descend(sdf, L, block_count, child, half, near, out);
  }
}

}  // namespace

BandBlocks narrow_band_blocks(const SceneSdf& sdf, const Lattice& L) {
  const Eigen::Vector3i block_count = (L.dims - Eigen::Vector3i::Ones() + Eigen::Vector3i::Constant(L.block_size - 1)) / L.block_size;
  constexpr int kTop = 8;  // blocks per top-level node edge
  std::vector<Eigen::Vector3i> tops;
  for (int z = 0; z < block_count.z(); z += kTop)
    for (int y = 0; y < block_count.y(); y += kTop)
      for (int x = 0; x < block_count.x(); x += kTop) tops.emplace_back(x, y, z);
  std::vector<std::uint32_t> all(sdf.solids.size());
  std::iota(all.begin(), all.end(), 0u);
  std::vector<BandPart> parts(tops.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tops.size(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) descend(sdf, L, block_count, tops[i], kTop, all, parts[i]);
  });
  // Gather, then order the blocks as marching cubes does.
  std::vector<Eigen::Vector3i> blocks;
  std::vector<std::uint32_t> begin, count, cands;
  for (const BandPart& p : parts) {
    std::size_t at = cands.size();
    for (std::size_t i = 0; i < p.blocks.size(); ++i) {
      blocks.push_back(p.blocks[i]);
      begin.push_back(static_cast<std::uint32_t>(at));
      count.push_back(p.counts[i]);
      at += p.counts[i];
    }
    cands.insert(cands.end(), p.candidates.begin(), p.candidates.end());
  }
  std::vector<std::uint32_t> order(blocks.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return marching_cubes_block_less(blocks[a], blocks[b]); });
  BandBlocks out;
  out.blocks.reserve(blocks.size());
  out.offsets.reserve(blocks.size() + 1);
  out.offsets.push_back(0);
  out.candidates.reserve(cands.size());
  for (const std::uint32_t i : order) {
    out.blocks.push_back(blocks[i]);
    out.candidates.insert(out.candidates.end(), cands.begin() + begin[i], cands.begin() + begin[i] + count[i]);
    out.offsets.push_back(static_cast<std::uint32_t>(out.candidates.size()));
  }
  return out;
}

void sample_block(const SceneSdf& sdf, const Lattice& L, std::span<const std::uint32_t> candidates,
                  const Eigen::Vector3i& block, std::span<float> samples) {
  const int B = L.block_size, P = B + 1, S = B / 2;
  const Eigen::Vector3i g0 = block * B;
  // Lattice positions per axis, computed from global indices so every block agrees.
  std::array<std::array<float, 17>, 3> coord{};
  std::array<std::array<bool, 17>, 3> seen{};
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i < P; ++i) {
      coord[a][i] = static_cast<float>(L.origin[a] + L.h * (g0[a] + i));
      seen[a][i] = coord[a][i] >= L.observed.min()[a] && coord[a][i] <= L.observed.max()[a];
    }
  // Pass 1: the centre of every 2×2×2-cell sub-block, exactly, and the solids that can be
  // nearest inside it (1-Lipschitz: a solid more than 2r above the minimum at the centre can't).
  thread_local std::vector<float> centre;
  thread_local std::vector<std::uint32_t> kept, kept_begin;
  thread_local std::vector<float> value;
  centre.resize(static_cast<std::size_t>(S * S * S));
  kept.clear();
  kept_begin.assign(static_cast<std::size_t>(S * S * S) + 1, 0);
  const float h = static_cast<float>(L.h);
  const float r = std::sqrt(3.0f) * h;  // sub-block centre to its farthest sample
  value.resize(candidates.size());
  for (int sz = 0, i = 0; sz < S; ++sz)
    for (int sy = 0; sy < S; ++sy)
      for (int sx = 0; sx < S; ++sx, ++i) {
        const Eigen::Vector3f c(coord[0][2 * sx + 1], coord[1][2 * sy + 1], coord[2][2 * sz + 1]);
        float f = kInf;
        for (std::size_t k = 0; k < candidates.size(); ++k) f = std::min(f, value[k] = sdf.solid_distance(candidates[k], c));
        centre[static_cast<std::size_t>(i)] = f;
        if (std::abs(f) <= r + 1.01f * h)
          for (std::size_t k = 0; k < candidates.size(); ++k)
            if (value[k] - r <= f + r + 1e-6f) kept.push_back(candidates[k]);
        kept_begin[static_cast<std::size_t>(i) + 1] = static_cast<std::uint32_t>(kept.size());
      }
  // Pass 2: a sample is evaluated exactly only if no sub-block centre proves |f| > h there (so
  // it cannot be the end of a crossed edge); otherwise it gets the bound, which has the right
  // sign. The strongest bound comes from the containing centre of largest |f|: a separable
  // max-by-magnitude filter over the (up to 2 per axis) sub-blocks holding each sample.
  auto stronger = [](float a, float b) { return std::abs(b) > std::abs(a) ? b : a; };
  thread_local std::vector<float> m1, m2, m3;
  m1.resize(static_cast<std::size_t>(S * S * P));
  m2.resize(static_cast<std::size_t>(S * P * P));
  m3.resize(static_cast<std::size_t>(P * P * P));
  auto lo = [](int i) { return std::max(0, (i - 1) / 2); };  // sub-blocks along an axis holding
  auto hi = [S](int i) { return std::min(S - 1, i / 2); };    // lattice index i: lo(i)..hi(i)
  for (int sz = 0; sz < S; ++sz)
    for (int sy = 0; sy < S; ++sy)
      for (int x = 0; x < P; ++x) {
        float v = centre[static_cast<std::size_t>((sz * S + sy) * S + lo(x))];
        if (hi(x) != lo(x)) v = stronger(v, centre[static_cast<std::size_t>((sz * S + sy) * S + hi(x))]);
        m1[static_cast<std::size_t>((sz * S + sy) * P + x)] = v;
      }
  for (int sz = 0; sz < S; ++sz)
    for (int y = 0; y < P; ++y)
      for (int x = 0; x < P; ++x) {
        float v = m1[static_cast<std::size_t>((sz * S + lo(y)) * P + x)];
        if (hi(y) != lo(y)) v = stronger(v, m1[static_cast<std::size_t>((sz * S + hi(y)) * P + x)]);
        m2[static_cast<std::size_t>((sz * P + y) * P + x)] = v;
      }
  for (int z = 0; z < P; ++z)
    for (int y = 0; y < P; ++y)
      for (int x = 0; x < P; ++x) {
        float v = m2[static_cast<std::size_t>((lo(z) * P + y) * P + x)];
        if (hi(z) != lo(z)) v = stronger(v, m2[static_cast<std::size_t>((hi(z) * P + y) * P + x)]);
        m3[static_cast<std::size_t>((z * P + y) * P + x)] = v;
      }
  const float unknown = std::numeric_limits<float>::quiet_NaN();
  const float limit = 1.01f * h;
  const float delta[4] = {0.0f, h, std::sqrt(2.0f) * h, std::sqrt(3.0f) * h};
  for (int z = 0; z < P; ++z)
    for (int y = 0; y < P; ++y)
      for (int x = 0; x < P; ++x) {
        const auto n = static_cast<std::size_t>((z * P + y) * P + x);
        if (!(seen[0][x] && seen[1][y] && seen[2][z])) {
          samples[n] = unknown;
          continue;
        }
        const int even = (x % 2 == 0) + (y % 2 == 0) + (z % 2 == 0);
        const float f = m3[n], bound = std::abs(f) - delta[even];
        if (bound > limit) {
          samples[n] = f > 0 ? bound : -bound;
          continue;
        }
        const auto i = static_cast<std::size_t>((hi(z) * S + hi(y)) * S + hi(x));
        if (even == 0) {
          samples[n] = centre[i];
        } else {
          // Every sub-block holding the sample is near the surface, so each has its kept list.
          samples[n] = sdf.distance(std::span<const std::uint32_t>(kept.data() + kept_begin[i], kept.data() + kept_begin[i + 1]),
                                    Eigen::Vector3f(coord[0][x], coord[1][y], coord[2][z]));
        }
      }
}

std::size_t count_crossed_edges(const SceneSdf& sdf, const Lattice& L, std::span<const std::uint32_t> candidates,
                                const Eigen::Vector3i& block) {
  const int B = L.block_size, P = B + 1;
  thread_local std::vector<float> s;
  s.resize(static_cast<std::size_t>(P * P * P));
  sample_block(sdf, L, candidates, block, s);
  const Eigen::Vector3i g0 = block * B;
  const int stride[3] = {1, P, P * P};
  std::size_t n = 0;
  for (int z = 0; z < B; ++z)
    for (int y = 0; y < B; ++y)
      for (int x = 0; x < B; ++x) {
        const int i = (z * P + y) * P + x;
        const Eigen::Vector3i g = g0 + Eigen::Vector3i(x, y, z);
        if ((g.array() >= L.dims.array() - 1).any()) continue;
        const float f = s[static_cast<std::size_t>(i)];
        if (std::isnan(f)) continue;
        for (int a = 0; a < 3; ++a) {
          const float e = s[static_cast<std::size_t>(i + stride[a])];
          n += !std::isnan(e) && ((f < 0) != (e < 0));
        }
      }
  return n;
}

}  // namespace sm::algo::scene
