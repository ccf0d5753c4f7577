#include "algorithms/scene_generator.hpp"

#include <sys/mman.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "algorithms/marching_cubes.hpp"
#include "algorithms/scene_models.hpp"
#include "algorithms/scene_sdf.hpp"

namespace sm::algo {

namespace {

using namespace scene;

constexpr std::string_view kCategories[] = {
    "book",    "books",  "bookshelf", "box",      "cabinet",   "ceiling", "chair",  "coffee table", "cup",
    "desk",    "door",   "floor",     "keyboard", "lamp",      "monitor", "office chair", "picture", "pillow",
    "plant",   "sofa",   "table",     "trash can", "wall",     "whiteboard", "window"};

constexpr int kBlock = 8;
constexpr double kTolerance = 0.04;  // accept a pass within 4 % (the promise is 5 %)
constexpr double kTypicalArea = 130.0;  // m² of surface in a furnished room, for the first guess

// ---- hashing and noise (pure functions of their inputs: parallel loops stay deterministic) ----

std::uint64_t mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}
float hash01(std::uint64_t x) { return static_cast<float>(mix(x) >> 40) * 0x1.0p-24f; }

std::uint64_t lattice_key(std::uint64_t seed, int x, int y, int z) {
  return seed ^ (static_cast<std::uint64_t>(static_cast<std::int64_t>(x)) * 0x9e3779b97f4a7c15ull) ^
         (static_cast<std::uint64_t>(static_cast<std::int64_t>(y)) * 0xc2b2ae3d27d4eb4full) ^
         (static_cast<std::uint64_t>(static_cast<std::int64_t>(z)) * 0x165667b19e3779f9ull);
}

// Value noise in [0, 1]: hashed lattice values, smoothstep-weighted trilinear interpolation.
float value_noise(const Eigen::Vector3f& p, std::uint64_t seed) {
  const float fx = std::floor(p.x()), fy = std::floor(p.y()), fz = std::floor(p.z());
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy), iz = static_cast<int>(fz);
  auto s = [](float t) { return t * t * (3 - 2 * t); };
  const float tx = s(p.x() - fx), ty = s(p.y() - fy), tz = s(p.z() - fz);
  float c[2][2][2];
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx) c[dz][dy][dx] = hash01(lattice_key(seed, ix + dx, iy + dy, iz + dz));
  auto lerp = [](float a, float b, float t) { return a + (b - a) * t; };
  const float y0 = lerp(lerp(c[0][0][0], c[0][0][1], tx), lerp(c[0][1][0], c[0][1][1], tx), ty);
  const float y1 = lerp(lerp(c[1][0][0], c[1][0][1], tx), lerp(c[1][1][0], c[1][1][1], tx), ty);
  return lerp(y0, y1, tz);
}

float fbm(const Eigen::Vector3f& p, std::uint64_t seed, int octaves) {
  float sum = 0, amp = 1, norm = 0;
  Eigen::Vector3f q = p;
  for (int i = 0; i < octaves; ++i) {
    sum += amp * value_noise(q, seed + static_cast<std::uint64_t>(i));
    norm += amp;
    amp *= 0.5f;
    q *= 2.03f;
  }
  return sum / norm;
}

float fract(float x) { return x - std::floor(x); }

