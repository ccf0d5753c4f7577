#include "ops/evaluate_alignment.hpp"

#include <tbb/parallel_for.h>

#include <mutex>
#include <optional>
#include <unordered_map>

#include "algorithms/photo_edges.hpp"

namespace sm::ops {

std::string AlignEvalRequest::validate() const {
  ProjectRequest p = projection;
  p.align = true;
  if (auto problem = p.validate(); !problem.empty()) return problem;
  return measure.validate();
}

Result<std::vector<AlignEvalFrame>> evaluate_alignment(const model::Document& doc, const AlignEvalRequest& request,
                                                       const FrameImageSource& images, const FrameProgress& progress) {
  if (auto problem = request.validate(); !problem.empty()) return Error(ErrorCode::invalid_argument, problem);
  ProjectRequest projection = request.projection;
  projection.align = false;
  auto projector = FrameProjector::create(doc);
  if (!projector) return projector.error();
  auto frames = projector->frames_of(projection);
  if (!frames) return frames.error();
  std::unordered_map<RegionId, std::int32_t> label_of_region;
  for (std::size_t i = 0; i < projector->regions().size(); ++i) label_of_region[projector->regions()[i]] = static_cast<std::int32_t>(i);

  std::vector<AlignEvalFrame> out(frames->size());
  std::vector<std::optional<Error>> errors(frames->size());
  std::mutex progress_mutex;
  std::size_t finished = 0;
  tbb::parallel_for(std::size_t{0}, frames->size(), std::size_t{1}, [&](std::size_t i) {
    const std::size_t position = (*frames)[i];
    auto run = [&]() -> Status {
      const model::Frame& frame = doc.frames()[position];
      auto img = projector->images_for(position, projection, images, true);
      if (!img) return img.error();
      auto projected = projector->project(position, projection, *img);
      if (!projected) return projected.error();
      const auto edges = algo::photo_edges(img->color, request.projection.alignment.canny);
      std::vector<std::int32_t> aligned;
      const model::Mask* mask = request.fresh ? nullptr : doc.mask(frame.id);
      if (mask && mask->width() == static_cast<std::uint32_t>(projected->width) && mask->height() == static_cast<std::uint32_t>(projected->height)) {
        // A region the document no longer has (deleted since the mask was made) reads as void.
        const auto pixels = mask->to_pixels();
        aligned.assign(pixels.size(), -1);
        for (std::size_t p = 0; p < pixels.size(); ++p)
          if (const auto it = label_of_region.find(pixels[p]); it != label_of_region.end()) aligned[p] = it->second;
        out[i].document_mask = true;
      } else {
        aligned = algo::align_contours(projected->labels, edges, request.projection.alignment).labels;
      }
      out[i].position = position;
      out[i].figures = algo::measure_alignment(projected->labels, projected->depth, aligned, edges, request.measure);
      return {};
    };
    if (Status s = run(); !s) errors[i] = s.error();
    if (progress) {
      std::lock_guard lock(progress_mutex);
      progress(++finished, frames->size());
    }
  });
  for (auto& e : errors)
    if (e) return *e;
  return out;
}

}  // namespace sm::ops
