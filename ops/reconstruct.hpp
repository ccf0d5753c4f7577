#pragma once
// The reconstruction command (paper §4; spec/reconstruction.md REC-1 …): RGB-D frames with
// camera poses in, a new document out — the fused mesh (TSDF over sparse voxel blocks, marching
// cubes, area-weighted bilateral-smoothed normals, median vertex colours) and the frames
// themselves (intrinsics, pose, image paths relative to the document).
//
// Images come through a loader, frame by frame, twice (fusion, then colours), so a long sequence
// never has to be in memory at once; reading files is format/'s business (format/rgbd_sequence).

#include <functional>
#include <string>
#include <vector>

#include "algorithms/image.hpp"
#include "algorithms/median_vertex_colors.hpp"
#include "algorithms/tsdf_volume.hpp"
#include "algorithms/vertex_normals.hpp"
#include "model/frame.hpp"
#include "ops/history.hpp"

namespace sm::ops {

// One frame's pixels: colour and depth of the same size (the frame's intrinsics), raw depth
// units (divided by ReconstructOptions::depth_scale to give metres; 0 = no measurement).
struct RgbdImages {
  algo::RgbImage color;
  int depth_width = 0, depth_height = 0;
  std::vector<std::uint16_t> depth;
};

struct ReconstructFrame {
  model::Frame frame;        // intrinsics, camera-to-world pose, paths relative to the document
  std::string color_source;  // the files as the user named them, for messages
  std::string depth_source;
};

using RgbdLoader = std::function<Result<RgbdImages>(std::size_t frame)>;
// stage ("fusing", "meshing", "colouring"), frames done, frames in all.
using ReconstructProgress = std::function<void(const char* stage, std::size_t done, std::size_t total)>;

struct ReconstructOptions {
  algo::TsdfOptions tsdf;
  double depth_scale = 1000.0;  // raw depth units per metre: 1000 for millimetres, 5000 for TUM
  algo::VertexNormalsOptions normals;
  algo::MedianColorOptions colors;

  std::string validate() const;  // empty when valid
};

struct ReconstructStats {
  std::size_t frames = 0, blocks = 0, vertices = 0, faces = 0, unseen_vertices = 0;
  double fuse_seconds = 0, mesh_seconds = 0, color_seconds = 0;
};

struct Reconstruction {
  History history;
  ReconstructStats stats;
};

// Checks every frame before reading any image: its pose is a finite rigid transform (REC-6),
// its intrinsics plausible. Then each loaded frame: depth and colour of the intrinsics' size
// (REC-7). No depth within the range in any frame, or no surface at all, is an error too (REC-8).
// Errors name the offending file.
Result<Reconstruction> reconstruct(const std::vector<ReconstructFrame>& frames, const RgbdLoader& load,
                                   const ReconstructOptions& options, const ChangeMeta& meta,
                                   const ReconstructProgress& progress = {});

}  // namespace sm::ops
