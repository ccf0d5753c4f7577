#pragma once
// The 2D segmentation command (paper §8, spec/frames2d.md): the document's regions projected
// into its frames (depth-tested, optionally checked against the sensor depth and filtered), and
// optionally aligned to the colour images' edges; recorded as one change of SetMask ops.

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "algorithms/contour_alignment.hpp"
#include "algorithms/image.hpp"
#include "algorithms/project_labels.hpp"
#include "algorithms/projection_filters.hpp"
#include "algorithms/rasterize.hpp"
#include "ops/change_builder.hpp"

namespace sm::ops {

// A frame's images as read from its files (format/ reads them; ops never sees a file).
struct FrameImages {
  algo::RgbImage color;                 // width 0: not read
  int depth_width = 0, depth_height = 0;
  std::vector<std::uint16_t> depth_mm;  // empty: not read; 0 = no reading
};
// Reads frame `position`'s colour and/or depth image. May be called from several threads.
using FrameImageSource = std::function<Result<FrameImages>(std::size_t position, bool color, bool depth)>;
// Hears (frames done, frames in all), from any thread but one call at a time.
using FrameProgress = std::function<void(std::size_t done, std::size_t total)>;

struct ProjectRequest {
  std::vector<std::size_t> frames;  // positions in capture order; empty: every frame
  bool depth_test = false;          // drop pixels the sensor depth disagrees with (FR2D-3)
  algo::DepthAgreementOptions depth;
  bool agreement_filter = false;    // the 5 × 5 agreement filter (FR2D-4)
  bool align = false;               // contour alignment (FR2D-10 …)
  algo::ContourAlignmentOptions alignment;

  std::string validate() const;
  std::string describe() const;  // what the change's title and metadata record
};

// The document's geometry and regions, prepared once for many frames.
class FrameProjector {
 public:
  // Needs a segmented document with frames.
  static Result<FrameProjector> create(const model::Document& doc);

  const std::vector<model::RegionId>& regions() const { return regions_; }  // label i ↔ regions()[i]
  // The positions a request names, checked against the document.
  Result<std::vector<std::size_t>> frames_of(const ProjectRequest& request) const;
  // The projected labels of frame `position` (region indices, −1 void) after the depth test
  // and the filter the request asks for; `images` holds the depth when the test needs it.
  Result<algo::ProjectedLabels> project(std::size_t position, const ProjectRequest& request, const FrameImages& images) const;
  // Reads the images a request needs for frame `position` and checks their sizes.
  Result<FrameImages> images_for(std::size_t position, const ProjectRequest& request, const FrameImageSource& source,
                                 bool need_color) const;
  // Label image (region indices) → mask of region ids.
  Result<model::Mask> to_mask(int width, int height, std::span<const std::int32_t> labels) const;

 private:
  const model::Document* doc_ = nullptr;
  std::vector<std::int32_t> label_of_vertex_;
  std::vector<model::RegionId> regions_;
  std::shared_ptr<const algo::FaceChunks> chunks_;
};

struct ProjectReport {
  std::size_t frames = 0, objects = 0, contours = 0;
  double seconds = 0;
  bool cancelled = false;  // `cancel` was raised: frames not yet started were skipped, nothing was added
};

// Projects (and aligns) the requested frames, both cores at work, and adds one SetMask per frame.
// Raising `cancel` (from any thread) stops it after the frames under way: the report says
// cancelled and the builder is left as it was.
Result<ProjectReport> project_masks(ChangeBuilder& b, const ProjectRequest& request, const FrameImageSource& images,
                                    const FrameProgress& progress = {}, const std::atomic<bool>* cancel = nullptr);

}  // namespace sm::ops
