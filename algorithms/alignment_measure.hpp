#pragma once
// The no-truth measure of contour alignment on a photo (spec/frames2d.md FR2D-61 … FR2D-63):
// what an aligned label image changed against the projection it came from, read on the same
// photo's edge map — how much of the interior (pixels far from every projected boundary) kept
// its object, which objects lost a large part of their projected area, how many chords (aligned
// outline over no image edge) it drew, and how far occlusion contours and all boundaries lie
// from the photo's edges before and after. Needs no 2D ground truth.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "algorithms/photo_edges.hpp"

namespace sm::algo {

// Lengths in pixels of a 1296-wide photo (a ScanNet colour frame), scaled with the larger image
// side; areas with its square. At 1296 × 968 they are the numbers of issue 22.
struct AlignmentMeasureOptions {
  double interior_radius = 24;     // a pixel farther than this from every projected boundary is interior
  double min_object_pixels = 500;  // objects this large (projected, inside the photo) are checked for loss
  double kept_fraction = 0.8;      // an object keeping less of its projected area is lost
  double chord_length = 12;        // a run of unsupported aligned boundary longer than this is a chord
  double support = 1.5;            // px (not scaled): a boundary pixel this near an edge pixel lies on it
  double distance_cap = 20;        // the mean edge distance is of min(d, cap)
  std::string validate() const;    // empty when valid
};

struct AlignmentFigures {
  std::size_t interior_pixels = 0;
  double interior_kept = 1;          // fraction of interior pixels whose label did not change
  std::size_t objects = 0;           // objects of at least min_object_pixels
  std::size_t objects_lost = 0;      // of those, keeping less than kept_fraction of their area
  double least_kept = 1;             // the smallest kept fraction among them
  std::size_t chords = 0;
  std::size_t occlusion_pixels_before = 0, occlusion_pixels_after = 0;
  double occlusion_before = 0, occlusion_after = 0;  // mean min(d, cap), px
  std::size_t boundary_pixels_before = 0, boundary_pixels_after = 0;
  double boundary_before = 0, boundary_after = 0;
  // The occlusion distance's relative fall, (before − after) / before (0 when before is 0).
  double occlusion_gain() const { return occlusion_before > 0 ? (occlusion_before - occlusion_after) / occlusion_before : 0.0; }
};

// `projected`, `depth` (rendered camera z, 0 where nothing is seen) and `aligned`: width × height
// of the edge map. The aligned image's occlusion pixels are its boundary pixels whose nearest
// projected boundary pixel, within interior_radius, is an occlusion pixel of the projection on
// the same object: the contour alignment moved there.
AlignmentFigures measure_alignment(std::span<const std::int32_t> projected, std::span<const float> depth,
                                   std::span<const std::int32_t> aligned, const EdgeMap& edges,
                                   const AlignmentMeasureOptions& options = {});

}  // namespace sm::algo
