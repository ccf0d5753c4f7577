#pragma once
// The synthetic scene command: a furnished room with ground truth (spec/generator.md), as the
// documents and frames that `scenemark generate` writes. Every later feature is tested and
// demonstrated on these scenes.

#include <functional>
#include <memory>
#include <vector>

#include "algorithms/image.hpp"
#include "algorithms/photo_clutter.hpp"
#include "algorithms/scene_generator.hpp"
#include "ops/history.hpp"

namespace sm::ops {

struct FrameOptions {
  std::size_t count = 30;
  int width = 640, height = 480;  // focal length 525 px at 640 wide, scaled with the width
  double depth_noise = 0.0;       // × the Kinect-like axial noise σ(z) = 1.2 mm + 1.9 mm·(z − 0.4 m)²
  double pose_drift = 0.0;        // degrees of random-walk rotation per frame (and 1 mm per 0.05°)
  double misregistration = 0.0;   // pixels the colour image is shifted against depth, right and down
  bool clutter = false;           // real-photo clutter on the colour frames (GEN-F8, algorithms/photo_clutter)
  algo::PhotoClutterOptions clutter_options;

  std::string validate() const;
};

struct GenerateRequest {
  algo::SceneOptions scene;
  FrameOptions frames;
};

struct GeneratedFrame {
  std::size_t index = 0;
  algo::RgbImage color;
  std::vector<std::uint16_t> depth_mm;  // 0: no surface
  std::vector<std::uint16_t> instance;  // ground-truth instance + 1; 0: no surface
  Eigen::Matrix4d true_pose, recorded_pose;  // camera-to-world: rendered from / written to files
};

struct GeneratedScene {
  algo::SceneResult scene;
  std::shared_ptr<const model::Mesh> mesh;
  std::vector<Eigen::Matrix4d> true_poses, recorded_poses;
  model::Intrinsics intrinsics;
};

Result<GeneratedScene> generate(const GenerateRequest& request);

// "000042.png": the file name of frame 42 in the color/, depth/ and instance/ folders.
std::string frame_file_name(std::size_t index);

// The scene as an annotator receives it: the mesh and its frames (image paths relative to the
// document: color/000000.png, depth/000000.png), and metadata naming the seed.
History scene_document(const GeneratedScene& scene, const GenerateRequest& request);
// The ground truth: one supervertex and one region per instance, labelled with its category
// (ScanNet raw category; NYU40 and ScanNet ids; ScanNet's palette colour).
History ground_truth_document(const GeneratedScene& scene, const GenerateRequest& request);

// What real-photo clutter paints on each instance of the scene, by its category (GEN-F8).
std::vector<algo::ClutterSurface> clutter_surfaces(const algo::SceneResult& scene);

// Renders every frame and hands it to `sink`, in order; stops at the first error.
Status render_frames(const GeneratedScene& scene, const FrameOptions& options,
                     const std::function<Status(const GeneratedFrame&)>& sink);

}  // namespace sm::ops
