#pragma once
// Vertex colours as the median, per channel, of the pixels a vertex projects to over the frames
// where it is visible (paper §4.2; spec/reconstruction.md). The median rather than the mean
// keeps a colour sharp when a few frames are misregistered, overexposed or see a specular glint.
//
// Visibility is depth-tested against the mesh itself, rendered with algorithms/rasterize: a
// vertex counts in a frame when its projection lies in the image and its camera depth is within
// `depth_tolerance` of the rendered depth there (occluded vertices are further behind).

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "algorithms/image.hpp"
#include "algorithms/rasterize.hpp"

namespace sm::algo {

struct MedianColorOptions {
  double depth_tolerance = 0.02;           // metres, absolute part
  double relative_tolerance = 0.01;        // × the vertex's camera depth, added
  std::array<std::uint8_t, 3> unseen = {128, 128, 128};  // colour of a vertex no frame sees

  std::string validate() const;  // empty when valid
};

// Accumulates one frame at a time, so the caller need not hold every image at once.
class MedianVertexColors {
 public:
  // positions, faces: the mesh (kept by reference: they must outlive this object).
  MedianVertexColors(const PositionsView& positions, const FacesView& faces, const MedianColorOptions& options);

  // `color` must have the camera's size (throws std::invalid_argument otherwise). Returns the
  // number of vertices the frame sees.
  std::size_t add_frame(const RgbImage& color, const Camera& camera);

  // #V colours; vertices no frame saw get options.unseen.
  std::vector<std::array<std::uint8_t, 3>> finish() const;
  std::size_t unseen_vertices() const;
  std::vector<bool> seen_vertices() const;  // #V: whether some frame saw the vertex

 private:
  PositionsView positions_;
  FacesView faces_;
  MedianColorOptions options_;
  FaceChunks chunks_;
  // Samples as (vertex, packed RGB), frame after frame: about 8 bytes a vertex a frame.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> samples_;
};

}  // namespace sm::algo
