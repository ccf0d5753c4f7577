#include "algorithms/marching_cubes.hpp"
#include "algorithms/page_memory.hpp"

#include <sys/mman.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <tuple>

namespace sm::algo {

namespace {

// ---- the case table, derived from per-face rules ----
//
// For each sign configuration, every cube face with crossed edges contributes oriented segments
// between its crossing points: one when the face has two crossings; two when it has four (two
// diagonally opposite inside corners), each cutting off one inside corner. Segments are oriented
// so that the inside corner they separate lies to their right seen from outside the cube, which
// makes each surface patch's boundary run counter-clockwise around its outward (increasing-field)
// normal. Each crossed edge lies on two faces, so it starts one segment and ends another: the
// segments form closed loops, and each loop is fanned into triangles. A face shared by two cubes
// has the same signs in both, hence the same segments (reversed), so neighbouring cells match.

Eigen::Vector3d corner_position(int c) { return Eigen::Vector3d(c & 1, (c >> 1) & 1, (c >> 2) & 1); }

std::array<int, 2> edge_corners(int e) {
  const int a = e / 4;
  int b = (a + 1) % 3, c = (a + 2) % 3;
  if (b > c) std::swap(b, c);
  const int lower = ((e & 1) << b) | (((e >> 1) & 1) << c);
  return {lower, lower | (1 << a)};
}

Eigen::Vector3d edge_midpoint(int e) {
  const auto [c0, c1] = edge_corners(e);
  return 0.5 * (corner_position(c0) + corner_position(c1));
}

void derivation_failed(int config, const char* what) {
  throw std::logic_error("marching cubes table derivation: case " + std::to_string(config) + ": " + what);
}

MarchingCubesCase derive_case(int config) {
  auto inside = [&](int c) { return (config >> c) & 1; };
  MarchingCubesCase out;
  for (int e = 0; e < 12; ++e) {
    const auto [c0, c1] = edge_corners(e);
    if (inside(c0) != inside(c1)) out.edge_mask = static_cast<std::uint16_t>(out.edge_mask | (1u << e));
  }
  std::array<int, 12> next;
  next.fill(-1);
  std::array<int, 12> in_degree{};
  for (int a = 0; a < 3; ++a)
    for (int s = 0; s < 2; ++s) {
      Eigen::Vector3d outward = Eigen::Vector3d::Zero();
      outward[a] = s ? 1.0 : -1.0;
      auto on_face = [&](int c) { return ((c >> a) & 1) == s; };
      auto add_segment = [&](int p, int q, int inside_corner) {
        const Eigen::Vector3d P = edge_midpoint(p), Q = edge_midpoint(q), I = corner_position(inside_corner);
        if ((Q - P).cross(I - P).dot(outward) > 0) std::swap(p, q);
        if (next[p] != -1) derivation_failed(config, "an edge starts two segments");
        next[p] = q;
        ++in_degree[q];
      };
      std::vector<int> crossed;
      for (int e = 0; e < 12; ++e) {
        const auto [c0, c1] = edge_corners(e);
        if (e / 4 != a && on_face(c0) && on_face(c1) && ((out.edge_mask >> e) & 1)) crossed.push_back(e);
      }
      if (crossed.empty()) continue;
      if (crossed.size() == 2) {
        int any_inside = -1;
        for (int c = 0; c < 8; ++c)
          if (on_face(c) && inside(c)) any_inside = c;
        add_segment(crossed[0], crossed[1], any_inside);
      } else if (crossed.size() == 4) {
        for (int c = 0; c < 8; ++c) {
          if (!on_face(c) || !inside(c)) continue;
          std::vector<int> at_corner;  // the two face edges meeting at this inside corner
          for (int e : crossed) {
            const auto [c0, c1] = edge_corners(e);
            if (c0 == c || c1 == c) at_corner.push_back(e);
          }
          if (at_corner.size() != 2) derivation_failed(config, "an ambiguous face without two edges at a corner");
          add_segment(at_corner[0], at_corner[1], c);
        }
      } else {
        derivation_failed(config, "a face with an odd number of crossings");
      }
    }
  std::array<bool, 12> used{};
  for (int e = 0; e < 12; ++e) {
    if (!((out.edge_mask >> e) & 1) || used[e]) continue;
    if (next[e] == -1 || in_degree[e] != 1) derivation_failed(config, "a crossed edge outside a single loop");
    std::vector<int> loop{e};
    used[e] = true;
    for (int cur = next[e]; cur != e; cur = next[cur]) {
      if (used[cur] || cur == -1) derivation_failed(config, "segments do not close into loops");
      loop.push_back(cur);
      used[cur] = true;
    }
    for (std::size_t i = 1; i + 1 < loop.size(); ++i) {
      if (out.triangle_count >= 12) derivation_failed(config, "more than 12 triangles");
      std::uint8_t* t = &out.triangles[3 * out.triangle_count++];
      t[0] = static_cast<std::uint8_t>(loop[0]);
      t[1] = static_cast<std::uint8_t>(loop[i]);
      t[2] = static_cast<std::uint8_t>(loop[i + 1]);
    }
  }
  return out;
}

std::array<MarchingCubesCase, 256> derive_cases() {
  std::array<MarchingCubesCase, 256> cases;
  for (int k = 0; k < 256; ++k) cases[k] = derive_case(k);
  return cases;
}

// ---- meshing ----

constexpr std::uint32_t kForeign = 0x80000000u;
constexpr std::uint32_t kOrphan = 0xffffffffu;
constexpr std::int32_t kUnset = -1, kMarked = -2;
constexpr double kMinT = 1e-3;  // keeps vertices off lattice points: no coincident vertices

// A vertex on an edge that the block's cells use but a +x/+y/+z neighbour block owns.
struct Foreign {
  float position[3] = {0, 0, 0};  // for when it turns out an orphan
  std::uint32_t vertex = kOrphan;
  std::uint16_t owner_edge = 0;  // local edge index in the owner block's frame
  std::uint8_t neighbour = 0;    // bit 0: +x, bit 1: +y, bit 2: +z
};

constexpr std::size_t kHugePage = std::size_t{2} << 20;

// A bump allocator over huge-page-backed segments, one per thread: the per-block meshes live
// until the blocks are stitched, and thousands of small fresh vectors would pay a page fault
// per 4 KiB (and a malloc each).
class Arena {
 public:
  template <typename T>
  std::span<T> take(std::size_t n) {
    const std::size_t bytes = (n * sizeof(T) + 15) & ~std::size_t{15};
    if (segments_.empty() || used_ + bytes > size_) {
      size_ = (std::max(kSegment, bytes) + kHugePage - 1) & ~(kHugePage - 1);
      void* p = std::aligned_alloc(kHugePage, size_);
      if (!p) throw std::bad_alloc();
      advise_huge_pages(p, size_);
      segments_.emplace_back(static_cast<std::byte*>(p));
      used_ = 0;
    }
    T* out = reinterpret_cast<T*>(segments_.back().get() + used_);
    used_ += bytes;
    return {out, n};
  }