// Albedo of a material at texture coordinate tc (object frame, metres, offset per instance).
Eigen::Vector3f albedo(const Material& m, const Eigen::Vector3f& tc, std::uint64_t seed) {
  Eigen::Vector3f a = m.albedo;
  const float g = m.grain;
  auto signed_noise = [&](const Eigen::Vector3f& p, std::uint64_t s) { return 2.0f * value_noise(p, s) - 1.0f; };
  switch (m.pattern) {
    case Pattern::plain:
      a *= 1.0f + g * signed_noise(tc / m.scale, seed);
      break;
    case Pattern::paint:
      a *= 1.0f + g * (2.0f * fbm(tc / m.scale, seed, 2) - 1.0f);
      break;
    case Pattern::wood: {
      const float streak = signed_noise(Eigen::Vector3f(tc.x() / 0.25f, tc.y() / m.scale, tc.z() / m.scale), seed);
      a *= 1.0f + g * streak + 0.04f * signed_noise(tc / 0.08f, seed + 3);
      break;
    }
    case Pattern::planks: {
      const float board = std::floor(tc.y() / 0.16f);
      const float offset = 1.3f * hash01(static_cast<std::uint64_t>(static_cast<std::int64_t>(board)) ^ seed);
      const float along = (tc.x() + offset) / 1.3f;
      const auto piece = lattice_key(seed, static_cast<int>(board), static_cast<int>(std::floor(along)), 0);
      a *= 0.92f + 0.16f * hash01(piece);
      const float streak = signed_noise(Eigen::Vector3f(tc.x() / 0.3f, tc.y() / m.scale, 0.0f), seed + 1);
      a *= 1.0f + g * streak;
      if (fract(tc.y() / 0.16f) < 0.025f || fract(along) < 0.004f) a *= 0.72f;
      break;
    }
    case Pattern::tiles: {
      const float u = fract(tc.x() / 0.4f), v = fract(tc.y() / 0.4f);
      const auto tile = lattice_key(seed, static_cast<int>(std::floor(tc.x() / 0.4f)), static_cast<int>(std::floor(tc.y() / 0.4f)), 1);
      a *= 0.96f + 0.08f * hash01(tile) + g * signed_noise(tc / m.scale, seed);
      if (u < 0.012f || v < 0.012f) a = 0.8f * a + Eigen::Vector3f::Constant(0.07f);
      break;
    }
    case Pattern::carpet:
      a *= 1.0f + g * signed_noise(tc / m.scale, seed) + 0.04f * signed_noise(tc / 0.4f, seed + 5);
      break;
    case Pattern::fabric:
      a *= 1.0f + g * signed_noise(tc / m.scale, seed) + 0.03f * signed_noise(tc / 0.002f, seed + 9);
      break;
    case Pattern::foliage: {
      const float n = value_noise(tc / m.scale, seed), k = value_noise(tc / (0.4f * m.scale), seed + 2);
      a = a.cwiseProduct(Eigen::Vector3f(0.7f + 0.7f * n, 0.75f + 0.5f * n, 0.7f + 0.3f * n)) * (0.75f + 0.5f * k);
      break;
    }
    case Pattern::screen:
      a += Eigen::Vector3f::Constant(0.04f * value_noise(tc / 0.3f, seed));
      break;
    case Pattern::keys: {
      const float u = fract(tc.x() / m.scale), v = fract(tc.y() / m.scale);
      const bool key = u > 0.12f && u < 0.88f && v > 0.12f && v < 0.88f;
      a *= key ? 1.15f : 0.7f;
      break;
    }
    case Pattern::painting: {
      const float n1 = fbm(tc / m.scale, seed, 3), n2 = fbm(tc / (0.5f * m.scale), seed + 11, 2);
      const Eigen::Vector3f other(1.0f - a.x() * 0.6f, 0.4f + 0.5f * a.z(), 0.3f + 0.4f * a.y());
      a = (1.0f - n1) * a + n1 * other;
      a *= 0.7f + 0.6f * n2;
      break;
    }
  }
  return a.cwiseMax(0.0f).cwiseMin(1.0f);
}

