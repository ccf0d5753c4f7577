#pragma once
// Search for repeated objects (paper §7.3): a window the size of the template slides over the
// scene with a stride of its own size; at each position the grow-shrink procedure of Algorithm 1
// adds and removes parts (the document's regions) until the union best matches the template.
// Parts used by a found object are out of later windows. Guided merge is grow-shrink from one
// part the user picks. Pure geometry over sampled points labelled with part indices; the
// document-level search is ops/object_search. spec/search.md SRC-12 … SRC-22.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <vector>

#include "algorithms/shape_match.hpp"

namespace sm::algo {

inline constexpr std::uint32_t kNoPart = std::numeric_limits<std::uint32_t>::max();

// The scene as the search sees it: sample points with unit normals, each in one part (or none).
struct SearchScene {
  std::span<const Eigen::Vector3f> points, normals;
  std::span<const std::uint32_t> part_of_point;
  std::uint32_t part_count = 0;
};

struct ObjectSearchOptions {
  double shape_threshold = 0.7;      // τs on C
  double alignment_threshold = 0.4;  // τa on E, metres
  bool use_alignment_error = true;   // false: C alone (Table 2's first row)
  int iterations = 10;               // of grow-shrink
  // Shapes with more samples are thinned to this many (evenly over their points) before
  // matching: bounds the assignment's cost for big templates and candidates (SRC-13).
  std::size_t max_shape_points = 300;
  // A part whose extent exceeds this × the template's cannot belong to a match (walls, floors);
  // it is left out of every window (SRC-15).
  double part_extent_limit = 1.25;
  MatchOptions match;
  ShapeContextBins bins;
  std::string validate() const;
};

struct FoundObject {
  std::vector<std::uint32_t> parts;  // ascending
  double cost = 0, error = 0;        // C and E (E also without use_alignment_error, for the report)
  Eigen::AlignedBox3f bounds;        // of its sample points, scene coordinates
  std::size_t points = 0;            // sample points
};

struct SearchControl {
  std::function<void(std::size_t done, std::size_t total)> progress;  // windows examined
  const std::atomic<bool>* cancel = nullptr;
};

struct SearchOutcome {
  std::vector<FoundObject> objects;  // in the order found
  std::size_t windows = 0, windows_examined = 0, evaluations = 0;
  bool cancelled = false;
};

// Every part of `template_parts` must exist and hold at least three points (checked by the
// caller; see ops/object_search).
SearchOutcome search_objects(const SearchScene& scene, std::span<const std::uint32_t> template_parts,
                             const ObjectSearchOptions& options, const SearchControl& control = {});

// Guided merge: grow-shrink from `seed` (kept throughout) over the parts near it. The result
// holds at least the seed; `matched` says whether it passes both thresholds.
struct GuidedOutcome {
  FoundObject object;
  bool matched = false;
  std::size_t evaluations = 0;
};
GuidedOutcome grow_from_seed(const SearchScene& scene, std::span<const std::uint32_t> template_parts,
                             std::uint32_t seed, const ObjectSearchOptions& options);

}  // namespace sm::algo
