#pragma once
// The 3D↔2D correspondences of frames (paper §3, §4.2; spec/reconstruction.md REC-20 …): per
// pixel of a frame, the mesh vertex seen there — the z-buffer's face, then its vertex nearest
// to the pixel's surface point (algorithms/rasterize's vertex_at_pixels) — and per vertex, the
// frames that see it. Computed once for all frames, so that switching between 3D and 2D, painting
// in a frame, and projecting 3D labels into frames look pixels up instead of rendering again.
//
// Stored compactly: each row of a frame as runs of one vertex (a vertex covers a pixel or more;
// background is one run), each run two variable-length integers — the vertex as the zigzag
// difference from the previous run's (neighbouring surface has neighbouring vertex ids, from
// marching cubes' block order), and the run's length — so most runs take 2–3 bytes against
// 4 bytes a pixel for a dense int32 map. A lookup decodes one row. The cache is recomputable
// from mesh and cameras and is not saved in the document (REC-21).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "algorithms/rasterize.hpp"

namespace sm::algo {

class FrameCorrespondence {
 public:
  FrameCorrespondence() = default;
  // From a dense row-major map (width × height vertex ids, −1 where nothing is seen).
  FrameCorrespondence(int width, int height, std::span<const std::int32_t> vertex_at_pixel);

  int width() const { return width_; }
  int height() const { return height_; }
  // The vertex seen at pixel (x, y), −1 where nothing is (or outside the image).
  std::int32_t vertex_at(int x, int y) const;
  // The dense map again, width × height.
  std::vector<std::int32_t> decode() const;
  // Every vertex seen at some pixel, ascending, each once.
  std::vector<std::uint32_t> visible_vertices() const;
  // Row y's pixels, x = 0 … width − 1, into `out` (width entries).
  void decode_row(int y, std::span<std::int32_t> out) const;
  std::size_t run_count() const { return runs_; }
  std::size_t bytes() const;

 private:
  // Calls fn(first column, length, vertex) for each run of row y.
  template <typename Fn>
  void for_each_run(int y, Fn&& fn) const;

  int width_ = 0, height_ = 0;
  std::size_t runs_ = 0;
  std::vector<std::uint32_t> row_begin_;  // height + 1 byte offsets into bytes_
  std::vector<std::uint8_t> bytes_;       // per run: varint zigzag(vertex − previous), varint length
};

struct CorrespondenceOptions {
  double near = 0.05;            // metres, as algorithms/rasterize
  bool cull_back_faces = false;  // a frame's camera is inside the room and sees fronts anyway
};

// For each camera, its frame's correspondence; and, per vertex, the frames that see it.
class CorrespondenceCache {
 public:
  // progress(done, total) after each frame, if given. Throws std::invalid_argument when a camera
  // is unusable (rasterize's validation: a caller's bug, cameras come from checked frames).
  CorrespondenceCache(const PositionsView& positions, const FacesView& faces, std::span<const Camera> cameras,
                      const CorrespondenceOptions& options = {},
                      const std::function<void(std::size_t, std::size_t)>& progress = {});

  std::size_t frame_count() const { return frames_.size(); }
  const FrameCorrespondence& frame(std::size_t i) const { return frames_.at(i); }
  // The frames (indices into the cameras given) that see `vertex`, ascending.
  std::span<const std::uint32_t> frames_seeing(std::uint32_t vertex) const;
  std::size_t bytes() const;

 private:
  std::vector<FrameCorrespondence> frames_;
  std::vector<std::uint32_t> vertex_begin_;  // #V + 1, CSR into vertex_frames_
  std::vector<std::uint32_t> vertex_frames_;
};

}  // namespace sm::algo
