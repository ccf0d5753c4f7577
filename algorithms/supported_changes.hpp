#pragma once
// Alignment that does no harm (spec/frames2d.md FR2D-21 … FR2D-24): the contour DP moves every
// outline point onto *some* edge within δ, and on a real photo the nearest edges are often
// texture (floor tiles, book spines, curtain folds); filled back, such outlines cut wedges out of
// neighbours and close with chords over no edge. This step keeps a change of the aligned labels
// only where the edges support it and reverts the rest to the projection, run by run of the
// outline: each connected piece of changed pixels (one projected object turned into one other)
// is kept when
//   - it stays within `reach` of the projected boundary it moved (alignment corrects
//     misregistration, a few pixels; it does not relabel the inside of objects),
//   - the new boundary it draws lies on edges: at least `min_support` of its pixels within
//     `support` px of an edge pixel, and more of them than of the projected boundary it replaces,
//   - it touches no chord (find_chords: a run of new boundary over no edge),
// and then no object may keep less than `min_kept` of its projected area: the changes that took
// its pixels are reverted. Reverting only gives pixels back to their projected object, so the
// rounds end (at most `rounds`).

#include <cstdint>
#include <span>
#include <vector>

#include "algorithms/photo_edges.hpp"

namespace sm::algo {

struct SupportedChangeOptions {
  double reach_fraction = 0.009;    // of the larger image side: 5.8 px at 640, 11.7 px at 1296
  double support = 1.5;             // px
  double min_support = 0.5;         // fraction of the new boundary on edges (and more than of the projected one)
  double chord_fraction = 0.009;    // a chord is an unsupported run longer than this × the larger side
  double min_kept = 0.8;            // of an object's projected area
  int rounds = 8;
};

struct SupportedChangeReport {
  std::size_t pieces = 0, kept = 0;                         // changed pieces, and those kept
  std::size_t too_far = 0, unsupported = 0, chords = 0;     // reverted, by the first rule they failed
  std::size_t objects_restored = 0;                         // objects whose losses were reverted
};

// `aligned` (in/out) is changed back to `projected` where a change is not supported; pixels
// outside edges.valid (the photo's dark border) always go back.
SupportedChangeReport keep_supported_changes(std::span<const std::int32_t> projected, std::span<std::int32_t> aligned,
                                             const EdgeMap& edges, const SupportedChangeOptions& options);

}  // namespace sm::algo
