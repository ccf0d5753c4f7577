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
  if (!(overlap_threshold >= 0 && overlap_threshold <= 1)) return "the overlap threshold must lie in [0, 1]";
  if (!(color_threshold >= 0 && color_threshold <= 1)) return "the colour threshold must lie in [0, 1]";
  if (verification.icp_iterations < 0 || verification.icp_iterations > 100) return "ICP iterations must be in 0 … 100";
  if (!(verification.radius_factor > 0) || !std::isfinite(verification.radius_factor))
    return "the verification radius factor must be positive";
  if (!(match.ransac.inlier_distance > 0)) return "the RANSAC inlier distance must be positive";
  return {};
}

namespace {

using PartSet = std::vector<std::uint32_t>;  // ascending

// A union of parts as matched: its thinned points described, and their colours (if any).
struct Shape {
  DescribedShape described;
  std::vector<Eigen::Vector3f> colors;
};

struct Evaluation {
  double cost = std::numeric_limits<double>::infinity();
  std::optional<ShapeAlignment> alignment;      // computed on demand
  std::optional<Verification> verification;     // computed on demand
  ShapeMatch match;
  Shape shape;
};

// Per part: its points and where they lie in the scene's principal frame.
struct PartInfo {
  std::vector<std::uint32_t> points;
  Eigen::AlignedBox3d frame_bounds;
  Eigen::Vector3d frame_centroid = Eigen::Vector3d::Zero();
};

class ShapeSearch {
 public:
  ShapeSearch(const SearchScene& scene, const SearchTemplate& shape_template, const ObjectSearchOptions& options)
      : scene_(scene), options_(options), parts_(scene.part_count) {
    for (std::uint32_t i = 0; i < scene.points.size(); ++i)
      if (scene.part_of_point[i] < scene.part_count) parts_[scene.part_of_point[i]].points.push_back(i);
    // The frame of the whole scene, template included (a template left out of the parts is
    // still part of the room).
    std::vector<Eigen::Vector3f> labelled;
    labelled.reserve(scene.points.size());
    for (const auto& part : parts_)
      for (const std::uint32_t p : part.points) labelled.push_back(scene.points[p]);
    const bool template_outside = shape_template.parts.empty();
    if (template_outside)
      for (const std::uint32_t p : shape_template.points) labelled.push_back(scene.points[p]);
    frame_ = principal_frame(labelled);
    for (auto& part : parts_) {
      for (const std::uint32_t p : part.points) {
        const Eigen::Vector3d q = frame_ * scene.points[p].cast<double>();
        part.frame_bounds.extend(q);
        part.frame_centroid += q;
      }
      if (!part.points.empty()) part.frame_centroid /= static_cast<double>(part.points.size());
    }
    is_template_.assign(scene.part_count, 0);
    for (const std::uint32_t t : shape_template.parts) is_template_[t] = 1;
    template_points_ = shape_template.points;
    std::sort(template_points_.begin(), template_points_.end());
    template_points_.erase(std::unique(template_points_.begin(), template_points_.end()), template_points_.end());
    for (const std::uint32_t p : template_points_) template_bounds_.extend(frame_ * scene.points[p].cast<double>());
    // Every shape is thinned at the template's rate (SRC-9).
    thinning_ = template_points_.empty()
                    ? 1.0
                    : std::min(1.0, double(options.max_shape_points) / double(template_points_.size()));
    shape_template_ = shape_of_points(template_points_);
    // A flat template (a picture, a board) still gets a window with some depth.
    window_size_ = template_bounds_.sizes().cwiseMax(0.05);
    if (options.search_pieces && scene.piece_of_point.size() == scene.points.size()) add_pieces();
    is_template_.resize(parts_.size(), 0);
    used_.assign(parts_.size(), 0);
  }

  // Units past the scene's parts are pieces of parts too large to take whole (SRC-48).
  std::uint32_t unit_count() const { return static_cast<std::uint32_t>(parts_.size()); }

