#pragma once
// The 3D↔2D correspondence cache of a document (paper §3; spec/reconstruction.md REC-20 …): per
// frame, the vertex seen at each pixel of its colour image, and per vertex, the frames that see
// it. Built from the mesh and the frames' cameras when 2D work starts (the app's frame view,
// mask projection); recomputable, so never stored in the document.

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "algorithms/frame_correspondence.hpp"
#include "model/document.hpp"
#include "model/error.hpp"

namespace sm::ops {

struct DocumentCorrespondences {
  std::vector<model::FrameId> frames;  // cache.frame(i) belongs to frames[i] (the document's frame order)
  std::shared_ptr<const algo::CorrespondenceCache> cache;
};

// The camera of a frame: its colour intrinsics and the inverse of its pose.
algo::Camera frame_camera(const model::Frame& frame);

// Every frame of `doc` (a document without frames gives an empty cache). A frame whose pose is
// not rigid or whose intrinsics are unusable is an error naming it; so is a document without mesh.
Result<DocumentCorrespondences> build_correspondences(const model::Document& doc,
                                                      const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace sm::ops
