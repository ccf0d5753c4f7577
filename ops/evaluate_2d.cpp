#include "ops/evaluate_2d.hpp"

#include <tbb/parallel_for.h>

#include <map>
#include <mutex>
#include <optional>

#include "algorithms/photo_edges.hpp"
#include "algorithms/oce.hpp"

namespace sm::ops {

std::vector<Oce2dMethod> table3_methods(const algo::ContourAlignmentOptions& base) {
  const auto with = [&](bool continuity, bool smoothness) {
    auto o = base;
    o.local_shape = true;
    o.continuity = continuity;
    o.smoothness = smoothness;
    return o;
  };
  return {{"projection", std::nullopt},
          {"local shape", with(false, false)},
          {"local shape + continuity", with(true, false)},
          {"local shape + smoothness", with(false, true)},
          {"local shape + continuity + smoothness", with(true, true)}};
}

double mean_best_iou(std::span<const std::int32_t> truth, std::span<const std::int32_t> segmentation) {
  std::map<std::int32_t, std::size_t> truth_size, segment_size;
  std::map<std::pair<std::int32_t, std::int32_t>, std::size_t> both;
  for (std::size_t p = 0; p < truth.size() && p < segmentation.size(); ++p) {
    if (truth[p] < 0 || segmentation[p] < 0) continue;
    ++truth_size[truth[p]];
    ++segment_size[segmentation[p]];
    ++both[{truth[p], segmentation[p]}];
  }
  std::map<std::int32_t, double> best;
  for (const auto& [key, n] : both) {
    const double iou = static_cast<double>(n) / static_cast<double>(truth_size[key.first] + segment_size[key.second] - n);
    best[key.first] = std::max(best[key.first], iou);
  }
  if (best.empty()) return 1.0;
  double sum = 0;
  for (const auto& [t, v] : best) sum += v;
  return sum / static_cast<double>(best.size());
}

Result<std::vector<Oce2dRow>> evaluate_oce_2d(const model::Document& doc, const Oce2dRequest& request,
                                              const FrameImageSource& images, const TruthSource& truth,
                                              const FrameProgress& progress) {
  ProjectRequest projection = request.projection;
  projection.align = false;
  if (auto problem = projection.validate(); !problem.empty()) return Error(ErrorCode::invalid_argument, problem);
  if (auto problem = request.alignment.validate(); !problem.empty()) return Error(ErrorCode::invalid_argument, problem);
  auto projector = FrameProjector::create(doc);
  if (!projector) return projector.error();
  auto frames = projector->frames_of(projection);
  if (!frames) return frames.error();
  const auto methods = table3_methods(request.alignment);
  bool with_document = false;
  for (const std::size_t f : *frames) with_document = with_document || doc.mask(doc.frames()[f].id) != nullptr;
  const std::size_t rows = methods.size() + (with_document ? 1 : 0);

  struct FrameScores {
    std::vector<double> oce, iou;
    std::vector<bool> counted;
    std::optional<Error> error;
  };
  std::vector<FrameScores> scores(frames->size());
  std::mutex progress_mutex;
  std::size_t finished = 0;
  tbb::parallel_for(std::size_t{0}, frames->size(), std::size_t{1}, [&](std::size_t i) {
    const std::size_t position = (*frames)[i];
    FrameScores& s = scores[i];
    s.oce.assign(rows, 0);
    s.iou.assign(rows, 0);
    s.counted.assign(rows, false);
    auto run = [&]() -> Status {
      const model::Frame& frame = doc.frames()[position];
      const int w = static_cast<int>(frame.intrinsics.width), h = static_cast<int>(frame.intrinsics.height);
      auto t = truth(position, w, h);
      if (!t) return t.error().within("frame " + std::to_string(position));
      if (request.boundary_tolerance > 0) *t = algo::without_label_boundaries(w, h, *t, request.boundary_tolerance);
      auto img = projector->images_for(position, projection, images, true);
      if (!img) return img.error();
      auto projected = projector->project(position, projection, *img);
      if (!projected) return projected.error();
      const auto edges = algo::photo_edges(img->color, request.alignment.canny);
      for (std::size_t m = 0; m < methods.size(); ++m) {
        std::vector<std::int32_t> labels =
            methods[m].alignment ? algo::align_contours(projected->labels, edges, *methods[m].alignment).labels
                                 : projected->labels;
        s.oce[m] = algo::oce(*t, labels).oce;
        s.iou[m] = mean_best_iou(*t, labels);
        s.counted[m] = true;
      }
      if (with_document)
        if (const model::Mask* mask = doc.mask(frame.id)) {
          const auto pixels = mask->to_pixels();
          std::unordered_map<RegionId, std::int32_t> index;
          std::vector<std::int32_t> labels(pixels.size(), -1);
          for (std::size_t p = 0; p < pixels.size(); ++p)
            if (pixels[p] != RegionId::none) labels[p] = index.try_emplace(pixels[p], static_cast<std::int32_t>(index.size())).first->second;
          if (labels.size() == t->size()) {
            s.oce[rows - 1] = algo::oce(*t, labels).oce;
            s.iou[rows - 1] = mean_best_iou(*t, labels);
            s.counted[rows - 1] = true;
          }
        }
      return {};
    };
    if (Status st = run(); !st) s.error = st.error();
    if (progress) {
      std::lock_guard lock(progress_mutex);
      progress(++finished, frames->size());
    }
  });
  std::vector<Oce2dRow> out(rows);
  for (std::size_t m = 0; m < methods.size(); ++m) out[m].method = methods[m].name;
  if (with_document) out[rows - 1].method = "document";
  for (const auto& s : scores) {
    if (s.error) return *s.error;
    for (std::size_t m = 0; m < rows; ++m)
      if (s.counted[m]) {
        out[m].oce += s.oce[m];
        out[m].mean_iou += s.iou[m];
        ++out[m].frames;
      }
  }
  for (auto& r : out)
    if (r.frames > 0) r.oce /= static_cast<double>(r.frames), r.mean_iou /= static_cast<double>(r.frames);
  return out;
}

}  // namespace sm::ops
