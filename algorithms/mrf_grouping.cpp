#include "algorithms/mrf_grouping.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <tuple>
#include <unordered_map>

namespace sm::algo {

namespace {

constexpr std::uint32_t kNone = ~std::uint32_t{0};
constexpr double kSeparate = 1e9;  // ψ for equal labels of the two stroke ends (paper §6)

// Sufficient statistics of a class, flat: count, then per feature (colour, normal) the sum
// (3) and the upper triangle of the sum of outer products (xx, xy, xz, yy, yz, zz).
struct Stats {
  std::array<double, 19> v{};  // n | colour: s0 s1 s2 q00 q01 q02 q11 q12 q22 | normal: the same

  // One node of weight w: w samples at (c, nn).
  static Stats of(const Eigen::Vector3d& c, const Eigen::Vector3d& nn, double w) {
    Stats s;
    s.v[0] = w;
    for (int b = 0; b < 2; ++b) {
      const Eigen::Vector3d& x = b == 0 ? c : nn;
      double* f = s.v.data() + 1 + 9 * b;
      f[0] = w * x(0), f[1] = w * x(1), f[2] = w * x(2);
      f[3] = w * x(0) * x(0), f[4] = w * x(0) * x(1), f[5] = w * x(0) * x(2), f[6] = w * x(1) * x(1),
      f[7] = w * x(1) * x(2), f[8] = w * x(2) * x(2);
    }
    return s;
  }
  double n() const { return v[0]; }
  Stats& operator+=(const Stats& o) {
    for (std::size_t i = 0; i < v.size(); ++i) v[i] += o.v[i];
    return *this;
  }
  Stats& operator-=(const Stats& o) {
    for (std::size_t i = 0; i < v.size(); ++i) v[i] -= o.v[i];
    return *this;
  }
};

// Σ_{i∈class} −log G(xᵢ; μ, Σ) for one 3-D feature with Σ = (M + κσ²I)/(n + κ) (SEG-18), M the
// scatter about the mean: (n/2)(3 log 2π + log det Σ) + ½ tr(Σ⁻¹ M), and since
// M = (n + κ)Σ − κσ²I, tr(Σ⁻¹ M) = 3(n + κ) − κσ² tr(Σ⁻¹). Closed form for the symmetric 3 × 3
// Σ; returns the cost without the (n/2) log det Σ term, whose det goes to `det`.
inline double block_cost_without_log(double n, const double* f, double kappa_var, double kappa, double& det) {
  const double inv = 1.0 / (n + kappa), in = 1.0 / n;
  const double a = (f[3] - f[0] * f[0] * in + kappa_var) * inv, b = (f[4] - f[0] * f[1] * in) * inv,
               c = (f[5] - f[0] * f[2] * in) * inv, d = (f[6] - f[1] * f[1] * in + kappa_var) * inv,
               e = (f[7] - f[1] * f[2] * in) * inv, g = (f[8] - f[2] * f[2] * in + kappa_var) * inv;
  const double m0 = d * g - e * e, m1 = a * g - c * c, m2 = a * d - b * b;
  det = std::max(a * m0 - b * (b * g - c * e) + c * (b * e - c * d), 1e-150);
  constexpr double kLog2Pi = 1.8378770664093454836;
  return 0.5 * n * 3.0 * kLog2Pi + 0.5 * (3.0 * (n + kappa) - kappa_var * (m0 + m1 + m2) / det);
}

struct Model {
  double kc, kn, kappa;  // κσc², κσn², κ
  double cost(const Stats& s) const {
    const double n = s.n();
    if (n <= 0) return 0.0;
    double dc, dn;
    const double c = block_cost_without_log(n, s.v.data() + 1, kc, kappa, dc) +
                     block_cost_without_log(n, s.v.data() + 10, kn, kappa, dn);
    return c + 0.5 * n * std::log(dc * dn);  // one log for both blocks
  }
};

struct Edge {
  std::uint32_t to;
  double w;
};

// A binary min-heap of classes keyed by (ΔE, class, partner) with one entry per class, so that
// updates cost O(log #classes) and no stale entries pile up when a large class changes often.
class ClassHeap {
 public:
  struct Key {
    double delta;
    std::uint32_t cls, partner;
    bool operator<(const Key& o) const { return std::tie(delta, cls, partner) < std::tie(o.delta, o.cls, o.partner); }
  };
  explicit ClassHeap(std::size_t n) : pos_(n, kNone) {}
  bool empty() const { return heap_.empty(); }
  const Key& top() const { return heap_.front(); }
  void set(const Key& k) {  // insert or update the entry of k.cls
    std::size_t i = pos_[k.cls];
    if (i == kNone) {
      i = heap_.size();
      heap_.push_back(k);
      pos_[k.cls] = static_cast<std::uint32_t>(i);
    } else {
      heap_[i] = k;
    }
    down(up(i));
  }
  void erase(std::uint32_t cls) {
    const std::size_t i = pos_[cls];
    if (i == kNone) return;
    pos_[cls] = kNone;
    if (i + 1 == heap_.size()) {
      heap_.pop_back();
      return;
    }
    heap_[i] = heap_.back();
    heap_.pop_back();
    pos_[heap_[i].cls] = static_cast<std::uint32_t>(i);
    down(up(i));
  }

