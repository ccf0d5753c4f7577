#include "algorithms/page_memory.hpp"
#include "algorithms/graph_segmentation.hpp"

#include <sys/mman.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace sm::algo {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

template <typename T>
using Scratch = PageVector<T>;  // uninitialised, returned to the system when freed

// Floats to unsigned integers of the same order (negatives included; -0 taken as +0).
std::uint32_t order_key(float w) {
  const std::uint32_t b = std::bit_cast<std::uint32_t>(w == 0.0f ? 0.0f : w);
  return (b & 0x80000000u) ? ~b : (b | 0x80000000u);
}
float key_weight(std::uint32_t key) {
  return std::bit_cast<float>((key & 0x80000000u) ? (key & 0x7fffffffu) : ~key);
}

// Segmentator's edge weight, operation for operation (this file is compiled with
// -ffp-contract=off); NaN guarded to 1 (cannot arise from our NaN-free normals and finite
// positions, but the order below must stay a strict weak order whatever comes in).
float scannet_weight(const PositionsView& p, const float* n, std::uint32_t a, std::uint32_t b) {
  const float* n1 = n + 3 * std::size_t{a};
  const float* n2 = n + 3 * std::size_t{b};
  float dx = p(b, 0) - p(a, 0), dy = p(b, 1) - p(a, 1), dz = p(b, 2) - p(a, 2);
  const float dd = std::sqrt(dx * dx + dy * dy + dz * dz);
  dx /= dd;
  dy /= dd;
  dz /= dd;
  const float dot = n1[0] * n2[0] + n1[1] * n2[1] + n1[2] * n2[2];
  const float dot2 = n2[0] * dx + n2[1] * dy + n2[2] * dz;
  float ww = 1.0f - dot;
  if (dot2 > 0) ww = ww * ww;  // convex: "much less of a problem" (Segmentator)
  return std::isnan(ww) ? 1.0f : ww;
}

float paper_weight(const float* n, std::uint32_t a, std::uint32_t b) {
  const float* n1 = n + 3 * std::size_t{a};
  const float* n2 = n + 3 * std::size_t{b};
  const float w = 1.0f - (n1[0] * n2[0] + n1[1] * n2[1] + n1[2] * n2[2]);
  return w > 0.0f ? w : 0.0f;  // unit normals: only rounding takes it below 0
}

// SEG-37: w² on a convex edge, where the normals diverge ((nₐ − n_b)·(pₐ − p_b) > 0); symmetric in
// the ends, unlike the Segmentator's test on the second end only.
float convex_squared(const PositionsView& p, const float* n, std::uint32_t a, std::uint32_t b, float w) {
  const float* n1 = n + 3 * std::size_t{a};
  const float* n2 = n + 3 * std::size_t{b};
  const float s = (n1[0] - n2[0]) * (p(a, 0) - p(b, 0)) + (n1[1] - n2[1]) * (p(a, 1) - p(b, 1)) + (n1[2] - n2[2]) * (p(a, 2) - p(b, 2));
  return s > 0.0f ? w * w : w;
}

// SEG-37: the RGB distance of the ends, in levels, times `scale` (colour weight / weight scale,
// so that the sum stays in the unscaled weight's units).
float color_term(const std::uint8_t* c, float scale, std::uint32_t a, std::uint32_t b) {
  const std::uint8_t* c1 = c + 3 * std::size_t{a};
  const std::uint8_t* c2 = c + 3 * std::size_t{b};
  const float d0 = float(c1[0]) - float(c2[0]), d1 = float(c1[1]) - float(c2[1]), d2 = float(c1[2]) - float(c2[2]);
  return scale * std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
}

// Union-find by size with path halving, 8 bytes a vertex so that the random accesses of the
// edge loop stay in as few cache lines as possible: `link` is the parent, or −size for a root;
// `aux` holds the root's threshold τ (float bits) during the passes and its label afterwards.
// Which root survives never changes the partition: τ and size belong to the component.
struct Node {
  std::int32_t link;
  std::uint32_t aux;
  float tau() const { return std::bit_cast<float>(aux); }
  void set_tau(float t) { aux = std::bit_cast<std::uint32_t>(t); }
};
struct Forest {
  explicit Forest(std::size_t n) : node(n) {}
  std::uint32_t find(std::uint32_t x) {
    for (;;) {
      const std::int32_t p = node[x].link;
      if (p < 0) return x;
      const std::int32_t g = node[static_cast<std::uint32_t>(p)].link;
      if (g < 0) return static_cast<std::uint32_t>(p);
      node[x].link = g;  // path halving
      x = static_cast<std::uint32_t>(g);
    }
  }
  std::uint32_t size(std::uint32_t root) const { return static_cast<std::uint32_t>(-node[root].link); }
  std::uint32_t join(std::uint32_t a, std::uint32_t b) {  // roots, a != b; returns the new root
    if (node[a].link > node[b].link) std::swap(a, b);      // a is the larger
    node[a].link += node[b].link;
    node[b].link = static_cast<std::int32_t>(a);
    return a;
  }
  void prefetch(std::uint32_t x) { __builtin_prefetch(&node[x]); }
  Scratch<Node> node;
};

