#pragma once
// How a segmentation fails a ground truth, in the two ways an annotator pays for
// (spec/segmentation.md SEG-36): segments that join objects (the annotator must split them) and
// vertices a supervertex puts on the wrong side of an object boundary (no refinement can move
// them: supervertices are never recomputed). Truth labels < 0 are void (SEG-31) and count nowhere.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace sm::algo {

struct MergedObjectsOptions {
  std::size_t min_object_vertices = 300;  // an object this small is not counted (clutter, fragments)
  double min_share = 0.2;                 // of an object's vertices inside the segment
};

// A segment holding at least two counted objects, each with ≥ min_share of its vertices in it.
struct MergedSegment {
  std::uint32_t segment = 0;
  std::vector<std::int32_t> objects;  // ascending
  std::vector<std::size_t> inside, size;  // per object: its elements in the segment, and in all
  std::size_t void_vertices = 0;      // truth-void vertices of the segment
};

// truth: object per element (< 0 void); segment: segment per element. Ascending by segment.
std::vector<MergedSegment> merged_object_segments(std::span<const std::int32_t> truth, std::span<const std::uint32_t> segment,
                                                  const MergedObjectsOptions& options = {});

// The share of the counted (non-void) elements that lie outside their segment's majority object
// (ties to the smaller object id), the majority taken over counted elements only. 0 with none.
double outside_majority_share(std::span<const std::int32_t> truth, std::span<const std::uint32_t> segment);

// The figures of SEG-36 and both OCEs (SEG-30, tolerance 0) of one segmentation: supervertex of
// each element, region of each supervertex.
struct SegmentationFigures {
  double supervertex_oce = 0, region_oce = 0;
  std::vector<MergedSegment> merged_regions;  // regions holding two or more objects
  double crossing_share = 0;                  // of the supervertices (outside_majority_share)
};
SegmentationFigures segmentation_figures(std::span<const std::int32_t> truth, std::span<const std::uint32_t> supervertex,
                                         std::span<const std::uint32_t> region_of_supervertex,
                                         const MergedObjectsOptions& options = {});

}  // namespace sm::algo