 private:
  std::size_t up(std::size_t i) {
    while (i > 0) {
      const std::size_t p = (i - 1) / 2;
      if (!(heap_[i] < heap_[p])) break;
      swap(i, p);
      i = p;
    }
    return i;
  }
  void down(std::size_t i) {
    for (;;) {
      const std::size_t l = 2 * i + 1, r = l + 1;
      std::size_t m = i;
      if (l < heap_.size() && heap_[l] < heap_[m]) m = l;
      if (r < heap_.size() && heap_[r] < heap_[m]) m = r;
      if (m == i) return;
      swap(i, m);
      i = m;
    }
  }
  void swap(std::size_t i, std::size_t j) {
    std::swap(heap_[i], heap_[j]);
    pos_[heap_[i].cls] = static_cast<std::uint32_t>(i);
    pos_[heap_[j].cls] = static_cast<std::uint32_t>(j);
  }
  std::vector<Key> heap_;
  std::vector<std::uint32_t> pos_;
};

// The optimiser over nodes 0 … n−1 (SEG-20).
class Solver {
 public:
  Solver(const Model& model, std::vector<Stats> node, std::vector<std::vector<Edge>> adj, double gamma,
         std::optional<std::array<std::uint32_t, 2>> apart, std::size_t max_classes)
      : max_classes_(max_classes), model_(model), node_(std::move(node)), adj_(std::move(adj)), gamma_(gamma), apart_(apart) {
    const std::size_t n = node_.size();
    classes_ = n;
    label_.resize(n);
    for (std::size_t i = 0; i < n; ++i) label_[i] = static_cast<std::uint32_t>(i);
    stats_ = node_;
    cost_.resize(n);
    for (std::size_t i = 0; i < n; ++i) cost_[i] = model_.cost(stats_[i]);
    members_.assign(n, 1);
  }

  void run(int max_rounds, int icm_sweeps, MrfGroupingResult& out) {
    for (int round = 0; round < max_rounds; ++round) {
      ++out.rounds;
      const std::size_t merged = greedy();
      const std::size_t moved = icm(icm_sweeps);
      out.merges += merged;
      out.icm_moves += moved;
      if (moved == 0) break;
    }
    out.evaluations = evaluations_;
  }

  const std::vector<std::uint32_t>& labels() const { return label_; }

 private:
  // Classes a and b hold the two stroke ends (greedy keeps end_class_ current while it merges).
  bool forbidden(std::uint32_t a, std::uint32_t b) const {
    if (!apart_) return false;
    return (a == end_class_[0] && b == end_class_[1]) || (a == end_class_[1] && b == end_class_[0]);
  }