// Large outputs are written once, right away: transparent huge pages make the first touch cheap.
void advise_huge_pages(void* p, std::size_t bytes) {
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  if (bytes < 2 * kHuge) return;
  const auto begin = (reinterpret_cast<std::uintptr_t>(p) + kHuge - 1) & ~(kHuge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kHuge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

// ---- meshing ----

struct Pass {
  Lattice lattice;
  BandBlocks band;
  MarchingCubesResult mc;
};

Lattice make_lattice(const Layout& L, double h, bool missing_back_faces) {
  const double t = L.wall_thickness;
  const Eigen::Vector3d room = L.room.max();
  Eigen::AlignedBox3d seen;
  if (missing_back_faces) {
    // Past the room's surfaces only a strip inside the walls is observed: deep enough for the
    // door and window reveals and for whole cells at the surfaces, never reaching the far side.
    const double e = std::min(0.95 * t, std::max(0.6 * t, 1.5 * h));
    seen = Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-e), room + Eigen::Vector3d(e, e, L.ceiling ? e : 0.0));
  } else {
    const double e = t + 2 * h;
    seen = Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-e), room + Eigen::Vector3d(e, e, L.ceiling ? e : 0.1 + 2 * h));
  }
  Lattice lat;
  lat.h = h;
  lat.block_size = kBlock;
  lat.observed = seen.cast<float>();
  for (int a = 0; a < 3; ++a) {
    // The planes x = 0, y = 0 and z = 0 (walls, floor) fall halfway between lattice planes.
    lat.origin[a] = -(std::ceil(-seen.min()[a] / h) + 1.5) * h;
    lat.dims[a] = static_cast<int>(std::ceil((seen.max()[a] - lat.origin[a]) / h)) + 2;
  }
  return lat;
}

double tnow() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
#define TIMING(label) if (std::getenv("SM_TIMING")) std::fprintf(stderr, "  %-14s %.3f\n", label, tnow() - t_start), t_start = tnow()
Pass mesh_at(const Layout& L, double h, bool missing_back_faces, const BandBlocks* reuse = nullptr) {
  double t_start = tnow();
  Pass p;
  p.lattice = make_lattice(L, h, missing_back_faces);
  p.band = reuse ? *reuse : narrow_band_blocks(L.sdf, p.lattice);
  TIMING("band");
  MarchingCubesOptions o;
  o.voxel_size = h;
  o.origin = p.lattice.origin;
  o.dims = p.lattice.dims;
  o.block_size = kBlock;
  o.vertex_blocks = true;
  const Pass& q = p;
  p.mc = marching_cubes(o, p.band.blocks, [&q, &L](std::size_t bi, const Eigen::Vector3i& b, std::span<float> s) {
    sample_block(L.sdf, q.lattice, q.band.of(bi), b, s);
  });
  TIMING("mc");
  return p;
}

// The vertex count at the lattice's voxel size, from every `stride`-th narrow-band block (the
// blocks are in spatial order, so this is a systematic sample over the whole room).
double estimate_vertices(const Layout& L, const Lattice& lattice, const BandBlocks& band, std::size_t stride) {
  const std::size_t n = band.blocks.size();
  if (n == 0) return 0.0;
  std::vector<std::size_t> picks;
  for (std::size_t i = stride / 2; i < n; i += stride) picks.push_back(i);
  if (picks.empty()) picks.push_back(0);
  std::vector<std::size_t> counts(picks.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, picks.size(), 8), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i)
      counts[i] = count_crossed_edges(L.sdf, lattice, band.of(picks[i]), band.blocks[picks[i]]);
  });
  double sum = 0;
  for (const std::size_t c : counts) sum += static_cast<double>(c);
  return sum * static_cast<double>(n) / static_cast<double>(picks.size());
}

