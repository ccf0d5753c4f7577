#include "algorithms/object_search.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>

#include <tbb/parallel_for.h>

#include "algorithms/principal_frame.hpp"

namespace sm::algo {

std::string ObjectSearchOptions::validate() const {
  if (!(shape_threshold > 0)) return "the shape threshold τs must be positive";
  if (!(alignment_threshold > 0)) return "the alignment threshold τa must be positive";
  if (iterations < 1 || iterations > 1000) return "grow-shrink iterations must be in 1 … 1000";
  if (max_shape_points < 10) return "the point limit of a shape must be at least 10";
  if (!(part_extent_limit > 0)) return "the part extent limit must be positive";
  if (!(match.dummy_cost >= 0) || !std::isfinite(match.dummy_cost)) return "the dummy cost must be finite and ≥ 0";
  if (!(match.unmatched_distance > 0) || !std::isfinite(match.unmatched_distance)) return "Δ must be positive";
  if (match.ransac.iterations < 1) return "RANSAC needs at least one iteration";
  if (!(match.ransac.inlier_distance > 0)) return "the RANSAC inlier distance must be positive";
  return {};
}

namespace {

using PartSet = std::vector<std::uint32_t>;  // ascending

struct Evaluation {
  double cost = std::numeric_limits<double>::infinity();
  std::optional<double> error;  // computed on demand
  ShapeMatch match;
  DescribedShape shape;
};

// Per part: its points and where they lie in the scene's principal frame.
struct PartInfo {
  std::vector<std::uint32_t> points;
  Eigen::AlignedBox3d frame_bounds;
  Eigen::Vector3d frame_centroid = Eigen::Vector3d::Zero();
};

class ShapeSearch {
 public:
  ShapeSearch(const SearchScene& scene, std::span<const std::uint32_t> template_parts, const ObjectSearchOptions& options)
      : scene_(scene), options_(options), parts_(scene.part_count) {
    for (std::uint32_t i = 0; i < scene.points.size(); ++i)
      if (scene.part_of_point[i] < scene.part_count) parts_[scene.part_of_point[i]].points.push_back(i);
    std::vector<Eigen::Vector3f> labelled;
    labelled.reserve(scene.points.size());
    for (const auto& part : parts_)
      for (const std::uint32_t p : part.points) labelled.push_back(scene.points[p]);
    frame_ = principal_frame(labelled);
    for (auto& part : parts_) {
      for (const std::uint32_t p : part.points) {
        const Eigen::Vector3d q = frame_ * scene.points[p].cast<double>();
        part.frame_bounds.extend(q);
        part.frame_centroid += q;
      }
      if (!part.points.empty()) part.frame_centroid /= static_cast<double>(part.points.size());
    }
    template_parts_.assign(template_parts.begin(), template_parts.end());
    std::sort(template_parts_.begin(), template_parts_.end());
    template_parts_.erase(std::unique(template_parts_.begin(), template_parts_.end()), template_parts_.end());
    is_template_.assign(scene.part_count, 0);
    for (const std::uint32_t t : template_parts_) {
      is_template_[t] = 1;
      template_bounds_.extend(parts_[t].frame_bounds);
    }
    shape_template_ = shape_of(template_parts_);
    // A flat template (a picture, a board) still gets a window with some depth.
    window_size_ = template_bounds_.sizes().cwiseMax(0.05);
    used_.assign(scene.part_count, 0);
  }

  const Eigen::Vector3d& window_size() const { return window_size_; }
  const Eigen::Isometry3d& frame() const { return frame_; }
  std::size_t evaluations() const { return evaluations_; }

  // A part that may belong to a found object: not the template, not used, not too large.
  bool eligible(std::uint32_t part) const {
    const PartInfo& info = parts_[part];
    return !is_template_[part] && !used_[part] && !info.points.empty() &&
           info.frame_bounds.diagonal().norm() <= options_.part_extent_limit * template_bounds_.diagonal().norm();
  }

  // The eligible parts with a point inside `window`, and those with at least half inside.
  void parts_in(const Eigen::AlignedBox3d& window, PartSet& meeting, PartSet& inside) const {
    meeting.clear();
    inside.clear();
    for (std::uint32_t part = 0; part < parts_.size(); ++part) {
      if (!eligible(part) || !parts_[part].frame_bounds.intersects(window)) continue;
      std::size_t in = 0;
      for (const std::uint32_t p : parts_[part].points)
        if (window.contains(frame_ * scene_.points[p].cast<double>())) ++in;
      if (in == 0) continue;
      meeting.push_back(part);
      if (2 * in >= parts_[part].points.size()) inside.push_back(part);
    }
  }

  std::size_t shape_points(const PartSet& set) const {
    std::size_t n = 0;
    for (const std::uint32_t part : set) n += parts_[part].points.size();
    return std::min(n, options_.max_shape_points);
  }

