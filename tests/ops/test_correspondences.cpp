// The 3D↔2D correspondence cache (spec/reconstruction.md REC-20 …).
#include <doctest/doctest.h>

#include <random>

#include "algorithms/frame_correspondence.hpp"
#include "ops/correspondences.hpp"
#include "ops/generate.hpp"

using namespace sm;

TEST_CASE("REC-20: a frame's runs decode to the dense map, and every pixel looks up the vertex the map holds") {
  std::mt19937 rng(7);
  const int w = 37, h = 11;
  std::vector<std::int32_t> map(static_cast<std::size_t>(w) * h);
  for (auto& v : map) v = static_cast<std::int32_t>(rng() % 4) - 1;  // runs of random length, −1 included
  for (std::size_t i = 5; i < 30; ++i) map[i] = 99;
  const algo::FrameCorrespondence f(w, h, map);
  CHECK(f.decode() == map);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) CHECK(f.vertex_at(x, y) == map[static_cast<std::size_t>(y) * w + x]);
  CHECK(f.vertex_at(-1, 0) == -1);
  CHECK(f.vertex_at(w, 0) == -1);
  CHECK(f.visible_vertices() == std::vector<std::uint32_t>{0, 1, 2, 99});
  CHECK_THROWS_AS(algo::FrameCorrespondence(w, h, std::span(map).first(10)), std::invalid_argument);
}

TEST_CASE("REC-20: on a generated scene the cache gives each pixel the vertex of the true instance, compactly") {
  ops::GenerateRequest r;
  r.scene.seed = 3;
  r.scene.target_vertices = 60000;
  r.frames.count = 6;
  r.frames.width = 320;
  r.frames.height = 240;
  auto scene = ops::generate(r);
  REQUIRE(scene.has_value());
  const auto history = ops::scene_document(*scene, r);
  auto built = ops::build_correspondences(history.current());
  REQUIRE_MESSAGE(built.has_value(), (built.has_value() ? "" : built.error().what()));
  const auto& cache = *built->cache;
  REQUIRE(cache.frame_count() == 6);
  REQUIRE(built->frames.size() == 6);

  std::size_t frame = 0, agree = 0, covered = 0, bytes = 0;
  REQUIRE(ops::render_frames(*scene, r.frames, [&](const ops::GeneratedFrame& f) -> Status {
            const auto& c = cache.frame(frame);
            CHECK(c.width() == 320);
            for (int y = 0; y < c.height(); ++y)
              for (int x = 0; x < c.width(); ++x) {
                const std::uint16_t truth = f.instance[static_cast<std::size_t>(y) * 320 + x];
                const std::int32_t v = c.vertex_at(x, y);
                if (truth == 0 || v < 0) continue;
                ++covered;
                agree += static_cast<std::uint16_t>(scene->scene.instance_of_vertex(v) + 1) == truth;
              }
            // Compact: under a quarter of a dense int32 map (measured about a fifth here).
            CHECK(c.bytes() < 320u * 240u * 4u / 4u);
            bytes += c.bytes();
            // decode() agrees with the lookups.
            const auto dense = c.decode();
            for (int y = 0; y < c.height(); y += 7)
              for (int x = 0; x < c.width(); x += 5) CHECK(dense[static_cast<std::size_t>(y) * 320 + x] == c.vertex_at(x, y));
            // Per vertex, the frames: this frame is among those of every vertex it shows.
            for (const auto v : c.visible_vertices()) {
              const auto seeing = cache.frames_seeing(v);
              CHECK(std::binary_search(seeing.begin(), seeing.end(), static_cast<std::uint32_t>(frame)));
            }
            ++frame;
            return {};
          }).ok());
  REQUIRE(covered > 100000);
  MESSAGE("pixels whose cached vertex has the pixel's true instance: ", static_cast<double>(agree) / covered,
          "; bytes a frame ", bytes / 6, " (dense int32: ", 320 * 240 * 4, ")");
  CHECK(static_cast<double>(agree) / covered > 0.99);
}

TEST_CASE("REC-20: a document without frames has an empty cache, and a vertex no frame sees has no frames") {
  ops::GenerateRequest r;
  r.scene.seed = 3;
  r.scene.target_vertices = 20000;
  r.frames.count = 0;
  auto scene = ops::generate(r);
  REQUIRE(scene.has_value());
  const auto history = ops::scene_document(*scene, r);
  auto built = ops::build_correspondences(history.current());
  REQUIRE(built.has_value());
  CHECK(built->cache->frame_count() == 0);
  CHECK(built->cache->frames_seeing(0).empty());
  CHECK(built->cache->frames_seeing(1u << 30).empty());
}