// Removes faces in small irregular patches (spheres around random surface points) until about
// `fraction` of the area is gone, then drops unreferenced vertices. Returns the removed fraction.
double punch_holes(MarchingCubesResult& m, double fraction, Rng rng) {
  if (fraction <= 0 || m.faces.rows() == 0) return 0.0;
  const auto F = static_cast<std::size_t>(m.faces.rows());
  std::vector<float> area(F);
  std::vector<Eigen::Vector3f> centroid(F);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, F, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t f = r.begin(); f != r.end(); ++f) {
      const auto fi = static_cast<Eigen::Index>(f);
      const Eigen::Vector3f a = m.positions.row(m.faces(fi, 0)), b = m.positions.row(m.faces(fi, 1)),
                            c = m.positions.row(m.faces(fi, 2));
      area[f] = 0.5f * (b - a).cross(c - a).norm();
      centroid[f] = (a + b + c) / 3.0f;
    }
  });
  double total = 0;
  for (const float a : area) total += a;
  struct Hole {
    Eigen::Vector3f c;
    float r;
    std::uint64_t seed;
  };
  constexpr float kCell = 0.4f;  // ≥ the largest effective radius
  auto cell_of = [](const Eigen::Vector3f& p) {
    return lattice_key(0, static_cast<int>(std::floor(p.x() / kCell)), static_cast<int>(std::floor(p.y() / kCell)),
                       static_cast<int>(std::floor(p.z() / kCell)));
  };
  std::vector<std::uint8_t> removed(F, 0);
  double removed_area = 0;
  const double target = fraction * total;
  for (int round = 0; round < 5 && removed_area < 0.97 * target; ++round) {
    std::vector<Hole> holes;
    for (double planned = 0; planned < (target - removed_area) * (round == 0 ? 1.0 : 1.1);) {
      const float r = static_cast<float>(rng.uniform(0.03, 0.15));
      holes.push_back({m.positions.row(rng.index(static_cast<int>(m.positions.rows()))).transpose(), r, rng.next()});
      planned += 3.14159 * r * r;
    }
    std::vector<std::pair<std::uint64_t, std::uint32_t>> grid;
    for (std::uint32_t i = 0; i < holes.size(); ++i) grid.emplace_back(cell_of(holes[i].c), i);
    std::sort(grid.begin(), grid.end());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, F, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t f = r.begin(); f != r.end(); ++f) {
        if (removed[f]) continue;
        const Eigen::Vector3f& c = centroid[f];
        for (int dz = -1; dz <= 1 && !removed[f]; ++dz)
          for (int dy = -1; dy <= 1 && !removed[f]; ++dy)
            for (int dx = -1; dx <= 1 && !removed[f]; ++dx) {
              const Eigen::Vector3f q = c + kCell * Eigen::Vector3f(dx, dy, dz);
              const std::uint64_t key = cell_of(q);
              auto it = std::lower_bound(grid.begin(), grid.end(), std::make_pair(key, std::uint32_t{0}));
              for (; it != grid.end() && it->first == key; ++it) {
                const Hole& h = holes[it->second];
                const float wobble = 0.7f + 0.6f * value_noise(c / (0.5f * h.r), h.seed);
                if ((c - h.c).squaredNorm() < h.r * h.r * wobble * wobble) {
                  removed[f] = 1;
                  break;
                }
              }
            }
      }
    });
    removed_area = 0;
    for (std::size_t f = 0; f < F; ++f)
      if (removed[f]) removed_area += area[f];
  }
  // Compact: keep the remaining faces and the vertices they use, in their order.
  const auto V = static_cast<std::size_t>(m.positions.rows());
  std::vector<std::uint32_t> remap(V, 0);
  std::size_t kept_faces = 0;
  for (std::size_t f = 0; f < F; ++f) {
    if (removed[f]) continue;
    ++kept_faces;
    for (int k = 0; k < 3; ++k) remap[m.faces(static_cast<Eigen::Index>(f), k)] = 1;
  }
  std::uint32_t next = 0;
  for (auto& r : remap) r = r ? next++ : std::numeric_limits<std::uint32_t>::max();
  MarchingCubesResult out;
  out.positions.resize(next, 3);
  out.faces.resize(static_cast<Eigen::Index>(kept_faces), 3);
  advise_huge_pages(out.positions.data(), static_cast<std::size_t>(next) * 12);
  advise_huge_pages(out.faces.data(), kept_faces * 12);
  if (!m.vertex_block.empty()) out.vertex_block.resize(next);
  for (std::size_t v = 0; v < V; ++v) {
    if (remap[v] == std::numeric_limits<std::uint32_t>::max()) continue;
    out.positions.row(remap[v]) = m.positions.row(static_cast<Eigen::Index>(v));
    if (!m.vertex_block.empty()) out.vertex_block[remap[v]] = m.vertex_block[v];
  }
  for (std::size_t f = 0, o = 0; f < F; ++f) {
    if (removed[f]) continue;
    for (int k = 0; k < 3; ++k) out.faces(static_cast<Eigen::Index>(o), k) = remap[m.faces(static_cast<Eigen::Index>(f), k)];
    ++o;
  }
  out.blocks = std::move(m.blocks);
  m = std::move(out);
  return total > 0 ? removed_area / total : 0.0;
}

}  // namespace