  // Greedy merging of adjacent classes, best energy decrease first (SEG-20). Class adjacency
  // (Potts weight between classes) is rebuilt from the node graph, so that it also serves after
  // ICM moves. Each class keeps its best merge (most negative ΔE, then smallest partner id) in an
  // indexed heap of classes; a merge moves the smaller adjacency into the larger.
  std::size_t greedy() {
    const std::size_t n = node_.size();
    std::vector<std::unordered_map<std::uint32_t, double>> cadj(n);
    for (std::size_t i = 0; i < n; ++i)
      for (const Edge& e : adj_[i]) {
        const std::uint32_t a = label_[i], b = label_[e.to];
        if (a != b) cadj[a][b] += e.w;
      }
    struct Best {
      double delta = 0;
      std::uint32_t partner = kNone;
    };
    if (apart_) end_class_ = {label_[(*apart_)[0]], label_[(*apart_)[1]]};
    std::vector<Best> best(n);
    ClassHeap heap(n);
    auto delta_of = [&](std::uint32_t a, std::uint32_t b, double w) {
      ++evaluations_;
      if (forbidden(a, b)) return std::numeric_limits<double>::infinity();  // never merged
      Stats s = stats_[a];
      s += stats_[b];
      return model_.cost(s) - cost_[a] - cost_[b] - 2.0 * gamma_ * w;
    };
    auto better = [](double d, std::uint32_t p, const Best& b) {
      return b.partner == kNone || d < b.delta || (d == b.delta && p < b.partner);
    };
    auto publish = [&](std::uint32_t c) {
      if (best[c].partner != kNone)
        heap.set({best[c].delta, c, best[c].partner});
      else
        heap.erase(c);
    };
    auto rescan = [&](std::uint32_t c) {
      best[c] = Best{};
      for (const auto& [x, w] : cadj[c]) {
        const double d = delta_of(c, x, w);
        if ((d < 0 || (forcing() && std::isfinite(d))) && better(d, x, best[c])) best[c] = {d, x};
      }
      publish(c);
    };
    for (std::uint32_t c = 0; c < n; ++c)
      if (members_[c] > 0) rescan(c);
    // Lazy re-scoring: a merge only marks the merged class and its neighbours dirty; a dirty class
    // is re-scored when it reaches the top of the heap (and re-inserted), or, if it has no entry,
    // by the sweep over all dirty classes once the heap is empty. So a merge into a large class
    // costs flags, not energy evaluations, for its many neighbours; the merge order stays
    // best-first up to stale keys, and the loop ends only when no class has a merge that lowers E.
    std::vector<std::uint8_t> dirty(n, 0);
    std::vector<std::uint32_t> parent(n);
    for (std::uint32_t i = 0; i < n; ++i) parent[i] = i;
    std::size_t merges = 0;
    for (;;) {
      while (!heap.empty()) {
        auto [delta, a, b] = heap.top();
        if (delta >= 0 && !forcing()) {  // the forced merges are done: only those that lower E
          if (dirty[a]) {
            dirty[a] = 0;
            rescan(a);
          } else {
            heap.erase(a);
          }
          continue;
        }
        if (dirty[a]) {
          dirty[a] = 0;
          rescan(a);
          continue;
        }
        if (cadj[a].size() < cadj[b].size()) std::swap(a, b);  // b (the smaller adjacency) into a
        stats_[a] += stats_[b];
        cost_[a] = model_.cost(stats_[a]);
        members_[a] += members_[b];
        members_[b] = 0;
        stats_[b] = Stats{};
        cost_[b] = 0;
        parent[b] = a;
        for (auto& e : end_class_)
          if (e == b) e = a;
        best[b] = Best{};
        heap.erase(b);
        dirty[b] = 0;
        ++merges;
        --classes_;
        cadj[a].erase(b);
        for (const auto& [x, w] : cadj[b]) {
          if (x == a) continue;
          cadj[a][x] += w;
          auto& back = cadj[x];
          back.erase(b);
          back[a] += w;
        }
        std::unordered_map<std::uint32_t, double>().swap(cadj[b]);
        heap.erase(a);
        dirty[a] = 1;
        for (const auto& [x, w] : cadj[a]) dirty[x] = 1;
      }
      bool any = false;
      for (std::uint32_t c = 0; c < n; ++c)
        if (dirty[c] && members_[c] > 0) {
          dirty[c] = 0;
          rescan(c);
          any = any || best[c].partner != kNone;
        }
      if (!any) break;
    }
    // Node labels follow the merges.
    auto find = [&](std::uint32_t x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    for (auto& l : label_) l = find(l);
    return merges;
  }

  // ICM: each node, in order, moves to the neighbouring (or a new) class that lowers E most.
  std::size_t icm(int sweeps) {
    const std::size_t n = node_.size();
    std::vector<std::uint32_t> free_ids;
    for (std::uint32_t c = 0; c < n; ++c)
      if (members_[c] == 0) free_ids.push_back(c);
    std::reverse(free_ids.begin(), free_ids.end());  // pop smallest first
    std::size_t moves = 0;
    std::vector<Edge> sums;
    for (int sweep = 0; sweep < sweeps; ++sweep) {
      std::size_t moved = 0;
      for (std::uint32_t i = 0; i < n; ++i) {
        const std::uint32_t from = label_[i];
        sums.clear();
        for (const Edge& e : adj_[i]) {
          const std::uint32_t l = label_[e.to];
          auto it = std::find_if(sums.begin(), sums.end(), [&](const Edge& s) { return s.to == l; });
          if (it == sums.end())
            sums.push_back({l, e.w});
          else
            it->w += e.w;
        }
        double w_from = 0;
        for (const Edge& s : sums)
          if (s.to == from) w_from = s.w;
        Stats rest = stats_[from];
        rest -= node_[i];
        const double rest_cost = members_[from] > 1 ? model_.cost(rest) : 0.0;
        const double base = rest_cost - cost_[from];
        const bool is_end = apart_ && (i == (*apart_)[0] || i == (*apart_)[1]);
        const std::uint32_t other_end = is_end ? label_[i == (*apart_)[0] ? (*apart_)[1] : (*apart_)[0]] : kNone;
        double best = -1e-9;
        std::uint32_t target = kNone;
        for (const Edge& s : sums) {
          if (s.to == from || s.to == other_end) continue;
          Stats joined = stats_[s.to];
          joined += node_[i];
          const double delta = base + model_.cost(joined) - cost_[s.to] + 2.0 * gamma_ * (w_from - s.w);
          ++evaluations_;
          if (delta < best || (delta == best && target != kNone && s.to < target)) {
            best = delta;
            target = s.to;
          }
        }
        if (members_[from] > 1 && !free_ids.empty() && max_classes_ == 0) {  // a limit admits no new class
          const double delta = base + model_.cost(node_[i]) + 2.0 * gamma_ * w_from;
          if (delta < best) {
            best = delta;
            target = free_ids.back();
          }
        }
        if (target == kNone) continue;
        if (members_[target] == 0) {
          free_ids.pop_back();
          ++classes_;
        }
        stats_[from] = rest;
        cost_[from] = rest_cost;
        if (--members_[from] == 0) {
          stats_[from] = Stats{};
          free_ids.push_back(from);
          --classes_;
        }
        stats_[target] += node_[i];
        cost_[target] = model_.cost(stats_[target]);
        ++members_[target];
        label_[i] = target;
        ++moved;
      }
      moves += moved;
      if (moved == 0) break;
    }
    return moves;
  }

  // SEG-28: with a class limit, merges continue past ΔE ≥ 0 (best first) while more classes
  // than the limit remain.
  bool forcing() const { return max_classes_ > 0 && classes_ > max_classes_; }

  std::size_t evaluations_ = 0;
  std::size_t classes_ = 0, max_classes_ = 0;
  std::array<std::uint32_t, 2> end_class_{kNone, kNone};
  const Model& model_;
  std::vector<Stats> node_;
  std::vector<std::vector<Edge>> adj_;
  double gamma_;
  std::optional<std::array<std::uint32_t, 2>> apart_;
  std::vector<std::uint32_t> label_;     // class of each node
  std::vector<Stats> stats_;             // per class id
  std::vector<double> cost_;             // per class id
  std::vector<std::uint32_t> members_;   // per class id
};

// CSR from (min << 32 | max, boundary) pairs sorted by key, each pair once.
SupervertexGraph graph_from_pairs(const std::vector<std::pair<std::uint64_t, std::uint32_t>>& pairs, std::uint32_t count) {
  SupervertexGraph g;
  g.offsets.assign(std::size_t{count} + 1, 0);
  for (const auto& [key, c] : pairs) {
    ++g.offsets[(key >> 32) + 1];
    ++g.offsets[(key & 0xffffffffu) + 1];
  }
  for (std::size_t s = 0; s < count; ++s) g.offsets[s + 1] += g.offsets[s];
  g.neighbour.resize(g.offsets[count]);
  g.boundary.resize(g.offsets[count]);
  std::vector<std::uint32_t> cursor(g.offsets.begin(), g.offsets.end() - 1);
  // Ascending neighbours per supervertex: pairs are sorted by (min, max); for s the neighbours
  // below s come from pairs (t, s) in ascending t, those above from (s, t) in ascending t. Fill
  // in two passes so each list is ascending.
  for (const auto& [key, c] : pairs) {
    const auto a = static_cast<std::uint32_t>(key >> 32), b = static_cast<std::uint32_t>(key & 0xffffffffu);
    g.neighbour[cursor[b]] = a;  // a < b: a is a lower neighbour of b
    g.boundary[cursor[b]++] = c;
  }
  for (const auto& [key, c] : pairs) {
    const auto a = static_cast<std::uint32_t>(key >> 32), b = static_cast<std::uint32_t>(key & 0xffffffffu);
    g.neighbour[cursor[a]] = b;
    g.boundary[cursor[a]++] = c;
  }
  return g;
}

}  // namespace

std::string MrfGroupingOptions::validate() const {
  if (!(gamma >= 0.0) || !std::isfinite(gamma)) return "gamma must be finite and >= 0";
  if (!(color_sigma > 0.0) || !std::isfinite(color_sigma)) return "color_sigma must be finite and > 0";
  if (!(normal_sigma > 0.0) || !std::isfinite(normal_sigma)) return "normal_sigma must be finite and > 0";
  if (!(prior_strength > 0.0) || !std::isfinite(prior_strength)) return "prior_strength must be finite and > 0";
  if (!(contrast_sigma >= 0.0) || !std::isfinite(contrast_sigma)) return "contrast_sigma must be finite and >= 0";
  if (max_rounds < 1) return "max_rounds must be at least 1";
  if (icm_sweeps < 0) return "icm_sweeps must be >= 0";
  if (must_separate && max_classes == 1) return "max_classes must be 0 or at least 2 when two supervertices must separate";
  {
    std::vector<std::uint32_t> sorted = subset;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) return "subset lists a supervertex twice";
    if (must_separate) {
      const auto [a, b] = *must_separate;
      if (a == b) return "must_separate needs two different supervertices";
      if (!subset.empty() && (!std::binary_search(sorted.begin(), sorted.end(), a) ||
                              !std::binary_search(sorted.begin(), sorted.end(), b)))
        return "must_separate supervertices must lie in the subset";
    }
  }
  return {};
}

SupervertexGraph supervertex_adjacency(const FacesView& faces, std::span<const std::uint32_t> supervertex,
                                       std::uint32_t count) {
  // Face sides between different supervertices, bucketed by the smaller id (counting sort), each
  // bucket then sorted on its own: linear but for the small per-bucket sorts.
  std::vector<std::uint32_t> start(std::size_t{count} + 2, 0);
  auto for_sides = [&](auto&& visit) {
    for (Eigen::Index f = 0; f < faces.rows(); ++f) {
      const std::uint32_t s0 = supervertex[faces(f, 0)], s1 = supervertex[faces(f, 1)], s2 = supervertex[faces(f, 2)];
      if (s0 == s1 && s1 == s2) continue;
      if (s0 != s1) visit(std::min(s0, s1), std::max(s0, s1));
      if (s1 != s2) visit(std::min(s1, s2), std::max(s1, s2));
      if (s2 != s0) visit(std::min(s2, s0), std::max(s2, s0));
    }
  };
  for_sides([&](std::uint32_t a, std::uint32_t) { ++start[std::size_t{a} + 2]; });
  for (std::size_t k = 2; k < start.size(); ++k) start[k] += start[k - 1];
  std::vector<std::uint32_t> other(start.back());
  for_sides([&](std::uint32_t a, std::uint32_t b) { other[start[std::size_t{a} + 1]++] = b; });
  // Now bucket a is other[start[a] … start[a + 1]).
  std::vector<std::pair<std::uint64_t, std::uint32_t>> unique;
  {
    std::vector<std::vector<std::pair<std::uint64_t, std::uint32_t>>> per(count);
    tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, count, 256), [&](const auto& r) {
      for (std::uint32_t a = r.begin(); a < r.end(); ++a) {
        std::sort(other.begin() + start[a], other.begin() + start[a + 1]);
        for (std::uint32_t i = start[a]; i < start[a + 1];) {
          std::uint32_t j = i;
          while (j < start[a + 1] && other[j] == other[i]) ++j;
          per[a].emplace_back(std::uint64_t{a} << 32 | other[i], j - i);
          i = j;
        }
      }
    });
    for (auto& list : per) unique.insert(unique.end(), list.begin(), list.end());
  }
  return graph_from_pairs(unique, count);
}

