#include "tests/support/scenes.hpp"

#include <vector>

namespace sm::testing {

std::shared_ptr<const model::Mesh> grid_mesh(std::uint32_t width, std::uint32_t height) {
  model::MeshData data;
  data.positions.reserve(std::size_t{width} * height);
  data.colors.reserve(std::size_t{width} * height);
  for (std::uint32_t y = 0; y < height; ++y)
    for (std::uint32_t x = 0; x < width; ++x) {
      data.positions.emplace_back(0.01f * x, 0.01f * y, 0.0f);
      data.colors.push_back({static_cast<std::uint8_t>(x * 7), static_cast<std::uint8_t>(y * 3), 90});
    }
  for (std::uint32_t y = 0; y + 1 < height; ++y)
    for (std::uint32_t x = 0; x + 1 < width; ++x) {
      const std::uint32_t v = y * width + x;
      data.faces.push_back({v, v + 1, v + width});
      data.faces.push_back({v + 1, v + width + 1, v + width});
    }
  auto mesh = model::Mesh::create(std::move(data));
  SM_ASSERT(mesh.has_value(), mesh.has_value() ? "" : mesh.error().what());
  return *mesh;
}

std::shared_ptr<const model::Segmentation> block_segmentation(std::uint32_t width, std::uint32_t height,
                                                              std::uint32_t block) {
  const std::uint32_t bx = (width + block - 1) / block;
  model::HugeVector<model::SupervertexIndex> sv(std::size_t{width} * height);
  for (std::uint32_t y = 0; y < height; ++y)
    for (std::uint32_t x = 0; x < width; ++x) sv[std::size_t{y} * width + x] = (y / block) * bx + x / block;
  auto seg = model::Segmentation::create(std::move(sv));
  SM_ASSERT(seg.has_value(), seg.has_value() ? "" : seg.error().what());
  return *seg;
}

model::Frame test_frame(std::uint32_t width, std::uint32_t height) {
  model::Frame f;
  f.intrinsics = {50.0, 50.0, width / 2.0 - 0.5, height / 2.0 - 0.5, width, height};
  f.camera_to_world(2, 3) = 1.0;
  f.color_image = "color/frame.jpg";
  f.depth_image = "depth/frame.png";
  return f;
}

ops::ChangeMeta meta(const char* title, const char* gesture) { return {"tester", 1700000000000, title, gesture}; }

ops::History segmented_grid(std::uint32_t width, std::uint32_t height, std::uint32_t block, std::uint32_t per_region,
                            std::uint32_t frames, std::uint64_t seed) {
  ops::History history(model::Document(grid_mesh(width, height)), ops::UuidGenerator(seed));
  auto seg = block_segmentation(width, height, block);
  const std::size_t ns = seg->supervertex_count();
  std::vector<std::uint32_t> region_of(ns);
  for (std::size_t s = 0; s < ns; ++s) region_of[s] = static_cast<std::uint32_t>(s / per_region);
  std::vector<model::RegionAnnotation> regions((ns + per_region - 1) / per_region);
  auto done = history.edit(meta("Segment"), [&](ops::ChangeBuilder& b) -> Status {
    SM_TRY(b.create_label("chair", {200, 40, 40}, 5, 2));
    SM_TRY(b.create_label("table", {40, 200, 40}, 7, 3));
    SM_TRY(b.create_label("wall", {40, 40, 200}, 1, 1));
    SM_TRY(b.replace_segmentation(seg, region_of, regions));
    for (std::uint32_t i = 0; i < frames; ++i) {
      auto id = b.add_frame(test_frame());
      if (!id) return Status(id.error());
    }
    return Status{};
  });
  SM_ASSERT(done.has_value(), done.has_value() ? "" : done.error().what());
  return history;
}

}  // namespace sm::testing