// Stable least-significant-digit passes over the low 16 key bits (two 8-bit digits) of one bucket.
void sort_bucket(std::uint64_t* first, std::uint64_t* last, std::vector<std::uint64_t>& tmp) {
  const std::size_t n = static_cast<std::size_t>(last - first);
  if (n < 2) return;
  if (n <= 48) {  // insertion sort; keys are unique
    for (std::size_t i = 1; i < n; ++i) {
      const std::uint64_t x = first[i];
      std::size_t j = i;
      for (; j > 0 && first[j - 1] > x; --j) first[j] = first[j - 1];
      first[j] = x;
    }
    return;
  }
  tmp.resize(n);
  std::uint64_t* src = first;
  std::uint64_t* dst = tmp.data();
  for (int shift = 32; shift < 48; shift += 8) {
    std::uint32_t count[257] = {};
    for (std::size_t i = 0; i < n; ++i) ++count[((src[i] >> shift) & 0xff) + 1];
    if (count[((src[0] >> shift) & 0xff) + 1] == n) continue;  // one digit value: already in order
    for (int d = 0; d < 256; ++d) count[d + 1] += count[d];
    for (std::size_t i = 0; i < n; ++i) dst[count[(src[i] >> shift) & 0xff]++] = src[i];
    std::swap(src, dst);
  }
  if (src != first) std::copy(src, src + n, first);
}

// Sorts the edges by (weight key, edge id), a total order, so the result is independent of the
// thread count. A parallel bucket pass on the key's top 16 bits, then per bucket two stable
// 8-bit passes on the rest of the key; the edge ids must come in ascending order (k ↦ id
// increasing), which the stable passes keep within equal keys. `weight_of(k)` gives
// (edge id, weight) of the k-th edge.
template <typename WeightOf>
void sort_edges(std::size_t ne, Scratch<std::uint64_t>& items, const WeightOf& weight_of) {
  constexpr std::size_t kBuckets = 1 << 16;
  const std::size_t threads = static_cast<std::size_t>(tbb::this_task_arena::max_concurrency());
  const std::size_t chunks = std::clamp<std::size_t>(ne / (1 << 16), 1, 2 * threads);
  std::vector<std::uint32_t> hist(chunks * kBuckets, 0);
  auto chunk_range = [&](std::size_t c) { return std::pair{ne * c / chunks, ne * (c + 1) / chunks}; };
  tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t c) {
    std::uint32_t* h = hist.data() + c * kBuckets;
    const auto [b, e] = chunk_range(c);
    for (std::size_t k = b; k < e; ++k) ++h[order_key(weight_of(k).second) >> 16];
  });
  std::vector<std::size_t> bucket_start(kBuckets + 1, 0);
  {
    std::size_t run = 0;
    for (std::size_t b = 0; b < kBuckets; ++b) {
      bucket_start[b] = run;
      for (std::size_t c = 0; c < chunks; ++c) {
        const std::uint32_t n = hist[c * kBuckets + b];
        hist[c * kBuckets + b] = static_cast<std::uint32_t>(run);  // now: write cursor
        run += n;
      }
    }
    bucket_start[kBuckets] = run;
  }
  tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t c) {
    std::uint32_t* cursor = hist.data() + c * kBuckets;
    const auto [b, e] = chunk_range(c);
    for (std::size_t k = b; k < e; ++k) {
      const auto [id, w] = weight_of(k);
      const std::uint32_t key = order_key(w);
      items[cursor[key >> 16]++] = std::uint64_t{key} << 32 | id;
    }
  });
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, kBuckets, 256), [&](const auto& r) {
    std::vector<std::uint64_t> tmp;
    for (std::size_t b = r.begin(); b < r.end(); ++b)
      sort_bucket(items.data() + bucket_start[b], items.data() + bucket_start[b + 1], tmp);
  });
}