SupervertexFeatures supervertex_features(const NormalsView& normals, const ColorsView& colors,
                                         std::span<const std::uint32_t> supervertex, std::uint32_t count) {
  SupervertexFeatures f;
  f.color.setZero(count, 3);
  f.normal.setZero(count, 3);
  f.size.assign(count, 0);
  for (std::size_t v = 0; v < supervertex.size(); ++v) {
    const std::uint32_t s = supervertex[v];
    f.color.row(s) += colors.row(static_cast<Eigen::Index>(v)).cast<double>();
    f.normal.row(s) += normals.row(static_cast<Eigen::Index>(v)).cast<double>();
    ++f.size[s];
  }
  for (std::uint32_t s = 0; s < count; ++s) {
    if (f.size[s] > 0) f.color.row(s) /= 255.0 * f.size[s];
    const double len = f.normal.row(s).norm();
    if (len > 1e-12) f.normal.row(s) /= len;
  }
  return f;
}

std::pair<SupervertexFeatures, SupervertexGraph> subset_supervertex_problem(
    const PositionsView& positions, const FacesView& faces, const ColorsView& colors,
    std::span<const std::uint32_t> supervertex, std::uint32_t count, std::span<const std::uint32_t> subset) {
  std::vector<std::uint8_t> in(count, 0);
  for (const std::uint32_t s : subset) in[s] = 1;
  SupervertexFeatures f;
  f.color.setZero(count, 3);
  f.normal.setZero(count, 3);
  f.size.assign(count, 0);
  // Sides between two subset supervertices, as (min, max) keys, counted after a sort.
  std::vector<std::uint64_t> sides;
  for (Eigen::Index i = 0; i < faces.rows(); ++i) {
    const std::uint32_t v[3] = {faces(i, 0), faces(i, 1), faces(i, 2)};
    const std::uint32_t s[3] = {supervertex[v[0]], supervertex[v[1]], supervertex[v[2]]};
    if (!(in[s[0]] | in[s[1]] | in[s[2]])) continue;
    const Eigen::Vector3d a = positions.row(v[0]).cast<double>(), b = positions.row(v[1]).cast<double>(),
                          c = positions.row(v[2]).cast<double>();
    const Eigen::Vector3d area_normal = 0.5 * (b - a).cross(c - a);  // |·| = area
    for (int k = 0; k < 3; ++k) {
      if (in[s[k]]) f.normal.row(s[k]) += area_normal.transpose();
      const std::uint32_t t = s[(k + 1) % 3];
      if (s[k] != t && in[s[k]] && in[t]) sides.push_back(std::uint64_t{std::min(s[k], t)} << 32 | std::max(s[k], t));
    }
  }
  for (std::size_t v = 0; v < supervertex.size(); ++v) {
    const std::uint32_t s = supervertex[v];
    if (!in[s]) continue;
    f.color.row(s) += colors.row(static_cast<Eigen::Index>(v)).cast<double>();
    ++f.size[s];
  }
  for (const std::uint32_t s : subset) {
    if (f.size[s] > 0) f.color.row(s) /= 255.0 * f.size[s];
    const double len = f.normal.row(s).norm();
    if (len > 1e-300) f.normal.row(s) /= len;
  }
  std::sort(sides.begin(), sides.end());
  std::vector<std::pair<std::uint64_t, std::uint32_t>> unique;
  for (std::size_t i = 0; i < sides.size();) {
    std::size_t j = i;
    while (j < sides.size() && sides[j] == sides[i]) ++j;
    unique.emplace_back(sides[i], static_cast<std::uint32_t>(j - i));
    i = j;
  }
  return {std::move(f), graph_from_pairs(unique, count)};
}

