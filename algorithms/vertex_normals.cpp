#include "algorithms/page_memory.hpp"
#include "algorithms/vertex_normals.hpp"

#include <Eigen/Geometry>

#include <sys/mman.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <stdexcept>

namespace sm::algo {

namespace {

template <typename T>
using Scratch = PageVector<T>;  // uninitialised

int thread_count(int requested) { return requested > 0 ? requested : tbb::this_task_arena::max_concurrency(); }

NormalsMatrix uninitialised_normals(std::size_t n) {
  NormalsMatrix m(static_cast<Eigen::Index>(n), 3);  // Eigen leaves it uninitialised
  advise_huge_pages(m.data(), n * 3 * sizeof(float));
  return m;
}

// SEG-3: the `missing` vertices take the normalised mean of the normals of their neighbours that
// are not missing (over every face side, so a neighbour seen twice counts twice), else (0, 0, 1).
std::size_t apply_fallback(NormalsMatrix& n, const FacesView& faces, const std::vector<std::uint8_t>& missing) {
  const auto nv = static_cast<std::size_t>(n.rows());
  std::size_t count = 0;
  for (std::size_t v = 0; v < nv; ++v)
    if (missing[v]) {
      n.row(v).setZero();
      ++count;
    }
  if (count == 0) return 0;
  for (Eigen::Index f = 0; f < faces.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t a = faces(f, c), b = faces(f, (c + 1) % 3);
      if (missing[a] && !missing[b]) n.row(a) += n.row(b);
      if (missing[b] && !missing[a]) n.row(b) += n.row(a);
    }
  for (std::size_t v = 0; v < nv; ++v) {
    if (!missing[v]) continue;
    const float len = n.row(v).norm();
    if (len > 0.0f && std::isfinite(len))
      n.row(v) /= len;
    else
      n.row(v) << 0.0f, 0.0f, 1.0f;
  }
  return count;
}

// Segmentator (ScanNet/ScanNet Segmentator/segmentator.cpp) face loop, operation for operation
// so that the floats come out bit-identical; only zero-area faces are skipped (they give NaN
// there). This file is compiled with -ffp-contract=off so no multiply-add gets fused.
void scannet_normals(const PositionsView& p, const FacesView& faces, VertexNormalsResult& out) {
  const auto nv = static_cast<std::size_t>(p.rows());
  out.normals = uninitialised_normals(nv);
  out.normals.setZero();
  std::vector<int> counts(nv, 0);
  float* N = out.normals.data();
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    const std::uint32_t i1 = faces(f, 0), i2 = faces(f, 1), i3 = faces(f, 2);
    const float ux = p(i2, 0) - p(i1, 0), uy = p(i2, 1) - p(i1, 1), uz = p(i2, 2) - p(i1, 2);
    const float vx = p(i3, 0) - p(i1, 0), vy = p(i3, 1) - p(i1, 1), vz = p(i3, 2) - p(i1, 2);
    float cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
    const float n = std::sqrt(cx * cx + cy * cy + cz * cz);
    if (!(n > 0.0f) || !std::isfinite(n)) {
      ++out.degenerate_faces;
      continue;
    }
    cx /= n;
    cy /= n;
    cz /= n;
    for (const std::uint32_t i : {i1, i2, i3}) {
      const float t = 1.0f / (static_cast<float>(counts[i]) + 1.0f);
      const float u = 1.0f - t;
      float* a = N + 3 * std::size_t{i};
      a[0] = t * cx + u * a[0];
      a[1] = t * cy + u * a[1];
      a[2] = t * cz + u * a[2];
      ++counts[i];
    }
  }
  // Only faceless vertices are missing: a vertex whose face normals cancel keeps its (near-)zero
  // mean as in the Segmentator (w = 1 to its neighbours, finite).
  std::vector<std::uint8_t> missing(nv);
  for (std::size_t v = 0; v < nv; ++v) missing[v] = counts[v] == 0;
  out.fallback_vertices = apply_fallback(out.normals, faces, missing);
}

void paper_normals(const PositionsView& p, const FacesView& faces, std::span<const std::uint32_t> edges,
                   const VertexNormalsOptions& options, VertexNormalsResult& out) {
  const auto nv = static_cast<std::size_t>(p.rows());
  out.normals = uninitialised_normals(nv);
  NormalsMatrix& n = out.normals;
  float* N = n.data();
  // Area-weighted: the unnormalised cross product is twice the area times the unit normal. The
  // faces are summed in two fixed halves, each into its own accumulator, in face order, and the
  // halves added: parallel, yet the bits never depend on the thread count.
  Scratch<float> second(3 * nv);
  std::size_t degenerate[2] = {0, 0};
  const auto nf = static_cast<std::size_t>(faces.rows());
  auto accumulate = [&](float* acc, std::size_t first, std::size_t last, std::size_t& bad) {
    std::fill(acc, acc + 3 * nv, 0.0f);
    for (std::size_t f = first; f < last; ++f) {
      const std::uint32_t i0 = faces(f, 0), i1 = faces(f, 1), i2 = faces(f, 2);
      const Eigen::Vector3f p0 = p.row(i0).transpose();
      const Eigen::Vector3f c = (p.row(i1).transpose() - p0).cross(p.row(i2).transpose() - p0);
      const float sq = c.squaredNorm();
      if (!(sq > 0.0f) || !std::isfinite(sq)) {
        ++bad;
        continue;
      }
      for (const std::uint32_t i : {i0, i1, i2}) {
        float* x = acc + 3 * std::size_t{i};
        x[0] += c(0), x[1] += c(1), x[2] += c(2);
      }
    }
  };
  tbb::parallel_invoke([&] { accumulate(N, 0, nf / 2, degenerate[0]); },
                       [&] { accumulate(second.data(), nf / 2, nf, degenerate[1]); });
  out.degenerate_faces = degenerate[0] + degenerate[1];
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, 3 * nv, 1 << 16), [&](const auto& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) N[i] += second[i];
  });
  Scratch<float>().swap(second);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 1 << 14), [&](const auto& r) {
    for (std::size_t v = r.begin(); v < r.end(); ++v) {
      const float sq = n.row(v).squaredNorm();
      if (sq > std::numeric_limits<float>::min() && std::isfinite(sq))
        n.row(v) /= std::sqrt(sq);
      else
        n.row(v).setZero();  // missing: the fallback below
    }
  });
  std::vector<std::uint8_t> missing(nv);
  for (std::size_t v = 0; v < nv; ++v) missing[v] = n(v, 0) == 0.0f && n(v, 1) == 0.0f && n(v, 2) == 0.0f;
  out.fallback_vertices = apply_fallback(n, faces, missing);

  const std::size_t ne = edges.size();
  if (ne == 0) return;
  // Mean edge length, summed per fixed chunk so that it never depends on the thread count.
  constexpr std::size_t kChunk = 1 << 16;
  const std::size_t chunks = (ne + kChunk - 1) / kChunk;
  std::vector<double> partial(chunks, 0.0);
  tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t c) {
    double s = 0;
    for (std::size_t k = c * kChunk, end = std::min(ne, k + kChunk); k < end; ++k) {
      const auto [a, b] = half_edge_ends(faces, edges[k]);
      s += (p.row(a) - p.row(b)).norm();
    }
    partial[c] = s;
  });
  double total = 0;
  for (const double s : partial) total += s;
  out.mean_edge_length = total / static_cast<double>(ne);
  if (options.smoothing <= 0.0 || options.iterations <= 0) return;

  const double sigma_s = options.smoothing * out.mean_edge_length;
  const float inv_s = sigma_s > 0.0 ? static_cast<float>(1.0 / (2.0 * sigma_s * sigma_s)) : 0.0f;
  const float inv_r = static_cast<float>(1.0 / (2.0 * options.normal_sigma * options.normal_sigma));
  // Jacobi passes: acc = n + Σ w·n_other over the edges, then n = acc / |acc|. As above, the
  // edges are summed in two fixed halves into two accumulators, each in edge order.
  Scratch<float> acc(3 * nv), half(3 * nv);
  auto scatter = [&](float* sum, std::size_t first, std::size_t last) {
    for (std::size_t k = first; k < last; ++k) {
      const auto [a, b] = half_edge_ends(faces, edges[k]);
      const float* pa = p.data() + a * p.outerStride();
      const float* pb = p.data() + b * p.outerStride();
      const float* na = N + 3 * std::size_t{a};
      const float* nb = N + 3 * std::size_t{b};
      const float dx = pa[0] - pb[0], dy = pa[1] - pb[1], dz = pa[2] - pb[2];
      const float ex = na[0] - nb[0], ey = na[1] - nb[1], ez = na[2] - nb[2];
      const float w = std::exp(-((dx * dx + dy * dy + dz * dz) * inv_s + (ex * ex + ey * ey + ez * ez) * inv_r));
      float* sa = sum + 3 * std::size_t{a};
      float* sb = sum + 3 * std::size_t{b};
      sa[0] += w * nb[0], sa[1] += w * nb[1], sa[2] += w * nb[2];
      sb[0] += w * na[0], sb[1] += w * na[1], sb[2] += w * na[2];
    }
  };
  for (int it = 0; it < options.iterations; ++it) {
    tbb::parallel_invoke(
        [&] {
          std::copy(N, N + 3 * nv, acc.data());  // self weight 1
          scatter(acc.data(), 0, ne / 2);
        },
        [&] {
          std::fill(half.begin(), half.end(), 0.0f);
          scatter(half.data(), ne / 2, ne);
        });
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, 3 * nv, 1 << 16), [&](const auto& r) {
      for (std::size_t i = r.begin(); i < r.end(); ++i) acc[i] += half[i];
    });
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 1 << 14), [&](const auto& r) {
      for (std::size_t v = r.begin(); v < r.end(); ++v) {
        const float* x = acc.data() + 3 * v;
        const float sq = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
        if (sq > std::numeric_limits<float>::min() && std::isfinite(sq)) {  // else: opposite normals cancel, keep n
          const float inv = 1.0f / std::sqrt(sq);
          N[3 * v] = x[0] * inv, N[3 * v + 1] = x[1] * inv, N[3 * v + 2] = x[2] * inv;
        }
      }
    });
  }
}

}  // namespace