// Runs `visit(i, w, a, b)` over the sorted edges, with the face rows and the union-find nodes of
// the edges ahead prefetched (the loop is latency-bound: its accesses are random over the mesh).
template <typename Visit>
void for_sorted_edges(const Scratch<std::uint64_t>& items, std::size_t ne, const FacesView& faces, Forest& forest,
                      const Visit& visit) {
  constexpr std::size_t kFaceAhead = 64, kNodeAhead = 24, kRing = 32;
  std::array<std::array<std::uint32_t, 2>, kRing> ring{};
  const std::uint32_t* fdata = faces.data();
  const auto stride = static_cast<std::size_t>(faces.outerStride());
  auto face_of = [&](std::size_t i) { return static_cast<std::uint32_t>(items[i]) / 3; };
  for (std::size_t i = 0; i < std::min(ne, kNodeAhead); ++i)
    ring[i % kRing] = half_edge_ends(faces, static_cast<std::uint32_t>(items[i]));
  for (std::size_t i = 0; i < ne; ++i) {
    if (i + kFaceAhead < ne) __builtin_prefetch(fdata + std::size_t{face_of(i + kFaceAhead)} * stride);
    if (i + kNodeAhead < ne) {
      const auto ends = half_edge_ends(faces, static_cast<std::uint32_t>(items[i + kNodeAhead]));
      ring[(i + kNodeAhead) % kRing] = ends;
      forest.prefetch(ends[0]);
      forest.prefetch(ends[1]);
    }
    const auto [a, b] = ring[i % kRing];
    visit(i, key_weight(static_cast<std::uint32_t>(items[i] >> 32)), a, b);
  }
}

}  // namespace

std::string GraphSegmentationOptions::validate() const {
  if (!(k >= 0.0) || !std::isfinite(k)) return "k must be finite and >= 0";
  if (min_size < 1) return "min_size must be at least 1 (1 = no minimum)";
  if (threads < 0) return "threads must be >= 0 (0 = all)";
  if (!(color_weight >= 0.0) || !std::isfinite(color_weight)) return "color_weight must be finite and >= 0";
  if (!(reference_edge_length >= 0.0) || !std::isfinite(reference_edge_length))
    return "reference_edge_length must be finite and >= 0";
  if (mode == GraphSegmentationMode::paper) {
    if (!(weight_scale > 0.0) || !std::isfinite(weight_scale)) return "weight_scale must be finite and > 0";
    VertexNormalsOptions n;
    n.smoothing = smoothing;
    n.normal_sigma = normal_sigma;
    if (auto e = n.validate(); !e.empty()) return e;
  }
  return {};
}

GraphSegmentationResult graph_segmentation(const PositionsView& positions, const FacesView& faces,
                                           const GraphSegmentationOptions& options) {
  const Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 3, Eigen::RowMajor> none(0, 3);
  return graph_segmentation(positions, faces, none, options);
}