  // Algorithm 1 from `start` over `window_parts`; `keep` (if any) is never removed.
  PartSet grow_shrink(PartSet start, const PartSet& window_parts, std::optional<std::uint32_t> keep) {
    PartSet best = std::move(start);
    double best_cost = cost_of(best);
    for (int iteration = 0; iteration < options_.iterations; ++iteration) {
      bool changed = false;
      // Grow: the best M ∪ {r} over r in the window, if it beats A and aligns.
      {
        const PartSet m = best;
        std::vector<PartSet> candidates;
        for (const std::uint32_t r : window_parts)
          if (!std::binary_search(m.begin(), m.end(), r)) candidates.push_back(with(m, r));
        if (auto chosen = best_of(candidates, best_cost)) {
          best = std::move(*chosen);
          best_cost = cost_of(best);
          changed = true;
        }
      }
      // Shrink: the best M \ {r}.
      {
        const PartSet m = best;
        std::vector<PartSet> candidates;
        if (m.size() > 1)
          for (const std::uint32_t r : m)
            if (!keep || r != *keep) candidates.push_back(without(m, r));
        if (auto chosen = best_of(candidates, best_cost)) {
          best = std::move(*chosen);
          best_cost = cost_of(best);
          changed = true;
        }
      }
      if (!changed) break;
    }
    return best;
  }

  bool passes(const PartSet& set) {
    if (set.empty() || !(cost_of(set) < options_.shape_threshold)) return false;
    return !options_.use_alignment_error || error_of(set) < options_.alignment_threshold;
  }

  FoundObject found(const PartSet& set) {
    FoundObject object;
    object.parts = set;
    object.cost = cost_of(set);
    object.error = error_of(set);  // reported in either mode
    for (const std::uint32_t part : set)
      for (const std::uint32_t p : parts_[part].points) {
        object.bounds.extend(scene_.points[p]);
        ++object.points;
      }
    return object;
  }

  void mark_used(const PartSet& set) {
    for (const std::uint32_t part : set) used_[part] = 1;
  }

  const PartInfo& part(std::uint32_t p) const { return parts_[p]; }
  const Eigen::AlignedBox3d& template_bounds() const { return template_bounds_; }

 private:
  static PartSet with(const PartSet& m, std::uint32_t r) {
    PartSet s = m;
    s.insert(std::upper_bound(s.begin(), s.end(), r), r);
    return s;
  }
  static PartSet without(const PartSet& m, std::uint32_t r) {
    PartSet s;
    s.reserve(m.size());
    for (const std::uint32_t x : m)
      if (x != r) s.push_back(x);
    return s;
  }

  // The shape of a union of parts, thinned evenly to the point limit.
  DescribedShape shape_of(const PartSet& set) const {
    std::vector<std::uint32_t> all;
    for (const std::uint32_t part : set) all.insert(all.end(), parts_[part].points.begin(), parts_[part].points.end());
    std::sort(all.begin(), all.end());
    std::vector<Eigen::Vector3f> points, normals;
    const std::size_t n = std::min(all.size(), options_.max_shape_points);
    points.reserve(n);
    normals.reserve(n);
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t p = all[k * all.size() / n];
      points.push_back(scene_.points[p]);
      normals.push_back(scene_.normals[p]);
    }
    return describe_shape(std::move(points), std::move(normals), options_.bins);
  }

  Evaluation evaluate(const PartSet& set) const {
    Evaluation e;
    if (set.empty()) return e;
    e.shape = shape_of(set);
    e.match = match_shapes(shape_template_, e.shape, options_.match);
    e.cost = e.match.cost;
    return e;
  }

  Evaluation& evaluation(const PartSet& set) {
    auto it = cache_.find(set);
    if (it == cache_.end()) {
      ++evaluations_;
      it = cache_.emplace(set, evaluate(set)).first;
    }
    return it->second;
  }
  double cost_of(const PartSet& set) { return set.empty() ? std::numeric_limits<double>::infinity() : evaluation(set).cost; }
  double error_of(const PartSet& set) {
    if (set.empty()) return std::numeric_limits<double>::infinity();
    Evaluation& e = evaluation(set);
    if (!e.error) e.error = alignment_error(shape_template_, e.shape, e.match, options_.match);
    return *e.error;
  }

  // The candidate the sequential loop of Algorithm 1 would end on: the lowest C below `bound`
  // (ties: the first) among those whose E passes. Candidates are evaluated in parallel; ones
  // whose cost cannot fall below `bound` are not evaluated at all.
  std::optional<PartSet> best_of(const std::vector<PartSet>& candidates, double bound) {
    const std::size_t nt = shape_template_.points.size();
    std::vector<std::size_t> todo;
    for (std::size_t k = 0; k < candidates.size(); ++k)
      if (!cache_.contains(candidates[k]) &&
          cost_lower_bound(nt, shape_points(candidates[k]), options_.match) < bound)
        todo.push_back(k);
    std::vector<Evaluation> fresh(todo.size());
    tbb::parallel_for(std::size_t{0}, todo.size(), [&](std::size_t t) { fresh[t] = evaluate(candidates[todo[t]]); });
    for (std::size_t t = 0; t < todo.size(); ++t) cache_.emplace(candidates[todo[t]], std::move(fresh[t]));
    evaluations_ += todo.size();

    std::vector<std::pair<double, std::size_t>> order;
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      const auto it = cache_.find(candidates[k]);
      if (it != cache_.end() && it->second.cost < bound) order.emplace_back(it->second.cost, k);
    }
    std::sort(order.begin(), order.end());
    for (const auto& [cost, k] : order) {
      if (!options_.use_alignment_error || error_of(candidates[k]) < options_.alignment_threshold) return candidates[k];
    }
    return std::nullopt;
  }

