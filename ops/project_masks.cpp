#include "ops/project_masks.hpp"

#include <tbb/parallel_for.h>

#include <chrono>
#include <mutex>
#include <optional>

#include "algorithms/photo_edges.hpp"
#include "algorithms/project_labels.hpp"

namespace sm::ops {

namespace {

algo::RasterOptions raster_options_of(const model::Frame& f) {
  algo::RasterOptions o;
  o.camera = {f.intrinsics.fx, f.intrinsics.fy, f.intrinsics.cx, f.intrinsics.cy, static_cast<int>(f.intrinsics.width),
              static_cast<int>(f.intrinsics.height), f.camera_to_world.inverse()};
  o.far = 50;
  o.threads = 1;  // frames run in parallel; one frame's rasterization stays on its thread
  return o;
}

std::string frame_name(std::size_t position) { return "frame " + std::to_string(position); }

}  // namespace

std::string ProjectRequest::validate() const {
  if (!(depth.absolute_m >= 0 && depth.relative >= 0 && std::isfinite(depth.absolute_m) && std::isfinite(depth.relative)))
    return "the depth tolerance must be finite and ≥ 0";
  return align ? alignment.validate() : std::string();
}

std::string ProjectRequest::describe() const {
  std::string s = "projection";
  if (depth_test) s += " depth_test=" + std::to_string(depth.absolute_m) + "m+" + std::to_string(depth.relative * 100) + "%";
  if (agreement_filter) s += " filter=5x5";
  if (align) {
    const auto& a = alignment;
    s += " aligned(local_shape=" + std::string(a.local_shape ? "on" : "off") +
         " continuity=" + (a.continuity ? std::to_string(a.kappa1) : std::string("off")) +
         " smoothness=" + (a.smoothness ? std::to_string(a.kappa2) : std::string("off")) + " k=" + std::to_string(a.candidates) +
         " delta=" + std::to_string(a.search_radius_fraction) + ")";
  }
  return s;
}

Result<FrameProjector> FrameProjector::create(const model::Document& doc) {
  if (!doc.is_segmented()) return Error(ErrorCode::precondition, "the document has no regions to project (segment it first)");
  if (doc.frames().empty()) return Error(ErrorCode::precondition, "the document has no frames to project into");
  if (doc.mesh().face_count() == 0) return Error(ErrorCode::precondition, "the mesh has no faces to project");
  FrameProjector p;
  p.doc_ = &doc;
  p.regions_ = doc.region_ids_sorted();
  std::unordered_map<model::RegionId, std::int32_t> index;
  for (std::size_t i = 0; i < p.regions_.size(); ++i) index[p.regions_[i]] = static_cast<std::int32_t>(i);
  std::vector<std::int32_t> of_sv(doc.supervertex_count());
  for (std::size_t s = 0; s < of_sv.size(); ++s) of_sv[s] = index.at(doc.region_of(static_cast<model::SupervertexIndex>(s)));
  const auto sv = doc.segmentation()->supervertex_of_vertex();
  p.label_of_vertex_.resize(doc.mesh().vertex_count());
  for (std::size_t v = 0; v < p.label_of_vertex_.size(); ++v) p.label_of_vertex_[v] = of_sv[sv[v]];
  p.chunks_ = std::make_shared<const algo::FaceChunks>(algo::chunk_faces(doc.mesh().position_matrix(), doc.mesh().face_matrix()));
  return p;
}

Result<std::vector<std::size_t>> FrameProjector::frames_of(const ProjectRequest& request) const {
  const std::size_t n = doc_->frames().size();
  std::vector<std::size_t> out = request.frames;
  if (out.empty())
    for (std::size_t i = 0; i < n; ++i) out.push_back(i);
  for (const std::size_t f : out)
    if (f >= n)
      return Error(ErrorCode::out_of_range, frame_name(f) + " does not exist (the document has " + std::to_string(n) + " frames)");
  return out;
}

Result<FrameImages> FrameProjector::images_for(std::size_t position, const ProjectRequest& request,
                                               const FrameImageSource& source, bool need_color) const {
  const model::Frame& f = doc_->frames()[position];
  const bool color = need_color, depth = request.depth_test && !f.depth_image.empty();
  if (color && f.color_image.empty())
    return Error(ErrorCode::precondition, frame_name(position) + " has no colour image, which contour alignment needs");
  if (!color && !depth) return FrameImages{};
  auto images = source(position, color, depth);
  if (!images) return images.error().within(frame_name(position));
  const auto w = static_cast<int>(f.intrinsics.width), h = static_cast<int>(f.intrinsics.height);
  if (color && (images->color.width != w || images->color.height != h))
    return Error(ErrorCode::invalid_argument, frame_name(position) + ": the colour image " + f.color_image + " is " +
                                                  std::to_string(images->color.width) + "×" + std::to_string(images->color.height) +
                                                  ", the frame's camera " + std::to_string(w) + "×" + std::to_string(h));
  if (depth && (images->depth_width != w || images->depth_height != h))
    return Error(ErrorCode::invalid_argument, frame_name(position) + ": the depth image " + f.depth_image + " is " +
                                                  std::to_string(images->depth_width) + "×" + std::to_string(images->depth_height) +
                                                  ", the frame's camera " + std::to_string(w) + "×" + std::to_string(h) +
                                                  " (depth must be registered to the colour camera)");
  return images;
}

Result<algo::ProjectedLabels> FrameProjector::project(std::size_t position, const ProjectRequest& request,
                                                      const FrameImages& images) const {
  const model::Frame& f = doc_->frames()[position];
  const auto options = raster_options_of(f);
  if (auto problem = options.validate(); !problem.empty()) return Error(ErrorCode::invalid_argument, problem, frame_name(position));
  auto out = algo::project_labels(doc_->mesh().position_matrix(), doc_->mesh().face_matrix(), label_of_vertex_, options, chunks_.get());
  if (request.depth_test && !images.depth_mm.empty()) algo::drop_depth_disagreement(out.labels, out.depth, images.depth_mm, request.depth);
  if (request.agreement_filter) out.labels = algo::agreement_filter_5x5(out.width, out.height, out.labels);
  return out;
}

Result<model::Mask> FrameProjector::to_mask(int width, int height, std::span<const std::int32_t> labels) const {
  std::vector<model::RegionId> pixels(labels.size(), model::RegionId::none);
  for (std::size_t p = 0; p < labels.size(); ++p)
    if (labels[p] >= 0) pixels[p] = regions_[static_cast<std::size_t>(labels[p])];
  return model::Mask::from_pixels(static_cast<std::uint32_t>(width), static_cast<std::uint32_t>(height), pixels);
}

Result<ProjectReport> project_masks(ChangeBuilder& b, const ProjectRequest& request, const FrameImageSource& images,
                                    const FrameProgress& progress, const std::atomic<bool>* cancel) {
  if (auto problem = request.validate(); !problem.empty()) return Error(ErrorCode::invalid_argument, problem);
  const auto start = std::chrono::steady_clock::now();
  auto projector = FrameProjector::create(b.document());
  if (!projector) return projector.error();
  auto frames = projector->frames_of(request);
  if (!frames) return frames.error();
  struct Done {
    std::optional<model::Mask> mask;
    std::optional<Error> error;
    std::size_t objects = 0, contours = 0;
  };
  std::vector<Done> done(frames->size());
  std::mutex progress_mutex;
  std::size_t finished = 0;
  tbb::parallel_for(std::size_t{0}, frames->size(), std::size_t{1}, [&](std::size_t i) {
    const std::size_t position = (*frames)[i];
    Done& d = done[i];
    if (cancel && cancel->load(std::memory_order_relaxed)) return;
    auto run = [&]() -> Status {
      auto img = projector->images_for(position, request, images, request.align);
      if (!img) return img.error();
      auto projected = projector->project(position, request, *img);
      if (!projected) return projected.error();
      std::vector<std::int32_t> labels = std::move(projected->labels);
      if (request.align) {
        const auto edges = algo::photo_edges(img->color, request.alignment.canny);
        auto aligned = algo::align_contours(labels, edges, request.alignment);
        d.objects = aligned.objects;
        d.contours = aligned.contours;
        labels = std::move(aligned.labels);
      }
      auto mask = projector->to_mask(projected->width, projected->height, labels);
      if (!mask) return mask.error().within(frame_name(position));
      d.mask = std::move(*mask);
      return {};
    };
    if (Status s = run(); !s) d.error = s.error();
    if (progress) {
      std::lock_guard lock(progress_mutex);
      progress(++finished, frames->size());
    }
  });
  ProjectReport report;
  if (cancel && cancel->load()) {
    report.cancelled = true;
    return report;
  }
  for (std::size_t i = 0; i < done.size(); ++i) {
    if (done[i].error) return *done[i].error;
    const FrameId id = b.document().frames()[(*frames)[i]].id;
    SM_TRY(b.set_mask(id, std::move(done[i].mask)));
    report.objects += done[i].objects;
    report.contours += done[i].contours;
  }
  report.frames = done.size();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace sm::ops
