#include "algorithms/page_memory.hpp"
#include "algorithms/scene_generator.hpp"

#include <sys/mman.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "algorithms/marching_cubes.hpp"
#include "algorithms/scene_models.hpp"
#include "algorithms/scene_sdf.hpp"
#include "algorithms/scene_texture.hpp"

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

Pass mesh_at(Layout& L, double h, bool missing_back_faces) {
  L.sdf.resolution = static_cast<float>(h);
  Pass p;
  p.lattice = make_lattice(L, h, missing_back_faces);
  p.band = narrow_band_blocks(L.sdf, p.lattice);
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
  return p;
}

// The vertex count at the lattice's voxel size, from one in `stride` narrow-band blocks (the
// blocks are in spatial order, so this is a stratified sample over the whole room).
double estimate_vertices(const Layout& L, const Lattice& lattice, const BandBlocks& band, std::size_t stride) {
  const std::size_t n = band.blocks.size();
  if (n == 0) return 0.0;
  // One block at a hashed position in each run of `stride` (a fixed stride would alias with the
  // rows of the block order).
  std::vector<std::size_t> picks;
  for (std::size_t g = 0; g * stride < n; ++g) {
    const std::size_t i = g * stride + static_cast<std::size_t>(mix(g + 0x5eedull) % stride);
    if (i < n) picks.push_back(i);
  }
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
  // Patches live in a dense grid of cells at least twice the largest effective radius
  // (0.15 · 1.3 m), so a face centroid meets only the patches of the 2 × 2 × 2 cells nearest it.
  constexpr float kRadiusMin = 0.03f, kRadiusMax = 0.15f, kWobble = 0.3f;
  constexpr float kCell = 2.0f * kRadiusMax * (1.0f + kWobble);
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
  for (Eigen::Index v = 0; v < m.positions.rows(); ++v) {
    lo = lo.cwiseMin(m.positions.row(v).transpose());
    hi = hi.cwiseMax(m.positions.row(v).transpose());
  }
  lo.array() -= kCell;
  const Eigen::Vector3i cells = (((hi - lo) / kCell).array().floor().cast<int>() + 2).matrix();
  auto cell_index = [&](int x, int y, int z) {
    return (static_cast<std::size_t>(z) * static_cast<std::size_t>(cells.y()) + static_cast<std::size_t>(y)) *
               static_cast<std::size_t>(cells.x()) + static_cast<std::size_t>(x);
  };
  std::vector<std::uint32_t> cell_begin(static_cast<std::size_t>(cells.prod()) + 1), in_cell;
  std::vector<std::uint8_t> removed(F, 0);
  double removed_area = 0;
  const double target = fraction * total;
  // A patch removes more than πr² where it meets a corner or both sides of a thin part, so the
  // patches are planned short of the deficit, in rounds.
  for (int round = 0; round < 6 && removed_area < 0.96 * target; ++round) {
    std::vector<Hole> holes;
    for (double planned = 0; planned < (target - removed_area) * 0.7;) {
      const float r = static_cast<float>(rng.uniform(kRadiusMin, kRadiusMax));
      holes.push_back({m.positions.row(rng.index(static_cast<int>(m.positions.rows()))).transpose(), r, rng.next()});
      planned += 3.14159 * r * r;
    }
    // Counting sort of the patches by cell.
    std::vector<std::size_t> cell_of_hole(holes.size());
    std::fill(cell_begin.begin(), cell_begin.end(), 0u);
    for (std::size_t i = 0; i < holes.size(); ++i) {
      const Eigen::Vector3i c = ((holes[i].c - lo) / kCell).array().floor().cast<int>();
      cell_of_hole[i] = cell_index(c.x(), c.y(), c.z());
      ++cell_begin[cell_of_hole[i] + 1];
    }
    for (std::size_t i = 1; i < cell_begin.size(); ++i) cell_begin[i] += cell_begin[i - 1];
    in_cell.assign(holes.size(), 0);
    std::vector<std::uint32_t> fill(cell_begin.begin(), cell_begin.end() - 1);
    for (std::size_t i = 0; i < holes.size(); ++i) in_cell[fill[cell_of_hole[i]]++] = static_cast<std::uint32_t>(i);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, F, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t f = r.begin(); f != r.end(); ++f) {
        if (removed[f]) continue;
        const Eigen::Vector3f& c = centroid[f];
        const Eigen::Vector3f u = (c - lo) / kCell;
        const Eigen::Vector3i base = (u.array() - 0.5f).floor().cast<int>();  // the 2 cells nearest along each axis
        for (int k = 0; k < 8 && !removed[f]; ++k) {
          const std::size_t cell = cell_index(base.x() + (k & 1), base.y() + ((k >> 1) & 1), base.z() + ((k >> 2) & 1));
          for (std::uint32_t j = cell_begin[cell]; j < cell_begin[cell + 1]; ++j) {
            const Hole& h = holes[in_cell[j]];
            const float d2 = (c - h.c).squaredNorm(), reach = h.r * (1.0f + kWobble);
            if (d2 >= reach * reach) continue;
            const float wobble = 1.0f - kWobble + 2.0f * kWobble * value_noise(c / (0.5f * h.r), h.seed);
            if (d2 < h.r * h.r * wobble * wobble) {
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
  const double target = static_cast<double>(o.target_vertices);
  const double mesh_target = target / (1.0 - o.hole_fraction);
  Layout L = build_layout(o.seed, std::sqrt(kTypicalArea / target), o.ceiling, !o.missing_back_faces, o.broken_thin_parts,
                          o.pushed_together);

  // Voxel size: V(h) ≈ C / h². A rough h from the layout's area, then estimates of the vertex
  // count from samples of narrow-band blocks (the last two pooled), then the mesh itself, which
  // is redone with a corrected h when it misses.
  double h = std::sqrt(L.surface_area / mesh_target);
  double pooled = 0.0, weight = 0.0;
  for (int i = 0; i < 3; ++i) {
    const Lattice lattice = make_lattice(L, h, o.missing_back_faces);
    L.sdf.resolution = static_cast<float>(h);
    const BandBlocks band = narrow_band_blocks(L.sdf, lattice);
    // Sample enough blocks for a few per cent accuracy (all of them for small scenes).
    const std::size_t stride = std::clamp<std::size_t>(band.blocks.size() / (i == 0 ? 1000 : 2500), 1, i == 0 ? 32 : 12);
    const double estimate = estimate_vertices(L, lattice, band, stride);
    if (estimate <= 0) break;
    double c = estimate * h * h;
    if (i > 0) {
      const double w = static_cast<double>(band.blocks.size()) / static_cast<double>(stride);
      pooled += w * c;
      weight += w;
      c = pooled / weight;
    }
    h = std::sqrt(c / mesh_target);
  }
  // Mesh; on a miss, correct h by the power law, or (once the target is bracketed, as small
  // scenes count jumpily when thin parts appear and vanish) by log-log interpolation inside the
  // bracket. The closest mesh wins if none lands within tolerance.
  Pass pass, best;
  SceneResult result;
  double removed = 0.0, best_removed = 0.0, best_error = std::numeric_limits<double>::infinity();
  double below_h = 0, below_v = 0, above_h = 0, above_v = 0;  // V < target at below_h; V > target at above_h
  for (int i = 1; i <= 8; ++i) {
    pass = mesh_at(L, h, o.missing_back_faces);
    removed = punch_holes(pass.mc, o.hole_fraction, Rng(o.seed ^ 0x401e5ull));
    const double v = static_cast<double>(pass.mc.positions.rows());
    const double error = std::abs(v / target - 1.0);
    if (error < best_error) {
      best_error = error;
      best = std::move(pass);
      best_removed = removed;
      result.voxel_size = h;
    }
    result.meshing_passes = i;
    if (error <= kTolerance || v == 0) break;
    if (v < target && (below_h == 0 || h < below_h)) below_h = h, below_v = v;
    if (v > target && (above_h == 0 || h > above_h)) above_h = h, above_v = v;
    if (below_h > 0 && above_h > 0 && above_h < below_h) {
      const double t = std::log(above_v / target) / std::log(above_v / below_v);
      h = above_h * std::pow(below_h / above_h, std::clamp(t, 0.2, 0.8));
    } else {
      h *= std::sqrt(v / target);
    }
  }
  pass = std::move(best);
  removed = best_removed;
  L.sdf.resolution = static_cast<float>(result.voxel_size);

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
      // Baked lighting as in a capture: a key light from above, sky-like ambient (surfaces facing
      // down get less), never black.
      const float shade = 0.62f + 0.26f * std::max(0.0f, n.dot(light)) + 0.1f * (0.5f + 0.5f * n.z());
      const float sensor = 2.0f * (hash01(colour_seed ^ (v * 0x9e3779b97f4a7c15ull)) - 0.5f);
      for (int k = 0; k < 3; ++k)
        result.colors(static_cast<Eigen::Index>(v), k) =
            static_cast<std::uint8_t>(std::clamp(255.0f * a[k] * shade + 2.5f * sensor, 0.0f, 255.0f) + 0.5f);
    }
  });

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
  result.positions = std::move(m.positions);
  result.faces = std::move(m.faces);
  result.room_bounds = L.room;
  result.wall_thickness = L.wall_thickness;
  result.removed_surface_fraction = removed;
  return result;
}

}  // namespace sm::algo
