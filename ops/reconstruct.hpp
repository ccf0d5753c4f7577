#pragma once
// The reconstruction command (paper §4; spec/reconstruction.md REC-1 …): RGB-D frames with
// camera poses in, a new document out — the fused mesh (TSDF over sparse voxel blocks, marching
// cubes, area-weighted bilateral-smoothed normals, median vertex colours) and the frames
// themselves (intrinsics, pose, image paths relative to the document).
//
// Images come through a loader, frame by frame, twice (fusion, then colours), so a long sequence
// never has to be in memory at once; reading files is format/'s business (format/rgbd_sequence).

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "algorithms/color_map_optimization.hpp"
#include "algorithms/image.hpp"
#include "algorithms/median_vertex_colors.hpp"
#include "algorithms/tsdf_volume.hpp"
#include "algorithms/vertex_normals.hpp"
#include "model/frame.hpp"
#include "ops/history.hpp"

namespace sm::ops {

// One frame's pixels: colour of the colour camera's size, depth of the depth camera's, raw depth
// units (divided by ReconstructOptions::depth_scale to give metres; 0 = no measurement).
struct RgbdImages {
  algo::RgbImage color;
  int depth_width = 0, depth_height = 0;
  std::vector<std::uint16_t> depth;
};

// The colour camera is the document's frame (masks live on colour images); the depth camera,
// when it differs (ScanNet: 1296×968 colour, 640×480 depth), has its own intrinsics and sits at
// color_to_depth from it: p_depth = color_to_depth · p_color, so its pose is
// frame.camera_to_world · color_to_depth⁻¹.
struct ReconstructFrame {
  model::Frame frame;        // colour intrinsics, colour camera-to-world, paths relative to the document
  std::optional<model::Intrinsics> depth_intrinsics;  // none: the depth image is registered to colour
  Eigen::Matrix4d color_to_depth = Eigen::Matrix4d::Identity();
  std::string color_source;  // the files as the user named them, for messages
  std::string depth_source;
};

using RgbdLoader = std::function<Result<RgbdImages>(std::size_t frame)>;
using ColorLoader = std::function<Result<algo::RgbImage>(std::size_t frame)>;
// stage ("fusing", "meshing", "colouring"), frames done, frames in all.
using ReconstructProgress = std::function<void(const char* stage, std::size_t done, std::size_t total)>;

struct ReconstructOptions {
  algo::TsdfOptions tsdf;
  double depth_scale = 1000.0;  // raw depth units per metre: 1000 for millimetres, 5000 for TUM
  algo::VertexNormalsOptions normals;
  algo::MedianColorOptions colors;
  // Colour-map pose refinement (REC-30): the colour cameras' poses are optimised for photometric
  // consistency before the median colours are taken, and stored refined in the frames.
  bool refine_poses = false;
  algo::ColorMapOptions refine;

  std::string validate() const;  // empty when valid
};

struct ReconstructStats {
  std::size_t frames = 0, blocks = 0, vertices = 0, faces = 0, unseen_vertices = 0;
  double fuse_seconds = 0, mesh_seconds = 0, color_seconds = 0, refine_seconds = 0;
  // Mean squared intensity residual under the recorded and the refined poses, over the same
  // refine_observations (REC-32); refine_rejected: the refinement cost more and was not kept.
  double refine_initial_cost = 0, refine_final_cost = 0;
  std::size_t refine_kept_frames = 0;  // frames whose refinement left the bound
  std::size_t refine_observations = 0;
  bool refine_rejected = false;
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

// Mesh input as a first-class citizen (REC-22; SceneNN's layout: a mesh, its trajectory and the
// frames): the same colouring and document as reconstruct, for a mesh made elsewhere. Colours
// are the median over the frames (a vertex no frame sees keeps the mesh's colour, if it had
// one); the mesh's normals are kept if it has them, else computed as for a fused mesh. Only the
// colour images are read; depth paths are stored as given. Frames are checked as for reconstruct.
Result<Reconstruction> colorize_mesh(model::MeshData mesh, const std::vector<ReconstructFrame>& frames,
                                     const ColorLoader& load, const ReconstructOptions& options, const ChangeMeta& meta,
                                     const ReconstructProgress& progress = {});

}  // namespace sm::ops
