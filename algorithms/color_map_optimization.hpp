#pragma once
// Camera pose refinement for photometric consistency (Zhou & Koltun 2014, "Color map
// optimization for 3D reconstruction with consumer depth cameras", its rigid variant; paper §8's
// misaligned projected masks come from these pose errors; spec/reconstruction.md REC-30 …).
//
// Unknowns: each frame's pose; each vertex's intensity C(v). Objective: Σ_frames Σ_visible v
// (Γ_i(π(T_i p_v)) − C(v))², Γ_i the frame's intensity image. Alternation as in the paper:
// C(v) ← the mean of its observations under the current poses; then each frame's pose by
// Levenberg–Marquardt (Ceres, bicubic image interpolation, Huber loss for occlusion edges and
// specularities) with C fixed — frames are independent given C, so they are solved in parallel.
// Coarse to fine over an image pyramid: the photometric basin is a few pixels wide at full
// resolution, a few times wider at a quarter.
//
// Visibility is depth-tested against the mesh rendered from the current pose (as the median
// colours, REC-5). Photometric consistency alone does not fix the world frame: all cameras
// turning together keep it (the colours slide over the surface). So either the mesh's own
// colours anchor C(v) (a mesh made elsewhere, with colours: C is fixed to them and every
// observation counts), or, without them, the first frame's pose is held fixed and C(v)
// alternates with the other poses, counting vertices seen by two frames or more.

#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "algorithms/rasterize.hpp"

namespace sm::algo {

// A grey image, row-major, values in [0, 1].
struct GreyImage {
  int width = 0, height = 0;
  std::vector<float> pixels;
};

struct ColorMapOptions {
  int outer_iterations = 4;       // alternations of C(v) and the poses, per pyramid level
  int pyramid_levels = 3;         // 1: full resolution only; each level halves the image
  int solver_iterations = 20;     // Levenberg–Marquardt steps per frame and alternation
  std::size_t max_vertices_per_frame = 20000;  // observations a frame contributes (evenly spread)
  double huber = 0.1;             // intensity units (images are in [0, 1])
  double depth_tolerance = 0.02;  // metres (+ 1 % of the depth), the visibility test
  double near = 0.05;
  // A frame whose refined pose leaves this bound around its initial pose (a view of plain walls
  // lets the photometric term slide) keeps its initial pose and is counted in `kept_frames`.
  double max_rotation_degrees = 3.0;
  double max_translation = 0.1;   // metres
  int threads = 0;                // 0: as many as the machine has

  std::string validate() const;  // empty when valid
};

struct ColorMapResult {
  std::vector<Eigen::Matrix4d> world_to_camera;  // per frame, refined
  // Mean squared intensity residual at full resolution under the recorded and the refined poses,
  // both over the same observations: the vertices each frame sees under its recorded pose (REC-32).
  double initial_cost = 0, final_cost = 0;
  std::size_t observations = 0;                  // that the costs are taken over (under the recorded poses)
  std::size_t kept_frames = 0;                   // frames that ran out of the bound and kept their initial pose
  bool rejected = false;                         // the refined poses cost more: every frame keeps its recorded pose
};

// cameras[i] (intrinsics and initial world_to_camera) sees images[i], of the camera's size.
// anchor: empty, or #V grey levels in [0, 1] (the mesh's colours) that C(v) is fixed to.
// Throws std::invalid_argument when the options are invalid or sizes disagree (a caller's bug:
// ops checks its input first).
ColorMapResult optimize_color_map(const PositionsView& positions, const FacesView& faces, std::span<const GreyImage> images,
                                  std::span<const Camera> cameras, const ColorMapOptions& options,
                                  std::span<const float> anchor = {});

// The luma of an RGB colour (Rec. 601), in [0, 1]; of every pixel of an RGB image.
inline float grey_level(const std::uint8_t* rgb) { return (0.299f * rgb[0] + 0.587f * rgb[1] + 0.114f * rgb[2]) / 255.0f; }
GreyImage grey_of(const std::uint8_t* rgb, int width, int height);

}  // namespace sm::algo