  const Eigen::Vector3d& window_size() const { return window_size_; }
  const Eigen::Isometry3d& frame() const { return frame_; }
  std::size_t evaluations() const { return evaluations_; }

  // A part that may belong to a found object: not the template, not used, not too large.
  bool eligible(std::uint32_t part) const {
    const PartInfo& info = parts_[part];
    return !is_template_[part] && !used_[part] && !info.points.empty() && !too_large(info);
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

  // How many points a shape of `points` samples keeps after thinning: the template's rate,
  // and never more than a shape whose size alone rules it out needs (SRC-9).
  std::size_t thinned(std::size_t points) const {
    const auto kept = static_cast<std::size_t>(std::llround(thinning_ * double(points)));
    return std::clamp<std::size_t>(kept, std::min<std::size_t>(points, 3), 4 * options_.max_shape_points);
  }
  std::size_t shape_points(const PartSet& set) const {
    std::size_t n = 0;
    for (const std::uint32_t part : set) n += parts_[part].points.size();
    return thinned(n);
  }
  std::size_t template_shape_points() const { return shape_template_.described.points.size(); }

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
    if (!options_.use_alignment_error) return true;
    if (!(error_of(set) < options_.alignment_threshold)) return false;
    const Verification& v = verification_of(set);
    return v.overlap() >= options_.overlap_threshold && v.color_distance <= options_.color_threshold;
  }

  FoundObject found(const PartSet& set) {
    FoundObject object;
    for (const std::uint32_t unit : set)
      if (unit < scene_.part_count) object.parts.push_back(unit);
      else object.pieces.push_back(piece_of_unit_[unit - scene_.part_count]);
    std::sort(object.pieces.begin(), object.pieces.end());
    object.cost = cost_of(set);
    object.error = error_of(set);  // reported in either mode
    if (std::isfinite(object.error)) {
      const Verification& v = verification_of(set);
      object.overlap = v.overlap();
      object.color_distance = v.color_distance;
    }
    object.score = score_of(object);
    for (const std::uint32_t part : set)
      for (const std::uint32_t p : parts_[part].points) {
        object.bounds.extend(scene_.points[p]);
        ++object.points;
      }
    return object;
  }

  // The pieces of every part too large for a copy of the template, each a unit of its own.
  void add_pieces() {
    std::map<std::uint32_t, std::uint32_t> unit_of_piece;
    const std::uint32_t part_count = scene_.part_count;
    for (std::uint32_t part = 0; part < part_count; ++part) {
      if (is_template_[part] || parts_[part].points.empty() || !(options_.pieces_everywhere || too_large(parts_[part])))
        continue;
      unit_of_piece.clear();
      const std::vector<std::uint32_t> points = parts_[part].points;  // parts_ grows below
      for (const std::uint32_t p : points) {
        const std::uint32_t piece = scene_.piece_of_point[p];
        if (piece >= scene_.piece_count) continue;
        auto [it, fresh] = unit_of_piece.emplace(piece, static_cast<std::uint32_t>(parts_.size()));
        if (fresh) {
          parts_.emplace_back();
          piece_of_unit_.push_back(piece);
        }
        PartInfo& unit = parts_[it->second];
        unit.points.push_back(p);
        const Eigen::Vector3d q = frame_ * scene_.points[p].cast<double>();
        unit.frame_bounds.extend(q);
        unit.frame_centroid += q;
      }
    }
    for (std::size_t u = part_count; u < parts_.size(); ++u)
      parts_[u].frame_centroid /= static_cast<double>(parts_[u].points.size());
  }

  // SRC-46: the order proposals are shown in, lowest first.
  double score_of(const FoundObject& o) const {
    double score = o.cost / options_.shape_threshold;
    if (!options_.use_alignment_error) return score;
    score += o.error / options_.alignment_threshold;
    score += options_.overlap_weight * (1.0 - o.overlap);
    score += options_.color_weight * o.color_distance;
    return score;
  }

