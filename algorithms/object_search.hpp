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
#include "algorithms/shape_verification.hpp"

namespace sm::algo {

inline constexpr std::uint32_t kNoPart = std::numeric_limits<std::uint32_t>::max();

// The scene as the search sees it: sample points with unit normals, each in one part (or none).
struct SearchScene {
  std::span<const Eigen::Vector3f> points, normals;
  std::span<const Eigen::Vector3f> colors;  // RGB 0 … 255 per point, or empty
  std::span<const std::uint32_t> part_of_point;
  std::uint32_t part_count = 0;
  // A finer partition (the supervertices): each point's piece, or empty. A part too large to
  // belong to a copy of the template (it joins an object to its support) is offered piece by
  // piece instead of being left out (SRC-48).
  std::span<const std::uint32_t> piece_of_point;
  std::uint32_t piece_count = 0;
};

// The template: the scene's sample points that make its shape, and the parts that are the
// template (never in any window, so never proposed). A template of regions has both; a template
// drawn from outside the parts (the truth instance an annotator refined, SRC-43) has points only,
// and the caller leaves those points out of every part.
struct SearchTemplate {
  std::vector<std::uint32_t> points;  // indices into SearchScene::points
  std::vector<std::uint32_t> parts;   // ascending
};
SearchTemplate template_of_parts(const SearchScene& scene, std::span<const std::uint32_t> parts);

struct ObjectSearchOptions {
  double shape_threshold = 0.7;      // τs on C
  double alignment_threshold = 0.4;  // τa on E, metres
  bool use_alignment_error = true;   // false: C alone (Table 2's first row)
  int iterations = 10;               // of grow-shrink
  // A template with more samples is thinned to this many (evenly over its points) before
  // matching, and every candidate at the same rate, so that a candidate's point count stays in
  // proportion to its area and the dummy cost still weighs a difference in size (SRC-9).
  std::size_t max_shape_points = 300;
  // A part whose extent exceeds this × the template's cannot belong to a match (walls, floors);
  // it is left out of every window (SRC-15), or offered piece by piece (SRC-48).
  double part_extent_limit = 1.25;
  bool search_pieces = true;  // SRC-48; without pieces in the scene it changes nothing
  bool pieces_everywhere = false;  // every part offered piece by piece (measured in SRC-48)
  // SRC-17: every window's match is a candidate and the best are taken first (false: the
  // paper's order, a match found takes its parts out of every later window).
  bool best_first = true;
  // SRC-46: score = C/τs + E/τa + overlap_weight (1 − overlap) + color_weight · colour distance.
  double overlap_weight = 2.0, color_weight = 5.0;
  // Verification after alignment (SRC-47), with the alignment error only: after the fit is
  // refined by ICP, this share of each shape must lie on the other (0: off) …
  double overlap_threshold = 0.6;
  // … and the near pairs' mean colour distance (0 … 1) must stay under this (1: off; ignored
  // without colours).
  double color_threshold = 0.15;
  VerificationOptions verification;
  MatchOptions match;
  ShapeContextBins bins;
  std::string validate() const;
};

struct FoundObject {
  std::vector<std::uint32_t> parts;   // ascending
  std::vector<std::uint32_t> pieces;  // ascending: pieces of parts too large to take whole (SRC-48)
  double cost = 0, error = 0;        // C and E (E also without use_alignment_error, for the report)
  double overlap = 0, color_distance = 0;  // of the verification (SRC-47), also for the report
  double score = 0;                        // the order shown in, lowest first (SRC-46)
  Eigen::AlignedBox3f bounds;        // of its sample points, scene coordinates
  std::size_t points = 0;            // sample points
};

struct SearchControl {
  std::function<void(std::size_t done, std::size_t total)> progress;  // windows examined
  const std::atomic<bool>* cancel = nullptr;
};

struct SearchOutcome {
  std::vector<FoundObject> objects;  // cheapest C first (SRC-46)
  std::size_t windows = 0, windows_examined = 0, evaluations = 0;
  bool cancelled = false;
};

// The template must hold at least three points and its parts must exist (checked by the caller;
// see ops/object_search).
SearchOutcome search_objects(const SearchScene& scene, const SearchTemplate& shape_template,
                             const ObjectSearchOptions& options, const SearchControl& control = {});

// Guided merge: grow-shrink from `seed` (kept throughout) over the parts near it. The result
// holds at least the seed; `matched` says whether it passes both thresholds.
struct GuidedOutcome {
  FoundObject object;
  bool matched = false;
  std::size_t evaluations = 0;
};
GuidedOutcome grow_from_seed(const SearchScene& scene, const SearchTemplate& shape_template, std::uint32_t seed,
                             const ObjectSearchOptions& options);

}  // namespace sm::algo