GraphSegmentationResult graph_segmentation(const PositionsView& positions, const FacesView& faces,
                                           const VertexColorsView& colors, const GraphSegmentationOptions& options) {
  if (auto e = options.validate(); !e.empty()) throw std::invalid_argument("graph_segmentation: " + e);
  GraphSegmentationResult out;
  const auto nv = static_cast<std::size_t>(positions.rows());
  const auto nf = static_cast<std::size_t>(faces.rows());
  if (nv >= (std::size_t{1} << 31) || 3 * nf >= (std::size_t{1} << 32))
    throw std::length_error("graph_segmentation: needs #V < 2^31 and 3·#F < 2^32");
  if (nv == 0) return out;
  if (colors.rows() != 0 && static_cast<std::size_t>(colors.rows()) != nv)
    throw std::invalid_argument("graph_segmentation: colours must be one row per vertex or none");
  const bool scannet = options.mode == GraphSegmentationMode::scannet;
  const int threads = options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);
  arena.execute([&] {
    auto t = Clock::now();
    PageVector<std::uint32_t> edges;  // paper mode: undirected, each once
    if (!scannet) edges = vertex_graph_edges(faces, nv, threads);
    out.stats.edges_s = seconds_since(t);

    t = Clock::now();
    VertexNormalsOptions nopt;
    nopt.flavour = scannet ? NormalsFlavour::scannet : NormalsFlavour::paper;
    nopt.smoothing = options.smoothing;
    nopt.normal_sigma = options.normal_sigma;
    nopt.threads = threads;
    auto normals = vertex_normals(positions, faces, edges, nopt);
    out.normals = std::move(normals.normals);
    out.stats.degenerate_faces = normals.degenerate_faces;
    out.stats.mean_edge_length = normals.mean_edge_length;
    out.stats.fallback_vertices = normals.fallback_vertices;
    out.stats.normals_s = seconds_since(t);

    t = Clock::now();
    const float* n = out.normals.data();
    const std::size_t ne = scannet ? 3 * nf : edges.size();
    out.stats.edges = ne;
    Scratch<std::uint64_t> items(ne);
    if (scannet)
      sort_edges(ne, items, [&](std::size_t k) {
        const auto e = static_cast<std::uint32_t>(k);
        const auto [a, b] = half_edge_ends(faces, e);
        return std::pair{e, scannet_weight(positions, n, a, b)};
      });
    else if ((options.color_weight > 0 && colors.rows() != 0) || options.convex_squaring) {
      const std::uint8_t* c = colors.rows() != 0 ? colors.data() : nullptr;
      const auto scale = static_cast<float>(options.color_weight / options.weight_scale);
      const bool convex = options.convex_squaring;
      sort_edges(ne, items, [&](std::size_t k) {
        const std::uint32_t e = edges[k];
        const auto [a, b] = half_edge_ends(faces, e);
        float w = paper_weight(n, a, b);
        if (convex) w = convex_squared(positions, n, a, b, w);
        if (c && scale > 0) w += color_term(c, scale, a, b);
        return std::pair{e, w};
      });
    } else
      sort_edges(ne, items, [&](std::size_t k) {
        const std::uint32_t e = edges[k];
        const auto [a, b] = half_edge_ends(faces, e);
        return std::pair{e, paper_weight(n, a, b)};
      });
    PageVector<std::uint32_t>().swap(edges);
    out.stats.sort_s = seconds_since(t);

    // Felzenszwalb–Huttenlocher (SEG-7). Float arithmetic as in the Segmentator: τ = w + c/|C|.
    t = Clock::now();
    double k = options.k;
    if (!scannet && options.reference_edge_length > 0 && out.stats.mean_edge_length > options.reference_edge_length)
      k *= std::pow(options.reference_edge_length / out.stats.mean_edge_length, 2.0);
    out.stats.k_used = k;
    const float c = static_cast<float>(scannet ? k : k / options.weight_scale);
    Forest forest(nv);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 1 << 16), [&](const auto& r) {
      for (std::size_t v = r.begin(); v < r.end(); ++v) forest.node[v] = {-1, std::bit_cast<std::uint32_t>(c)};
    });
    std::size_t components = nv;
    // Edges rejected here are the only ones the small-component pass can join over (an edge
    // inside a component stays inside), so they are kept, in order, as endpoint pairs in the
    // already-read front of `items`.
    std::size_t rejected = 0;
    for_sorted_edges(items, ne, faces, forest, [&](std::size_t, float w, std::uint32_t va, std::uint32_t vb) {
      std::uint32_t a = forest.find(va), b = forest.find(vb);
      if (a == b) return;
      if (w <= forest.node[a].tau() && w <= forest.node[b].tau()) {
        a = forest.join(a, b);
        forest.node[a].set_tau(w + c / static_cast<float>(forest.size(a)));
        --components;
      } else {
        items[rejected++] = std::uint64_t{va} << 32 | vb;
      }
    });
    out.stats.fh_components = components;
    out.stats.union_find_s = seconds_since(t);

    // Small components (SEG-8): one pass over the same order, no weight test.
    t = Clock::now();
    const std::uint32_t min_size = options.min_size;
    if (min_size > 1)
      for (std::size_t i = 0; i < rejected; ++i) {
        if (i + 8 < rejected) {
          forest.prefetch(static_cast<std::uint32_t>(items[i + 8] >> 32));
          forest.prefetch(static_cast<std::uint32_t>(items[i + 8]));
        }
        const std::uint32_t a = forest.find(static_cast<std::uint32_t>(items[i] >> 32));
        const std::uint32_t b = forest.find(static_cast<std::uint32_t>(items[i]));
        if (a != b && (forest.size(a) < min_size || forest.size(b) < min_size)) forest.join(a, b);
      }
    out.stats.small_merge_s = seconds_since(t);

    // Dense ids in order of the smallest vertex (SEG-10).
    t = Clock::now();
    out.supervertex.reserve(nv);
    advise_huge_pages(out.supervertex.data(), nv * sizeof(std::uint32_t));
    out.supervertex.resize(nv);
    constexpr std::uint32_t kNone = ~std::uint32_t{0};
    std::uint32_t next = 0;
    for (std::size_t v = 0; v < nv; ++v)
      if (forest.node[v].link < 0) forest.node[v].aux = kNone;  // τ is done with: aux is the label now
    for (std::size_t v = 0; v < nv; ++v) {
      Node& root = forest.node[forest.find(static_cast<std::uint32_t>(v))];
      if (root.aux == kNone) root.aux = next++;
      out.supervertex[v] = root.aux;
    }
    out.supervertex_count = next;
    out.stats.relabel_s = seconds_since(t);
  });
  return out;
}

}  // namespace sm::algo