  bool too_large(const PartInfo& info) const {
    return info.frame_bounds.diagonal().norm() > options_.part_extent_limit * template_bounds_.diagonal().norm();
  }

  bool all_unused(const PartSet& set) const {
    return std::none_of(set.begin(), set.end(), [&](std::uint32_t u) { return used_[u] != 0; });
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

  // The shape of a union of parts, thinned evenly at the template's rate.
  Shape shape_of(const PartSet& set) const {
    std::vector<std::uint32_t> all;
    for (const std::uint32_t part : set) all.insert(all.end(), parts_[part].points.begin(), parts_[part].points.end());
    std::sort(all.begin(), all.end());
    return shape_of_points(all);
  }
  Shape shape_of_points(std::span<const std::uint32_t> all) const {
    std::vector<Eigen::Vector3f> points, normals;
    Shape shape;
    const std::size_t n = thinned(all.size());
    points.reserve(n);
    normals.reserve(n);
    const bool colored = scene_.colors.size() == scene_.points.size();
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t p = all[k * all.size() / n];
      points.push_back(scene_.points[p]);
      normals.push_back(scene_.normals[p]);
      if (colored) shape.colors.push_back(scene_.colors[p]);
    }
    shape.described = describe_shape(std::move(points), std::move(normals), options_.bins);
    return shape;
  }

  Evaluation evaluate(const PartSet& set) const {
    Evaluation e;
    if (set.empty()) return e;
    e.shape = shape_of(set);
    e.match = match_shapes(shape_template_.described, e.shape.described, options_.match);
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
    if (!e.alignment) e.alignment = align_shapes(shape_template_.described, e.shape.described, e.match, options_.match);
    return e.alignment->error;
  }
  // Only for a set whose E is finite (a fit exists).
  const Verification& verification_of(const PartSet& set) {
    Evaluation& e = evaluation(set);
    if (!e.verification) {
      error_of(set);
      e.verification = verify_alignment(shape_template_.described.points, e.shape.described.points,
                                        e.alignment->transform, shape_template_.colors, e.shape.colors,
                                        options_.verification);
    }
    return *e.verification;
  }

  // The candidate the sequential loop of Algorithm 1 would end on: the lowest C below `bound`
  // (ties: the first) among those whose E passes. Candidates are evaluated in parallel; ones
  // whose cost cannot fall below `bound` are not evaluated at all.
  std::optional<PartSet> best_of(const std::vector<PartSet>& candidates, double bound) {
    const std::size_t nt = shape_template_.described.points.size();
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
  std::vector<std::uint32_t> template_points_;  // ascending
  double thinning_ = 1;                          // the share of a shape's samples kept
  std::vector<char> is_template_, used_;
  std::vector<std::uint32_t> piece_of_unit_;  // for units past the parts
  Eigen::AlignedBox3d template_bounds_;
  Eigen::Vector3d window_size_ = Eigen::Vector3d::Ones();
  Shape shape_template_;
  std::map<PartSet, Evaluation> cache_;
  std::size_t evaluations_ = 0;
};

// The scene's extent in the principal frame.
Eigen::AlignedBox3d frame_extent(const ShapeSearch& search) {
  Eigen::AlignedBox3d box;
  for (std::uint32_t p = 0; p < search.unit_count(); ++p) box.extend(search.part(p).frame_bounds);
  return box;
}

// SRC-17: every window's match is a candidate; the best (lowest score) is taken first, and a
// candidate sharing a part with one taken is dropped — the non-maximum suppression of
// sliding-window detection, so that a poor match found early cannot take the parts of a better
// one found later.
void select_best_first(ShapeSearch& search, std::vector<PartSet>& candidates, std::vector<FoundObject>& objects) {
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  std::vector<FoundObject> found;
  std::vector<std::size_t> order(candidates.size());
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    found.push_back(search.found(candidates[k]));
    order[k] = k;
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return found[a].score < found[b].score; });
  for (const std::size_t k : order) {
    if (!search.all_unused(candidates[k])) continue;
    search.mark_used(candidates[k]);
    objects.push_back(std::move(found[k]));
  }
}

}  // namespace