std::string SceneOptions::validate() const {
  if (target_vertices < 10'000 || target_vertices > 3'500'000) return "target_vertices must lie in 10,000..3,500,000";
  if (!(position_noise >= 0.0 && position_noise <= 0.05)) return "position_noise must lie in [0, 0.05] metres";
  if (!(hole_fraction >= 0.0 && hole_fraction <= 0.5)) return "hole_fraction must lie in [0, 0.5]";
  if (!(broken_thin_parts >= 0.0 && broken_thin_parts <= 1.0)) return "broken_thin_parts must lie in [0, 1]";
  return {};
}

std::span<const std::string_view> scene_categories() { return kCategories; }

SceneResult generate_scene(const SceneOptions& o) {
  if (const std::string e = o.validate(); !e.empty()) throw std::invalid_argument("generate_scene: " + e);
  double t_start = tnow();
  const double target = static_cast<double>(o.target_vertices);
  const double mesh_target = target / (1.0 - o.hole_fraction);
  const Layout L = build_layout(o.seed, std::sqrt(kTypicalArea / target), o.ceiling, !o.missing_back_faces, o.broken_thin_parts);

  TIMING("layout");
  // Voxel size: estimate the vertex count from a sample of narrow-band blocks and correct
  // h ∝ √(V / target) until the estimate is close; then mesh, and correct again if needed.
  double h = std::sqrt(L.surface_area / mesh_target);
  BandBlocks band;
  for (int i = 0; i < 3; ++i) {
    const Lattice lattice = make_lattice(L, h, o.missing_back_faces);
    band = narrow_band_blocks(L.sdf, lattice);
    const double estimate = estimate_vertices(L, lattice, band, i == 0 ? 32 : 12);
    if (estimate <= 0) break;
    const double ratio = estimate / mesh_target;
    if (std::getenv("SM_TIMING")) std::fprintf(stderr, "  estimate h %.5f -> %.0f (blocks %zu)\n", h, estimate, band.blocks.size());
    if (i > 0 && std::abs(ratio - 1.0) < 0.015) break;
    h *= std::sqrt(ratio);
    band = BandBlocks();
  }
  TIMING("estimate");
  Pass pass;
  SceneResult result;
  double removed = 0.0;
  for (int i = 1;; ++i) {
    pass = mesh_at(L, h, o.missing_back_faces, band.blocks.empty() ? nullptr : &band);
    band = BandBlocks();
    TIMING("fine");
    removed = punch_holes(pass.mc, o.hole_fraction, Rng(o.seed ^ 0x401e5ull));
    TIMING("holes");
    const double v = static_cast<double>(pass.mc.positions.rows());
    if (std::getenv("SM_TIMING")) std::fprintf(stderr, "  mesh h %.5f -> %.0f\n", h, v);
    result.meshing_passes = i;
    if (std::abs(v / target - 1.0) <= kTolerance || i == 6 || v == 0) break;
    h *= std::sqrt(v / target);
  }

  // Per vertex: the nearest primitive gives the instance, the material and the shading normal.
  MarchingCubesResult& m = pass.mc;
  const auto V = static_cast<std::size_t>(m.positions.rows());
  std::vector<std::uint8_t> is_hole(L.sdf.prims.size(), 0);
  for (const Solid& s : L.sdf.solids)
    for (std::uint32_t p = s.first + 1; p < s.first + s.count; ++p) is_hole[p] = 1;
  std::vector<Eigen::Isometry3f> world_to_object(L.instances.size());
  std::vector<Eigen::Vector3f> texture_offset(L.instances.size());
  for (std::size_t i = 0; i < L.instances.size(); ++i) {
    world_to_object[i] = L.instances[i].pose.inverse().cast<float>();
    const std::uint64_t k = mix(o.seed ^ (0x7e57ull + i));
    texture_offset[i] = Eigen::Vector3f(hash01(k), hash01(k + 1), hash01(k + 2)) * 100.0f;
  }
  std::vector<std::uint32_t> all(L.sdf.solids.size());
  for (std::uint32_t s = 0; s < all.size(); ++s) all[s] = s;
  std::vector<std::int32_t> instance(V);
  result.colors.resize(static_cast<Eigen::Index>(V), 3);
  advise_huge_pages(result.colors.data(), V * 3);
  const Eigen::Vector3f light = Eigen::Vector3f(0.3f, -0.25f, 1.0f).normalized();
  const std::uint64_t colour_seed = mix(o.seed ^ 0xc0105ull);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, V, 2048), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t v = r.begin(); v != r.end(); ++v) {
      const Eigen::Vector3f p = m.positions.row(static_cast<Eigen::Index>(v)).transpose();
      std::uint32_t prim = 0;
      L.sdf.nearest(pass.band.of(m.vertex_block[v]), p, prim);
      if (prim == std::numeric_limits<std::uint32_t>::max()) L.sdf.nearest(all, p, prim);
      const Primitive& pr = L.sdf.prims[prim];
      instance[v] = pr.instance;
      Eigen::Vector3f n = primitive_normal(pr, p);
      if (is_hole[prim]) n = -n;
      const auto inst = static_cast<std::size_t>(pr.instance);
      const Eigen::Vector3f tc = world_to_object[inst] * p + texture_offset[inst];
      const Material& mat = L.materials[static_cast<std::size_t>(pr.material)];
      const Eigen::Vector3f a = albedo(mat, tc, colour_seed + static_cast<std::uint64_t>(pr.material) * 131);
      const float shade = 0.56f + 0.44f * std::max(0.0f, n.dot(light));
      const float sensor = 2.0f * (hash01(colour_seed ^ (v * 0x9e3779b97f4a7c15ull)) - 0.5f);
      for (int k = 0; k < 3; ++k)
        result.colors(static_cast<Eigen::Index>(v), k) =
            static_cast<std::uint8_t>(std::clamp(255.0f * a[k] * shade + 2.5f * sensor, 0.0f, 255.0f) + 0.5f);
    }
  });

  TIMING("colour");
  // Instances without vertices (too small for the voxel size, or lost to defects) are dropped.
  std::vector<std::size_t> count(L.instances.size(), 0);
  for (const std::int32_t i : instance) ++count[static_cast<std::size_t>(i)];
  std::vector<std::int32_t> new_id(L.instances.size(), -1);
  for (std::size_t i = 0; i < L.instances.size(); ++i) {
    if (count[i] == 0) continue;
    new_id[i] = static_cast<std::int32_t>(result.instances.size());
    const PlacedInstance& pi = L.instances[i];
    result.instances.push_back({new_id[i], pi.category, pi.model, pi.pose, pi.bounds, count[i]});
  }
  result.instance_of_vertex.resize(static_cast<Eigen::Index>(V));
  for (std::size_t v = 0; v < V; ++v) result.instance_of_vertex[static_cast<Eigen::Index>(v)] = new_id[static_cast<std::size_t>(instance[v])];

  if (o.position_noise > 0) {
    const std::uint64_t noise_seed = mix(o.seed ^ 0x9015eull);
    const float sigma = static_cast<float>(o.position_noise);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, V, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t v = r.begin(); v != r.end(); ++v)
        for (int k = 0; k < 3; ++k) {
          const std::uint64_t key = noise_seed ^ ((v * 3 + static_cast<std::size_t>(k)) * 0xd1342543de82ef95ull);
          const float u1 = 1.0f - hash01(key), u2 = hash01(key + 0x51ull);
          const float g = std::sqrt(-2.0f * std::log(std::max(u1, 1e-7f))) * std::cos(6.2831853f * u2);
          m.positions(static_cast<Eigen::Index>(v), k) += sigma * g;
        }
    });
  }
  TIMING("rest");
  result.positions = std::move(m.positions);
  result.faces = std::move(m.faces);
  result.room_bounds = L.room;
  result.voxel_size = h;
  result.wall_thickness = L.wall_thickness;
  result.removed_surface_fraction = removed;
  return result;
}

}  // namespace sm::algo
