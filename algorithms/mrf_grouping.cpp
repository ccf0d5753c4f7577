#include "algorithms/mrf_grouping.hpp"

#include <Eigen/Dense>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <queue>
#include <tuple>

namespace sm::algo {

namespace {

constexpr std::uint32_t kNone = ~std::uint32_t{0};
constexpr double kSeparate = 1e9;  // ψ for equal labels of the two stroke ends (paper §6)

// Sufficient statistics of a class: count, sums and sums of outer products of both features.
struct Stats {
  double n = 0;
  Eigen::Vector3d sc = Eigen::Vector3d::Zero(), sn = Eigen::Vector3d::Zero();
  Eigen::Matrix3d qc = Eigen::Matrix3d::Zero(), qn = Eigen::Matrix3d::Zero();

  static Stats of(const Eigen::Vector3d& c, const Eigen::Vector3d& nn) {
    Stats s;
    s.n = 1;
    s.sc = c;
    s.sn = nn;
    s.qc = c * c.transpose();
    s.qn = nn * nn.transpose();
    return s;
  }
  Stats& operator+=(const Stats& o) {
    n += o.n;
    sc += o.sc;
    sn += o.sn;
    qc += o.qc;
    qn += o.qn;
    return *this;
  }
  Stats& operator-=(const Stats& o) {
    n -= o.n;
    sc -= o.sc;
    sn -= o.sn;
    qc -= o.qc;
    qn -= o.qn;
    return *this;
  }
};

// Σ_{i∈class} −log G(xᵢ; μ, Σ) for one 3-D feature with Σ = (M + κσ²I)/(n + κ) (SEG-18):
// (n/2)(3 log 2π + log det Σ) + ½ tr(Σ⁻¹ M).
double block_cost(double n, const Eigen::Vector3d& s, const Eigen::Matrix3d& q, double kappa_var, double kappa) {
  if (n <= 0) return 0.0;
  const Eigen::Matrix3d m = q - s * s.transpose() / n;
  const Eigen::Matrix3d sigma = (m + kappa_var * Eigen::Matrix3d::Identity()) / (n + kappa);
  const Eigen::LLT<Eigen::Matrix3d> llt(sigma);
  const Eigen::Matrix3d l = llt.matrixL();
  const double log_det = 2.0 * (std::log(l(0, 0)) + std::log(l(1, 1)) + std::log(l(2, 2)));
  const double trace = (llt.solve(m)).trace();
  return 0.5 * n * (3.0 * std::log(2.0 * std::numbers::pi) + log_det) + 0.5 * trace;
}

struct Model {
  double kc, kn, kappa;  // κσc², κσn², κ
  double cost(const Stats& s) const {
    return block_cost(s.n, s.sc, s.qc, kc, kappa) + block_cost(s.n, s.sn, s.qn, kn, kappa);
  }
};

struct Edge {
  std::uint32_t to;
  double w;
};

// The optimiser over nodes 0 … n−1 (SEG-20).
class Solver {
 public:
  Solver(const Model& model, std::vector<Stats> node, std::vector<std::vector<Edge>> adj, double gamma,
         std::optional<std::array<std::uint32_t, 2>> apart)
      : model_(model), node_(std::move(node)), adj_(std::move(adj)), gamma_(gamma), apart_(apart) {
    const std::size_t n = node_.size();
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
  }

  const std::vector<std::uint32_t>& labels() const { return label_; }

 private:
  bool forbidden(std::uint32_t a, std::uint32_t b) const {  // classes a, b hold the two stroke ends
    if (!apart_) return false;
    const std::uint32_t la = label_[(*apart_)[0]], lb = label_[(*apart_)[1]];
    return (a == la && b == lb) || (a == lb && b == la);
  }