MrfGroupingResult mrf_grouping(const SupervertexFeatures& features, const SupervertexGraph& graph,
                               const MrfGroupingOptions& options) {
  MrfGroupingResult out;
  if (out.error = options.validate(); !out.error.empty()) return out;
  const auto count = static_cast<std::uint32_t>(features.size.size());
  if (features.color.rows() != count || features.normal.rows() != count || graph.offsets.size() != count + std::size_t{1}) {
    out.error = "features and graph disagree on the supervertex count";
    return out;
  }
  // Nodes: the subset, or every supervertex.
  std::vector<std::uint32_t> node_of(count, kNone);
  std::vector<std::uint32_t> sv_of;
  if (options.subset.empty()) {
    sv_of.resize(count);
    for (std::uint32_t s = 0; s < count; ++s) sv_of[s] = node_of[s] = s;
  } else {
    sv_of = options.subset;
    for (std::uint32_t k = 0; k < sv_of.size(); ++k) {
      if (sv_of[k] >= count) {
        out.error = "subset supervertex " + std::to_string(sv_of[k]) + " out of range";
        return out;
      }
      node_of[sv_of[k]] = k;
    }
  }
  std::optional<std::array<std::uint32_t, 2>> apart;
  if (options.must_separate) {
    const auto [a, b] = *options.must_separate;
    if (a >= count || b >= count || node_of[a] == kNone || node_of[b] == kNone || a == b) {
      out.error = "must_separate supervertices out of range or outside the subset";
      return out;
    }
    apart = std::array{node_of[a], node_of[b]};
  }
  const std::size_t n = sv_of.size();
  double mean_boundary = 1.0;
  if (options.boundary_weighted) {
    double total = 0;
    std::size_t edges = 0;
    for (std::size_t k = 0; k < n; ++k)
      for (std::uint32_t e = graph.offsets[sv_of[k]]; e < graph.offsets[sv_of[k] + 1]; ++e)
        if (node_of[graph.neighbour[e]] != kNone) {
          total += graph.boundary[e];
          ++edges;
        }
    if (edges > 0 && total > 0) mean_boundary = total / static_cast<double>(edges);
  }
  double mean_size = 1.0;
  if (options.size_weighted) {
    double total = 0;
    for (std::size_t k = 0; k < n; ++k) total += features.size[sv_of[k]];
    if (n > 0 && total > 0) mean_size = total / static_cast<double>(n);
  }
  std::vector<std::vector<Edge>> adj(n);
  std::vector<Stats> node(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t s = sv_of[k];
    const double weight = options.size_weighted ? std::max(features.size[s], 1u) / mean_size : 1.0;
    node[k] = Stats::of(features.color.row(s).transpose(), features.normal.row(s).transpose(), weight);
    for (std::uint32_t e = graph.offsets[s]; e < graph.offsets[s + 1]; ++e) {
      const std::uint32_t t = node_of[graph.neighbour[e]];
      if (t == kNone) continue;
      double w = options.boundary_weighted ? graph.boundary[e] / mean_boundary : 1.0;
      if (options.contrast_sigma > 0)
        w *= std::exp(-(features.color.row(s) - features.color.row(graph.neighbour[e])).squaredNorm() /
                      (2.0 * options.contrast_sigma * options.contrast_sigma));
      adj[k].push_back({t, w});
    }
  }
  const double kappa = options.prior_strength;
  const Model model{kappa * options.color_sigma * options.color_sigma,
                    kappa * options.normal_sigma * options.normal_sigma, kappa};
  Solver solver(model, node, adj, options.gamma, apart, options.max_classes);
  solver.run(options.max_rounds, options.icm_sweeps, out);
  const auto& label = solver.labels();

  // Regions: connected parts of the classes, numbered by smallest node (SEG-21).
  out.region.assign(n, kNone);
  std::vector<std::uint32_t> stack;
  for (std::uint32_t k = 0; k < n; ++k) {
    if (out.region[k] != kNone) continue;
    const std::uint32_t r = out.region_count++;
    out.region[k] = r;
    stack.push_back(k);
    while (!stack.empty()) {
      const std::uint32_t i = stack.back();
      stack.pop_back();
      for (const Edge& e : adj[i])
        if (out.region[e.to] == kNone && label[e.to] == label[i]) {
          out.region[e.to] = r;
          stack.push_back(e.to);
        }
    }
  }
  // Energy of the returned regions.
  std::vector<Stats> region_stats(out.region_count);
  for (std::size_t k = 0; k < n; ++k) region_stats[out.region[k]] += node[k];
  double energy = 0;
  for (const Stats& s : region_stats) energy += model.cost(s);
  for (std::uint32_t i = 0; i < n; ++i)
    for (const Edge& e : adj[i]) {
      if (e.to <= i) continue;
      if (apart && ((i == (*apart)[0] && e.to == (*apart)[1]) || (i == (*apart)[1] && e.to == (*apart)[0]))) continue;
      energy += options.gamma * e.w * (out.region[i] == out.region[e.to] ? -1.0 : 1.0);
    }
  if (apart) energy += options.gamma * (out.region[(*apart)[0]] == out.region[(*apart)[1]] ? kSeparate : -1.0);
  out.energy = energy;
  return out;
}

MrfGroupingResult mrf_grouping(const FacesView& faces, const NormalsView& normals, const ColorsView& colors,
                               std::span<const std::uint32_t> supervertex, std::uint32_t count,
                               const MrfGroupingOptions& options) {
  if (static_cast<std::size_t>(normals.rows()) != supervertex.size() ||
      static_cast<std::size_t>(colors.rows()) != supervertex.size()) {
    MrfGroupingResult out;
    out.error = "normals, colours and supervertex map differ in length";
    return out;
  }
  for (const std::uint32_t s : supervertex)
    if (s >= count) {
      MrfGroupingResult out;
      out.error = "supervertex id " + std::to_string(s) + " out of range";
      return out;
    }
  const auto graph = supervertex_adjacency(faces, supervertex, count);
  const auto features = supervertex_features(normals, colors, supervertex, count);
  return mrf_grouping(features, graph, options);
}

}  // namespace sm::algo