SearchTemplate template_of_parts(const SearchScene& scene, std::span<const std::uint32_t> parts) {
  SearchTemplate t;
  t.parts.assign(parts.begin(), parts.end());
  std::sort(t.parts.begin(), t.parts.end());
  t.parts.erase(std::unique(t.parts.begin(), t.parts.end()), t.parts.end());
  for (std::uint32_t i = 0; i < scene.points.size(); ++i)
    if (std::binary_search(t.parts.begin(), t.parts.end(), scene.part_of_point[i])) t.points.push_back(i);
  return t;
}

SearchOutcome search_objects(const SearchScene& scene, const SearchTemplate& shape_template,
                             const ObjectSearchOptions& options, const SearchControl& control) {
  SearchOutcome outcome;
  ShapeSearch search(scene, shape_template, options);
  const Eigen::AlignedBox3d extent = frame_extent(search);
  if (extent.isEmpty()) return outcome;
  const Eigen::Vector3d size = search.window_size();
  Eigen::Array3i steps;
  for (int a = 0; a < 3; ++a) steps[a] = std::max(1, static_cast<int>(std::ceil(extent.sizes()[a] / size[a])));
  outcome.windows = static_cast<std::size_t>(steps.prod());
  const std::size_t template_points = search.template_shape_points();

  PartSet meeting, inside;
  std::vector<PartSet> candidates;  // with best_first: every window's match
  std::size_t done = 0;
  for (int z = 0; z < steps[2]; ++z)
    for (int y = 0; y < steps[1]; ++y)
      for (int x = 0; x < steps[0]; ++x, ++done) {
        if (control.cancel && control.cancel->load(std::memory_order_relaxed)) {
          outcome.cancelled = true;
          if (options.best_first) select_best_first(search, candidates, outcome.objects);
          outcome.evaluations = search.evaluations();
          return outcome;
        }
        if (control.progress) control.progress(done, outcome.windows);
        const Eigen::Vector3d lo = extent.min() + Eigen::Vector3d(x, y, z).cwiseProduct(size);
        search.parts_in(Eigen::AlignedBox3d(lo, lo + size), meeting, inside);
        // Not enough points in the whole window to get C under τs: no subset can match.
        std::size_t window_points = 0;
        for (const std::uint32_t p : meeting) window_points += search.part(p).points.size();
        window_points = search.thinned(window_points);
        if (meeting.empty() ||
            cost_lower_bound(template_points, window_points, options.match) >= options.shape_threshold)
          continue;
        ++outcome.windows_examined;
        const PartSet object = search.grow_shrink(inside, meeting, std::nullopt);
        if (search.passes(object)) {
          if (options.best_first) {
            candidates.push_back(object);
          } else {
            outcome.objects.push_back(search.found(object));
            search.mark_used(object);
          }
        }
      }
  if (control.progress) control.progress(outcome.windows, outcome.windows);
  if (options.best_first) select_best_first(search, candidates, outcome.objects);
  outcome.evaluations = search.evaluations();
  // Shown best first: an annotator reviews them in this order (SRC-46).
  std::stable_sort(outcome.objects.begin(), outcome.objects.end(),
                   [](const FoundObject& a, const FoundObject& b) { return a.score < b.score; });
  return outcome;
}

GuidedOutcome grow_from_seed(const SearchScene& scene, const SearchTemplate& shape_template, std::uint32_t seed,
                             const ObjectSearchOptions& options) {
  GuidedOutcome outcome;
  ShapeSearch search(scene, shape_template, options);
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