  const SearchScene& scene_;
  const ObjectSearchOptions& options_;
  std::vector<PartInfo> parts_;
  Eigen::Isometry3d frame_ = Eigen::Isometry3d::Identity();
  PartSet template_parts_;
  std::vector<char> is_template_, used_;
  Eigen::AlignedBox3d template_bounds_;
  Eigen::Vector3d window_size_ = Eigen::Vector3d::Ones();
  DescribedShape shape_template_;
  std::map<PartSet, Evaluation> cache_;
  std::size_t evaluations_ = 0;
};

// The scene's extent in the principal frame.
Eigen::AlignedBox3d frame_extent(const ShapeSearch& search, std::uint32_t part_count) {
  Eigen::AlignedBox3d box;
  for (std::uint32_t p = 0; p < part_count; ++p) box.extend(search.part(p).frame_bounds);
  return box;
}

}  // namespace

SearchOutcome search_objects(const SearchScene& scene, std::span<const std::uint32_t> template_parts,
                             const ObjectSearchOptions& options, const SearchControl& control) {
  SearchOutcome outcome;
  ShapeSearch search(scene, template_parts, options);
  const Eigen::AlignedBox3d extent = frame_extent(search, scene.part_count);
  if (extent.isEmpty()) return outcome;
  const Eigen::Vector3d size = search.window_size();
  Eigen::Array3i steps;
  for (int a = 0; a < 3; ++a) steps[a] = std::max(1, static_cast<int>(std::ceil(extent.sizes()[a] / size[a])));
  outcome.windows = static_cast<std::size_t>(steps.prod());
  const std::size_t template_points = std::min(options.max_shape_points, [&] {
    std::size_t n = 0;
    for (const std::uint32_t t : template_parts) n += search.part(t).points.size();
    return n;
  }());

  PartSet meeting, inside;
  std::size_t done = 0;
  for (int z = 0; z < steps[2]; ++z)
    for (int y = 0; y < steps[1]; ++y)
      for (int x = 0; x < steps[0]; ++x, ++done) {
        if (control.cancel && control.cancel->load(std::memory_order_relaxed)) {
          outcome.cancelled = true;
          outcome.evaluations = search.evaluations();
          return outcome;
        }
        if (control.progress) control.progress(done, outcome.windows);
        const Eigen::Vector3d lo = extent.min() + Eigen::Vector3d(x, y, z).cwiseProduct(size);
        search.parts_in(Eigen::AlignedBox3d(lo, lo + size), meeting, inside);
        // Not enough points in the whole window to get C under τs: no subset can match.
        std::size_t window_points = 0;
        for (const std::uint32_t p : meeting) window_points += search.part(p).points.size();
        window_points = std::min(window_points, options.max_shape_points);
        if (meeting.empty() ||
            cost_lower_bound(template_points, window_points, options.match) >= options.shape_threshold)
          continue;
        ++outcome.windows_examined;
        const PartSet object = search.grow_shrink(inside, meeting, std::nullopt);
        if (search.passes(object)) {
          outcome.objects.push_back(search.found(object));
          search.mark_used(object);
        }
      }
  if (control.progress) control.progress(outcome.windows, outcome.windows);
  outcome.evaluations = search.evaluations();
  return outcome;
}

GuidedOutcome grow_from_seed(const SearchScene& scene, std::span<const std::uint32_t> template_parts,
                             std::uint32_t seed, const ObjectSearchOptions& options) {
  GuidedOutcome outcome;
  ShapeSearch search(scene, template_parts, options);
  // A window twice the template's size centred on the seed holds any object the seed is part of.
  const Eigen::Vector3d centre = search.part(seed).frame_centroid;
  const Eigen::AlignedBox3d window(centre - search.window_size(), centre + search.window_size());
  PartSet meeting, inside;
  search.parts_in(window, meeting, inside);
  if (!std::binary_search(meeting.begin(), meeting.end(), seed)) {
    meeting.insert(std::upper_bound(meeting.begin(), meeting.end(), seed), seed);
  }
  const PartSet object = search.grow_shrink({seed}, meeting, seed);
  outcome.matched = search.passes(object);
  outcome.object = search.found(object);
  outcome.evaluations = search.evaluations();
  return outcome;
}

}  // namespace sm::algo
