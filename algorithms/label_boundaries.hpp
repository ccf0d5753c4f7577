#pragma once
// Boundaries of a label image, as the 2D alignment and its measure read them (spec/frames2d.md
// FR2D-21, FR2D-61): a boundary pixel is a pixel of the photo (valid) with a valid 4-neighbour of
// another label (void, −1, is a label like any other), so both sides of a boundary are marked;
// an occlusion pixel is a boundary pixel whose neighbour across lies at another depth; a chord
// is a run of boundary pixels that lies on no image edge and off the boundary it came from.

#include <cstdint>
#include <span>
#include <vector>

namespace sm::algo {

// 1 on the boundary pixels of `labels` (width × height), else 0; `valid` empty: every pixel.
std::vector<std::uint8_t> label_boundary(int width, int height, std::span<const std::int32_t> labels,
                                         std::span<const std::uint8_t> valid);

// A depth jump between neighbours p, q: |z_p − z_q| > absolute + relative · min(z_p, z_q); where one
// of them sees nothing (z = 0: a hole of the scan, void) there is no depth to compare and no jump. Defaults: 0.1 m + 5 % (a contact — a box on the floor, a picture on a
// wall — stays within a few centimetres at the 4-neighbour's distance, an occlusion jumps further).
struct DepthJump {
  double absolute_m = 0.10, relative = 0.05;
  bool operator()(float zp, float zq) const;
};

// 1 on the boundary pixels of `labels` with a 4-neighbour of another label across a depth jump.
std::vector<std::uint8_t> occlusion_boundary(int width, int height, std::span<const std::int32_t> labels,
                                             std::span<const float> depth, std::span<const std::uint8_t> valid,
                                             const DepthJump& jump = {});

// Euclidean distance of every pixel to the nearest non-zero pixel of `mask` (large when none).
std::vector<float> distance_to(int width, int height, std::span<const std::uint8_t> mask);

// The same, with the nearest non-zero pixel itself (its index; any when `mask` is empty).
struct NearestPixel {
  std::vector<float> distance;
  std::vector<std::uint32_t> pixel;
};
NearestPixel nearest_pixel(int width, int height, std::span<const std::uint8_t> mask);

// Chords of `boundary` (the boundary of an aligned label image): its pixels farther than
// `support` from every edge (edge_distance) and farther than `support` from the boundary it was
// aligned from (from_distance), grouped 8-connected; a group is a chord when its extent (the
// longer side of its box) exceeds `min_length` pixels. Returns per pixel the chord's index, or −1.
struct Chords {
  std::vector<std::int32_t> of_pixel;
  std::size_t count = 0;
};
Chords find_chords(int width, int height, std::span<const std::uint8_t> boundary, std::span<const float> edge_distance,
                   std::span<const float> from_distance, double support, double min_length);

}  // namespace sm::algo