std::string VertexNormalsOptions::validate() const {
  if (!(smoothing >= 0.0) || !std::isfinite(smoothing)) return "smoothing must be finite and >= 0";
  if (!(normal_sigma > 0.0) || !std::isfinite(normal_sigma)) return "normal_sigma must be finite and > 0";
  if (iterations < 0 || iterations > 100) return "iterations must lie in 0..100";
  if (threads < 0) return "threads must be >= 0 (0 = all)";
  return {};
}

PageVector<std::uint32_t> vertex_graph_edges(const FacesView& faces, std::size_t vertex_count, int threads) {
  const auto nf = static_cast<std::size_t>(faces.rows());
  PageVector<std::uint32_t> out;
  if (nf == 0 || vertex_count == 0) return out;
  tbb::task_arena arena(thread_count(threads));
  arena.execute([&] {
    // Bucket every half-edge by its smaller endpoint (counting sort, ascending id within a
    // bucket), the faces in two fixed halves counted and filled in parallel.
    const std::size_t mid = nf / 2;
    Scratch<std::uint32_t> start(vertex_count + 1), upper(vertex_count);
    auto count = [&](std::uint32_t* c, std::size_t first, std::size_t last) {
      for (std::size_t f = first; f < last; ++f) {
        const std::uint32_t v0 = faces(f, 0), v1 = faces(f, 1), v2 = faces(f, 2);
        if (v0 != v1) ++c[std::min(v0, v1)];
        if (v0 != v2) ++c[std::min(v0, v2)];
        if (v2 != v1) ++c[std::min(v2, v1)];
      }
    };
    tbb::parallel_invoke(
        [&] {
          std::fill(start.begin(), start.end(), 0u);
          count(start.data() + 1, 0, mid);
        },
        [&] {
          std::fill(upper.begin(), upper.end(), 0u);
          count(upper.data(), mid, nf);
        });
    // start[v + 1] holds the lower half's count of v, upper[v] the upper half's: prefix sums,
    // and upper[v] becomes the upper half's write cursor.
    std::size_t run = 0;
    for (std::size_t v = 0; v < vertex_count; ++v) {
      const std::uint32_t lower = start[v + 1], up = upper[v];
      start[v] = static_cast<std::uint32_t>(run);
      upper[v] = static_cast<std::uint32_t>(run + lower);
      run += lower + up;
    }
    start[vertex_count] = static_cast<std::uint32_t>(run);
    Scratch<std::uint32_t> entry(run);
    {
      Scratch<std::uint32_t> cursor(start.begin(), start.end() - 1);
      auto fill = [&](std::uint32_t* cur, std::size_t first, std::size_t last) {
        for (std::size_t f = first; f < last; ++f) {
          const std::uint32_t v0 = faces(f, 0), v1 = faces(f, 1), v2 = faces(f, 2);
          const auto e = static_cast<std::uint32_t>(3 * f);
          if (v0 != v1) entry[cur[std::min(v0, v1)]++] = e;
          if (v0 != v2) entry[cur[std::min(v0, v2)]++] = e + 1;
          if (v2 != v1) entry[cur[std::min(v2, v1)]++] = e + 2;
        }
      };
      tbb::parallel_invoke([&] { fill(cursor.data(), 0, mid); }, [&] { fill(upper.data(), mid, nf); });
    }
    Scratch<std::uint32_t>().swap(upper);
    // Per bucket: order by the other endpoint (then id); the first id of each run is kept.
    Scratch<std::uint8_t> keep(3 * nf);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, 3 * nf, 1 << 18), [&](const auto& r) {
      std::fill(keep.data() + r.begin(), keep.data() + r.end(), std::uint8_t{0});
    });
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, vertex_count, 1 << 12), [&](const auto& r) {
      std::vector<std::uint64_t> keys;
      for (std::size_t v = r.begin(); v < r.end(); ++v) {
        const std::uint32_t b = start[v], e = start[v + 1];
        keys.clear();
        for (std::uint32_t i = b; i < e; ++i) {
          const auto [x, y] = half_edge_ends(faces, entry[i]);
          const std::uint64_t key = std::uint64_t{x == v ? y : x} << 32 | entry[i];
          std::size_t j = keys.size();  // insertion sort: buckets hold a handful of entries
          keys.push_back(key);
          for (; j > 0 && keys[j - 1] > key; --j) keys[j] = keys[j - 1];
          keys[j] = key;
        }
        for (std::size_t i = 0; i < keys.size(); ++i)
          if (i == 0 || (keys[i] >> 32) != (keys[i - 1] >> 32)) keep[static_cast<std::uint32_t>(keys[i])] = 1;
      }
    });
    Scratch<std::uint32_t>().swap(entry);
    Scratch<std::uint32_t>().swap(start);
    // Ascending ids: count per block, then write.
    constexpr std::size_t kBlock = 1 << 18;
    const std::size_t blocks = (3 * nf + kBlock - 1) / kBlock;
    std::vector<std::size_t> block_start(blocks + 1, 0);
    tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t k) {
      std::size_t n = 0;
      for (std::size_t e = k * kBlock, end = std::min(3 * nf, e + kBlock); e < end; ++e) n += keep[e];
      block_start[k + 1] = n;
    });
    for (std::size_t k = 0; k < blocks; ++k) block_start[k + 1] += block_start[k];
    out.resize(block_start[blocks]);
    tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t k) {
      std::size_t w = block_start[k];
      for (std::size_t e = k * kBlock, end = std::min(3 * nf, e + kBlock); e < end; ++e)
        if (keep[e]) out[w++] = static_cast<std::uint32_t>(e);
    });
  });
  return out;
}

VertexNormalsResult vertex_normals(const PositionsView& positions, const FacesView& faces,
                                   std::span<const std::uint32_t> edges, const VertexNormalsOptions& options) {
  if (auto e = options.validate(); !e.empty()) throw std::invalid_argument("vertex_normals: " + e);
  VertexNormalsResult out;
  tbb::task_arena arena(thread_count(options.threads));
  arena.execute([&] {
    if (options.flavour == NormalsFlavour::scannet)
      scannet_normals(positions, faces, out);
    else
      paper_normals(positions, faces, edges, options, out);
  });
  return out;
}

VertexNormalsResult vertex_normals(const PositionsView& positions, const FacesView& faces,
                                   const VertexNormalsOptions& options) {
  if (options.flavour == NormalsFlavour::scannet) return vertex_normals(positions, faces, {}, options);
  const auto edges = vertex_graph_edges(faces, static_cast<std::size_t>(positions.rows()), options.threads);
  return vertex_normals(positions, faces, edges, options);
}

}  // namespace sm::algo