 private:
  static constexpr std::size_t kSegment = std::size_t{16} << 20;
  struct Free {
    void operator()(std::byte* p) const { std::free(p); }
  };
  std::vector<std::unique_ptr<std::byte, Free>> segments_;
  std::size_t used_ = 0, size_ = 0;
};

struct BlockMesh {
  std::span<std::uint16_t> owned;      // sorted local edge indices of the block's own vertices
  std::span<float> positions;          // 3 per owned vertex
  std::span<std::uint32_t> triangles;  // 3 per triangle: owned index, or kForeign | foreign index
  std::span<Foreign> foreign;
};

struct Scratch {
  std::vector<float> samples;
  std::vector<std::uint32_t> inside, unknown;  // per (y, z) row of samples: bit x
  std::vector<std::int32_t> map;    // local edge index → owned index / kForeign | foreign index
  std::vector<std::uint16_t> touched;
  std::vector<std::pair<std::uint32_t, std::uint8_t>> cells;  // (lowest point index, case)
};

struct Context {
  const MarchingCubesOptions& o;
  const std::array<MarchingCubesCase, 256>& cases;
  const std::vector<Eigen::Vector3i>& blocks;
  const MarchingCubesSampler& sample;
  int P = 0;                          // samples per block edge, block_size + 1
  std::array<int, 8> corner_offset{};  // corner → sample index offset
  std::array<int, 12> edge_offset{};   // edge → local edge index offset
};

void mesh_block(const Context& ctx, std::size_t bi, Scratch& s, Arena& arena, BlockMesh& out) {
  const int B = ctx.o.block_size, P = ctx.P;
  const Eigen::Vector3i& block = ctx.blocks[bi];
  ctx.sample(bi, block, std::span<float>(s.samples));
  const float iso = ctx.o.iso_value;
  for (int row = 0; row < P * P; ++row) {
    std::uint32_t in = 0, unknown = 0;
    const float* v = s.samples.data() + row * P;
    for (int x = 0; x < P; ++x) {
      unknown |= static_cast<std::uint32_t>(std::isnan(v[x])) << x;
      in |= static_cast<std::uint32_t>(v[x] < iso) << x;
    }
    s.inside[row] = in;
    s.unknown[row] = unknown;
  }
  const Eigen::Vector3i g0 = block * B;
  const Eigen::Vector3i cells_here = (ctx.o.dims - Eigen::Vector3i::Ones() - g0).cwiseMin(B);
  const std::uint32_t row_cells = (1u << cells_here.x()) - 1;
  s.cells.clear();
  s.touched.clear();
  std::size_t triangles = 0;
  for (int z = 0; z < cells_here.z(); ++z)
    for (int y = 0; y < cells_here.y(); ++y) {
      // The four sample rows around this row of cells; a cell is crossed when some but not all of
      // its corners are inside, and skipped when a corner is unknown.
      const int r00 = z * P + y, r10 = r00 + 1, r01 = r00 + P, r11 = r01 + 1;
      const std::uint32_t i00 = s.inside[r00], i10 = s.inside[r10], i01 = s.inside[r01], i11 = s.inside[r11];
      const std::uint32_t any = i00 | i10 | i01 | i11, all = i00 & i10 & i01 & i11;
      const std::uint32_t unknown = s.unknown[r00] | s.unknown[r10] | s.unknown[r01] | s.unknown[r11];
      std::uint32_t crossed = (any | (any >> 1)) & ~(all & (all >> 1)) & ~(unknown | (unknown >> 1)) & row_cells;
      for (; crossed; crossed &= crossed - 1) {
        const int x = std::countr_zero(crossed);
        const int config = static_cast<int>(((i00 >> x) & 3) | (((i10 >> x) & 3) << 2) | (((i01 >> x) & 3) << 4) |
                                            (((i11 >> x) & 3) << 6));
        const int n0 = (z * P + y) * P + x;
        s.cells.emplace_back(static_cast<std::uint32_t>(n0), static_cast<std::uint8_t>(config));
        triangles += ctx.cases[config].triangle_count;
        for (unsigned mask = ctx.cases[config].edge_mask; mask; mask &= mask - 1) {
          const int le = n0 * 3 + ctx.edge_offset[std::countr_zero(mask)];
          if (s.map[le] == kUnset) {
            s.map[le] = kMarked;
            s.touched.push_back(static_cast<std::uint16_t>(le));
          }
        }
      }
    }
  std::sort(s.touched.begin(), s.touched.end());
  const int stride[3] = {1, P, P * P};
  const double h = ctx.o.voxel_size;
  std::size_t owned = 0;
  for (const std::uint16_t le : s.touched) {
    const int n = le / 3;
    owned += (n % P) < B && (n / P) % P < B && n / (P * P) < B;
  }
  out.owned = arena.take<std::uint16_t>(owned);
  out.positions = arena.take<float>(3 * owned);
  out.foreign = arena.take<Foreign>(s.touched.size() - owned);
  out.triangles = arena.take<std::uint32_t>(3 * triangles);
  std::size_t next_owned = 0, next_foreign = 0;
  for (const std::uint16_t le : s.touched) {
    const int n = le / 3, a = le % 3;
    const int x = n % P, y = (n / P) % P, z = n / (P * P);
    const float f0 = s.samples[n], f1 = s.samples[n + stride[a]];
    double t = (static_cast<double>(iso) - f0) / (static_cast<double>(f1) - f0);
    t = std::isfinite(t) ? std::clamp(t, kMinT, 1.0 - kMinT) : 0.5;
    Eigen::Vector3d g = (g0 + Eigen::Vector3i(x, y, z)).cast<double>();
    g[a] += t;
    const Eigen::Vector3d p = ctx.o.origin + h * g;
    float* position;
    if (x < B && y < B && z < B) {
      s.map[le] = static_cast<std::int32_t>(next_owned);
      out.owned[next_owned] = le;
      position = &out.positions[3 * next_owned++];
    } else {
      Foreign& f = out.foreign[next_foreign];
      f.vertex = kOrphan;
      f.neighbour = static_cast<std::uint8_t>((x == B) | ((y == B) << 1) | ((z == B) << 2));
      const int ox = x - (f.neighbour & 1) * B, oy = y - ((f.neighbour >> 1) & 1) * B,
                oz = z - ((f.neighbour >> 2) & 1) * B;
      f.owner_edge = static_cast<std::uint16_t>(((oz * P + oy) * P + ox) * 3 + a);
      s.map[le] = static_cast<std::int32_t>(kForeign | next_foreign++);
      position = f.position;
    }
    position[0] = static_cast<float>(p.x());
    position[1] = static_cast<float>(p.y());
    position[2] = static_cast<float>(p.z());
  }
  std::size_t next = 0;
  for (const auto& [n0, config] : s.cells) {
    const MarchingCubesCase& c = ctx.cases[config];
    for (int i = 0; i < 3 * c.triangle_count; ++i)
      out.triangles[next++] = static_cast<std::uint32_t>(s.map[n0 * 3 + ctx.edge_offset[c.triangles[i]]]);
  }
  for (const std::uint16_t le : s.touched) s.map[le] = kUnset;
}

}  // namespace

std::string MarchingCubesOptions::validate() const {
  if (!(voxel_size > 0.0) || !std::isfinite(voxel_size)) return "voxel_size must be positive and finite";
  if (!origin.allFinite()) return "origin must be finite";
  if ((dims.array() < 2).any()) return "dims must be at least 2 along each axis";
  if (static_cast<double>(dims.x()) * dims.y() * dims.z() * 3 > 9.0e18) return "dims too large";
  if (block_size < 1 || block_size > 16) return "block_size must lie in 1..16";
  if (!std::isfinite(iso_value)) return "iso_value must be finite";
  return {};
}

bool marching_cubes_block_less(const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
  return std::tie(a.z(), a.y(), a.x()) < std::tie(b.z(), b.y(), b.x());
}

const std::array<MarchingCubesCase, 256>& marching_cubes_cases() {
  static const std::array<MarchingCubesCase, 256> cases = derive_cases();
  return cases;
}

std::array<int, 2> marching_cubes_edge_corners(int edge) { return edge_corners(edge); }

MarchingCubesResult marching_cubes(const MarchingCubesOptions& options, std::span<const Eigen::Vector3i> blocks_in,
                                   const MarchingCubesSampler& sample) {
  if (const std::string e = options.validate(); !e.empty()) throw std::invalid_argument("marching_cubes: " + e);
  MarchingCubesResult result;
  std::vector<Eigen::Vector3i>& blocks = result.blocks;
  blocks.assign(blocks_in.begin(), blocks_in.end());
  auto equal = [](const Eigen::Vector3i& a, const Eigen::Vector3i& b) { return a == b; };
  if (!std::is_sorted(blocks.begin(), blocks.end(), marching_cubes_block_less) ||
      std::adjacent_find(blocks.begin(), blocks.end(), equal) != blocks.end()) {
    std::sort(blocks.begin(), blocks.end(), marching_cubes_block_less);
    blocks.erase(std::unique(blocks.begin(), blocks.end(), equal), blocks.end());
  }
  const int B = options.block_size;
  for (const auto& b : blocks)
    if ((b.array() < 0).any() || (b.array() * B >= options.dims.array() - 1).any())
      throw std::invalid_argument("marching_cubes: block (" + std::to_string(b.x()) + ", " + std::to_string(b.y()) +
                                  ", " + std::to_string(b.z()) + ") lies outside the lattice");

  Context ctx{options, marching_cubes_cases(), blocks, sample};
  ctx.P = B + 1;
  for (int c = 0; c < 8; ++c) ctx.corner_offset[c] = (c & 1) + ((c >> 1) & 1) * ctx.P + ((c >> 2) & 1) * ctx.P * ctx.P;
  for (int e = 0; e < 12; ++e) ctx.edge_offset[e] = ctx.corner_offset[edge_corners(e)[0]] * 3 + e / 4;

  const std::size_t nb = blocks.size();
  std::vector<BlockMesh> meshes(nb);
  tbb::enumerable_thread_specific<Arena> arenas;
  const std::size_t samples = static_cast<std::size_t>(ctx.P) * ctx.P * ctx.P;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nb, 8), [&](const tbb::blocked_range<std::size_t>& r) {
    Scratch s;
    s.samples.resize(samples);
    s.inside.resize(static_cast<std::size_t>(ctx.P) * ctx.P);
    s.unknown.resize(static_cast<std::size_t>(ctx.P) * ctx.P);
    s.map.assign(samples * 3, kUnset);
    Arena& arena = arenas.local();
    for (std::size_t bi = r.begin(); bi != r.end(); ++bi) mesh_block(ctx, bi, s, arena, meshes[bi]);
  });

  // Owned vertices are numbered block by block; a foreign reference finds its owner's vertex, or
  // (owner block absent, or its cells did not use the edge) becomes an orphan vertex appended once.
  std::vector<std::size_t> vertex_base(nb + 1, 0), face_base(nb + 1, 0);
  for (std::size_t bi = 0; bi < nb; ++bi) {
    vertex_base[bi + 1] = vertex_base[bi] + meshes[bi].owned.size();
    face_base[bi + 1] = face_base[bi] + meshes[bi].triangles.size() / 3;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nb, 64), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t bi = r.begin(); bi != r.end(); ++bi) {
      std::array<std::int64_t, 8> neighbour;
      neighbour.fill(-1);
      for (auto& f : meshes[bi].foreign) {
        std::int64_t& owner = neighbour[f.neighbour];
        if (owner == -1) {
          const Eigen::Vector3i want =
              blocks[bi] + Eigen::Vector3i(f.neighbour & 1, (f.neighbour >> 1) & 1, (f.neighbour >> 2) & 1);
          const auto it = std::lower_bound(blocks.begin(), blocks.end(), want, marching_cubes_block_less);
          owner = (it != blocks.end() && *it == want) ? it - blocks.begin() : -2;
        }
        if (owner < 0) continue;
        const auto& owned = meshes[owner].owned;
        const auto it = std::lower_bound(owned.begin(), owned.end(), f.owner_edge);
        if (it != owned.end() && *it == f.owner_edge)
          f.vertex = static_cast<std::uint32_t>(vertex_base[owner] + (it - owned.begin()));
      }
    }
  });
  struct OrphanRef {
    std::uint64_t key;
    std::uint32_t block, index;
  };
  std::vector<OrphanRef> orphans;
  for (std::size_t bi = 0; bi < nb; ++bi)
    for (std::size_t i = 0; i < meshes[bi].foreign.size(); ++i) {
      const Foreign& f = meshes[bi].foreign[i];
      if (f.vertex != kOrphan) continue;
      const int n = f.owner_edge / 3, P = ctx.P;
      const Eigen::Vector3i owner = blocks[bi] + Eigen::Vector3i(f.neighbour & 1, (f.neighbour >> 1) & 1, (f.neighbour >> 2) & 1);
      const Eigen::Vector3i g = owner * B + Eigen::Vector3i(n % P, (n / P) % P, n / (P * P));
      const auto& d = options.dims;
      const std::uint64_t key = ((static_cast<std::uint64_t>(g.z()) * d.y() + g.y()) * d.x() + g.x()) * 3 + f.owner_edge % 3;
      orphans.push_back({key, static_cast<std::uint32_t>(bi), static_cast<std::uint32_t>(i)});
    }
  std::sort(orphans.begin(), orphans.end(), [](const OrphanRef& a, const OrphanRef& b) {
    return std::tie(a.key, a.block, a.index) < std::tie(b.key, b.block, b.index);
  });
  std::vector<std::uint32_t> orphan_first;  // index into orphans of each orphan vertex's first reference
  for (std::size_t i = 0; i < orphans.size(); ++i) {
    if (i == 0 || orphans[i].key != orphans[i - 1].key) orphan_first.push_back(static_cast<std::uint32_t>(i));
    meshes[orphans[i].block].foreign[orphans[i].index].vertex =
        static_cast<std::uint32_t>(vertex_base[nb] + orphan_first.size() - 1);
  }
  const std::size_t vertex_count = vertex_base[nb] + orphan_first.size();
  const std::size_t face_count = face_base[nb];
  if (vertex_count >= kForeign) throw std::invalid_argument("marching_cubes: more than 2^31 vertices");

  result.positions.resize(static_cast<Eigen::Index>(vertex_count), 3);
  result.faces.resize(static_cast<Eigen::Index>(face_count), 3);
  advise_huge_pages(result.positions.data(), vertex_count * 3 * sizeof(float));
  advise_huge_pages(result.faces.data(), face_count * 3 * sizeof(std::uint32_t));
  if (options.vertex_blocks) result.vertex_block.resize(vertex_count);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nb, 64), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t bi = r.begin(); bi != r.end(); ++bi) {
      const BlockMesh& m = meshes[bi];
      std::copy(m.positions.begin(), m.positions.end(), result.positions.data() + 3 * vertex_base[bi]);
      if (options.vertex_blocks)
        std::fill_n(result.vertex_block.begin() + static_cast<std::ptrdiff_t>(vertex_base[bi]), m.owned.size(),
                    static_cast<std::uint32_t>(bi));
      std::uint32_t* out = result.faces.data() + 3 * face_base[bi];
      for (std::size_t i = 0; i < m.triangles.size(); ++i) {
        const std::uint32_t r = m.triangles[i];
        out[i] = (r & kForeign) ? m.foreign[r & ~kForeign].vertex : static_cast<std::uint32_t>(vertex_base[bi] + r);
      }
    }
  });
  for (std::size_t u = 0; u < orphan_first.size(); ++u) {
    const OrphanRef& o = orphans[orphan_first[u]];
    const Foreign& f = meshes[o.block].foreign[o.index];
    const std::size_t v = vertex_base[nb] + u;
    for (int k = 0; k < 3; ++k) result.positions(static_cast<Eigen::Index>(v), k) = f.position[k];
    if (options.vertex_blocks) result.vertex_block[v] = o.block;
  }
  return result;
}

}  // namespace sm::algo