  // Greedy merging of adjacent classes, best energy decrease first; class adjacency rebuilt from
  // the node graph so that it also serves after ICM moves.
  std::size_t greedy() {
    const std::size_t n = node_.size();
    std::vector<std::vector<Edge>> cadj(n);
    for (std::size_t i = 0; i < n; ++i)
      for (const Edge& e : adj_[i]) {
        const std::uint32_t a = label_[i], b = label_[e.to];
        if (a != b) cadj[a].push_back({b, e.w});
      }
    for (auto& list : cadj) compact(list);
    std::vector<std::uint32_t> version(n, 0);
    using Entry = std::tuple<double, std::uint32_t, std::uint32_t, std::uint32_t, std::uint32_t>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
    auto push = [&](std::uint32_t a, std::uint32_t b, double w) {
      if (a > b) std::swap(a, b);
      if (forbidden(a, b)) return;
      Stats s = stats_[a];
      s += stats_[b];
      const double delta = model_.cost(s) - cost_[a] - cost_[b] - 2.0 * gamma_ * w;
      if (delta < 0) heap.emplace(delta, a, b, version[a], version[b]);
    };
    for (std::uint32_t a = 0; a < n; ++a)
      for (const Edge& e : cadj[a])
        if (a < e.to) push(a, e.to, e.w);
    std::vector<std::uint32_t> parent(n);
    for (std::uint32_t i = 0; i < n; ++i) parent[i] = i;
    std::size_t merges = 0;
    while (!heap.empty()) {
      const auto [delta, a, b, va, vb] = heap.top();
      heap.pop();
      if (version[a] != va || version[b] != vb || members_[a] == 0 || members_[b] == 0) continue;
      // b into a.
      stats_[a] += stats_[b];
      cost_[a] = model_.cost(stats_[a]);
      members_[a] += members_[b];
      members_[b] = 0;
      stats_[b] = Stats{};
      cost_[b] = 0;
      parent[b] = a;
      ++version[a];
      ++version[b];
      ++merges;
      std::vector<Edge> merged;
      merged.reserve(cadj[a].size() + cadj[b].size());
      for (const Edge& e : cadj[a])
        if (e.to != b) merged.push_back(e);
      for (const Edge& e : cadj[b])
        if (e.to != a) merged.push_back(e);
      compact(merged);
      std::vector<Edge>().swap(cadj[b]);
      cadj[a] = std::move(merged);
      for (const Edge& e : cadj[a]) {
        auto& list = cadj[e.to];
        std::erase_if(list, [&](const Edge& x) { return x.to == a || x.to == b; });
        list.insert(std::lower_bound(list.begin(), list.end(), a, [](const Edge& x, std::uint32_t v) { return x.to < v; }),
                    {a, e.w});
        push(a, e.to, e.w);
      }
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
          if (delta < best || (delta == best && target != kNone && s.to < target)) {
            best = delta;
            target = s.to;
          }
        }
        if (members_[from] > 1 && !free_ids.empty()) {
          const double delta = base + model_.cost(node_[i]) + 2.0 * gamma_ * w_from;
          if (delta < best) {
            best = delta;
            target = free_ids.back();
          }
        }
        if (target == kNone) continue;
        if (members_[target] == 0) free_ids.pop_back();
        stats_[from] = rest;
        cost_[from] = rest_cost;
        if (--members_[from] == 0) {
          stats_[from] = Stats{};
          free_ids.push_back(from);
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

  static void compact(std::vector<Edge>& list) {
    std::sort(list.begin(), list.end(), [](const Edge& x, const Edge& y) { return x.to < y.to; });
    std::size_t w = 0;
    for (std::size_t r = 0; r < list.size(); ++r) {
      if (w > 0 && list[w - 1].to == list[r].to)
        list[w - 1].w += list[r].w;
      else
        list[w++] = list[r];
    }
    list.resize(w);
  }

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

}  // namespace

std::string MrfGroupingOptions::validate() const {
  if (!(gamma >= 0.0) || !std::isfinite(gamma)) return "gamma must be finite and >= 0";
  if (!(color_sigma > 0.0) || !std::isfinite(color_sigma)) return "color_sigma must be finite and > 0";
  if (!(normal_sigma > 0.0) || !std::isfinite(normal_sigma)) return "normal_sigma must be finite and > 0";
  if (!(prior_strength > 0.0) || !std::isfinite(prior_strength)) return "prior_strength must be finite and > 0";
  if (max_rounds < 1) return "max_rounds must be at least 1";
  if (icm_sweeps < 0) return "icm_sweeps must be >= 0";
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
  std::vector<std::uint64_t> pairs;
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    const std::uint32_t s0 = supervertex[faces(f, 0)], s1 = supervertex[faces(f, 1)], s2 = supervertex[faces(f, 2)];
    if (s0 == s1 && s1 == s2) continue;
    for (const auto& [a, b] : {std::pair{s0, s1}, std::pair{s1, s2}, std::pair{s2, s0}})
      if (a != b) pairs.push_back(std::uint64_t{std::min(a, b)} << 32 | std::max(a, b));
  }
  tbb::parallel_sort(pairs.begin(), pairs.end());
  // Unique pairs with counts, both directions.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> unique;
  for (std::size_t i = 0; i < pairs.size();) {
    std::size_t j = i;
    while (j < pairs.size() && pairs[j] == pairs[i]) ++j;
    unique.emplace_back(pairs[i], static_cast<std::uint32_t>(j - i));
    i = j;
  }
  SupervertexGraph g;
  g.offsets.assign(std::size_t{count} + 1, 0);
  for (const auto& [key, c] : unique) {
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
  for (const auto& [key, c] : unique) {
    const auto a = static_cast<std::uint32_t>(key >> 32), b = static_cast<std::uint32_t>(key & 0xffffffffu);
    g.neighbour[cursor[b]] = a;  // a < b: a is a lower neighbour of b
    g.boundary[cursor[b]++] = c;
  }
  for (const auto& [key, c] : unique) {
    const auto a = static_cast<std::uint32_t>(key >> 32), b = static_cast<std::uint32_t>(key & 0xffffffffu);
    g.neighbour[cursor[a]] = b;
    g.boundary[cursor[a]++] = c;
  }
  return g;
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

MrfGroupingResult mrf_grouping(const SupervertexFeatures& features, const SupervertexGraph& graph,
                               const MrfGroupingOptions& options) {
  MrfGroupingResult out;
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
  std::vector<std::vector<Edge>> adj(n);
  std::vector<Stats> node(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t s = sv_of[k];
    node[k] = Stats::of(features.color.row(s).transpose(), features.normal.row(s).transpose());
    for (std::uint32_t e = graph.offsets[s]; e < graph.offsets[s + 1]; ++e) {
      const std::uint32_t t = node_of[graph.neighbour[e]];
      if (t == kNone) continue;
      const double w = options.boundary_weighted ? graph.boundary[e] / mean_boundary : 1.0;
      adj[k].push_back({t, w});
    }
  }
  const double kappa = options.prior_strength;
  const Model model{kappa * options.color_sigma * options.color_sigma,
                    kappa * options.normal_sigma * options.normal_sigma, kappa};
  Solver solver(model, node, adj, options.gamma, apart);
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
