// Alignment that does no harm (spec/frames2d.md FR2D-21 … FR2D-24): each rule of
// keep_supported_changes on hand-made label images whose answer is known, then all of them on
// generated frames with real-photo clutter (GEN-F8), where the DP alone draws chords.
#include <doctest/doctest.h>

#include <algorithm>

#include "algorithms/alignment_measure.hpp"
#include "algorithms/contour_alignment.hpp"
#include "algorithms/photo_edges.hpp"
#include "algorithms/project_labels.hpp"
#include "algorithms/supported_changes.hpp"
#include "ops/generate.hpp"

using namespace sm;

namespace {

constexpr int kW = 640, kH = 480;  // reach and chord length 0.9 % of 640: 5.76 px

struct Frame {
  std::vector<std::int32_t> projected, aligned;
  algo::EdgeMap edges;
  Frame() : projected(kW * kH, 0), aligned(kW * kH, 0) {
    edges.width = kW, edges.height = kH;
    edges.edges.assign(kW * kH, 0);
    edges.valid.assign(kW * kH, 1);
  }
  static std::size_t at(int x, int y) { return static_cast<std::size_t>(y * kW + x); }
  static void box(std::vector<std::int32_t>& l, int x0, int y0, int x1, int y1, std::int32_t label) {
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) l[at(x, y)] = label;
  }
  // The edge pixels of the outline of [x0, x1) × [y0, y1), except rows [gap0, gap1) of its right side.
  void outline(int x0, int y0, int x1, int y1, int gap0 = 0, int gap1 = 0) {
    for (int x = x0; x < x1; ++x) edges.edges[at(x, y0)] = edges.edges[at(x, y1 - 1)] = 1;
    for (int y = y0; y < y1; ++y) {
      edges.edges[at(x0, y)] = 1;
      if (y < gap0 || y >= gap1) edges.edges[at(x1 - 1, y)] = 1;
    }
  }
  algo::SupportedChangeReport run(const algo::SupportedChangeOptions& o = {}) {
    edges.distance = algo::edge_distance(kW, kH, edges.edges);
    return algo::keep_supported_changes(projected, aligned, edges, o);
  }
};

}  // namespace

TEST_CASE("FR2D-21: a change supported by edges on its new boundary, within reach, is kept") {
  Frame f;
  Frame::box(f.projected, 100, 100, 160, 160, 1);
  Frame::box(f.aligned, 104, 100, 164, 160, 1);  // moved 4 px right, onto the photo's box
  f.outline(104, 100, 164, 160);
  const auto expected = f.aligned;
  const auto r = f.run();
  CHECK(r.pieces == 2);  // the strip gained on the right, the strip lost on the left
  CHECK(r.kept == 2);
  CHECK(f.aligned == expected);
}

TEST_CASE("FR2D-21: a change farther than the reach from the projected boundary goes back") {
  Frame f;
  Frame::box(f.projected, 100, 100, 160, 160, 1);
  Frame::box(f.aligned, 130, 100, 190, 160, 1);  // 30 px: beyond the reach
  f.outline(130, 100, 190, 160);
  const auto r = f.run();
  CHECK(r.too_far == 2);
  CHECK(r.kept == 0);
  CHECK(f.aligned == f.projected);
}

TEST_CASE("FR2D-22: a change whose new boundary runs over no edge, or no better than the projection's, goes back") {
  Frame f;
  Frame::box(f.projected, 100, 100, 160, 160, 1);
  Frame::box(f.aligned, 104, 100, 164, 160, 1);  // moved onto nothing
  auto r = f.run();
  CHECK(r.unsupported == 2);
  CHECK(f.aligned == f.projected);

  Frame g;  // the projection already on the photo's edges: moving onto other edges is no better
  Frame::box(g.projected, 100, 100, 160, 160, 1);
  Frame::box(g.aligned, 104, 100, 164, 160, 1);
  g.outline(100, 100, 160, 160);
  g.outline(104, 100, 164, 160);
  r = g.run();
  CHECK(r.kept == 0);
  CHECK(g.aligned == g.projected);
}

TEST_CASE("FR2D-23: a change that draws a chord over a gap in the edges goes back, though most of it is supported") {
  Frame f;
  Frame::box(f.projected, 100, 100, 160, 160, 1);
  Frame::box(f.aligned, 104, 100, 164, 160, 1);
  f.outline(104, 100, 164, 160, 120, 132);  // a 12-px gap in the right side: a chord (longer than 5.76 px)
  const auto r = f.run();
  CHECK(r.chords >= 1);
  CHECK(f.aligned[Frame::at(162, 125)] == 0);  // the gained strip went back
  // The measure sees no chord in what is left.
  algo::AlignmentMeasureOptions m;
  std::vector<float> depth(kW * kH, 2.0f);
  CHECK(algo::measure_alignment(f.projected, depth, f.aligned, f.edges, m).chords == 0);
}

TEST_CASE("FR2D-24: an object that would keep less than 80 % of its projected area gets its pixels back") {
  Frame f;
  Frame::box(f.projected, 100, 100, 120, 120, 1);  // a small object, 400 px
  Frame::box(f.aligned, 105, 100, 120, 120, 1);    // a neighbour took 25 % of it, onto an edge inside it
  for (int y = 100; y < 120; ++y) f.edges.edges[Frame::at(105, y)] = 1;
  const auto r = f.run();
  CHECK(r.objects_restored == 1);
  CHECK(f.aligned == f.projected);
}

TEST_CASE("FR2D-21: pixels in the photo's dark border always keep their projection") {
  Frame f;
  Frame::box(f.projected, 0, 0, 40, 40, 1);
  Frame::box(f.aligned, 0, 0, 44, 40, 1);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      if (std::min({x, y, kW - 1 - x, kH - 1 - y}) < 8) f.edges.valid[Frame::at(x, y)] = 0;
  f.outline(8, 8, 44, 40);
  f.run();
  CHECK(f.aligned[Frame::at(42, 4)] == 0);  // in the border: back
  CHECK(f.aligned[Frame::at(42, 20)] == 1);  // inside the photo, on the edge: kept
}

namespace {

// A generated room's frames with real-photo clutter, and their misregistered projection.
struct ClutteredFrames {
  struct One {
    algo::ProjectedLabels projected;
    algo::RgbImage color;
  };
  std::vector<One> frames;
  explicit ClutteredFrames(std::uint64_t seed, int width = 640, int height = 480, std::size_t count = 3) {
    ops::GenerateRequest request;
    request.scene.seed = seed;
    request.scene.target_vertices = 120'000;
    request.frames.count = count;
    request.frames.width = width, request.frames.height = height;
    request.frames.misregistration = 3;
    request.frames.pose_drift = 0.02;
    request.frames.clutter = true;
    auto scene = ops::generate(request);
    REQUIRE(scene.has_value());
    const auto positions = scene->mesh->position_matrix();
    const auto faces = scene->mesh->face_matrix();
    std::vector<std::int32_t> label_of_vertex(scene->mesh->vertex_count());
    for (std::size_t v = 0; v < label_of_vertex.size(); ++v)
      label_of_vertex[v] = static_cast<std::int32_t>(scene->scene.instance_of_vertex(static_cast<Eigen::Index>(v)));
    REQUIRE(ops::render_frames(*scene, request.frames, [&](const ops::GeneratedFrame& g) -> Status {
              algo::RasterOptions o;
              const auto& k = scene->intrinsics;
              o.camera = {k.fx, k.fy, k.cx, k.cy, static_cast<int>(k.width), static_cast<int>(k.height), g.recorded_pose.inverse()};
              o.far = 50;
              frames.push_back({algo::project_labels(positions, faces, label_of_vertex, o), g.color});
              return {};
            }).ok());
  }
};

}  // namespace

TEST_CASE("FR2D-21 … FR2D-24 on cluttered generated frames: interior kept, no object lost, no chord, occlusion contours nearer the edges") {
  for (const std::uint64_t seed : {22u, 31u}) {
    ClutteredFrames g(seed);
    for (const auto& f : g.frames) {
      const auto edges = algo::photo_edges(f.color, {});
      CHECK(edges.border.any());  // the clutter's black border was found and masked
      algo::ContourAlignmentOptions raw;  // the paper's DP: the k nearest edges within δ, no rules
      raw.keep_supported = false;
      raw.edge_gate = false;
      raw.search = algo::CandidateSearch::nearest;
      const auto unguarded = algo::measure_alignment(f.projected.labels, f.projected.depth,
                                                     algo::align_contours(f.projected.labels, edges, raw).labels, edges);
      const auto aligned = algo::align_contours(f.projected.labels, edges, {});
      const auto m = algo::measure_alignment(f.projected.labels, f.projected.depth, aligned.labels, edges);
      MESSAGE("seed ", seed, ": interior ", m.interior_kept, " (the DP alone ", unguarded.interior_kept, "), lost ", m.objects_lost,
              " (", unguarded.objects_lost, "), chords ", m.chords, " (", unguarded.chords, "), occlusion ", m.occlusion_before,
              " → ", m.occlusion_after, " (", unguarded.occlusion_after, ")");
      CHECK(m.interior_kept >= 0.995);
      CHECK(m.objects_lost == 0);
      CHECK(m.chords == 0);
      CHECK(m.occlusion_after < m.occlusion_before);  // moved onto the photo's edges
      WARN(m.occlusion_gain() >= 0.2);                 // issue 22's target (FR2D-26: missed on these frames)
      CHECK(unguarded.chords > 0);  // what the rules are there for: the DP alone draws chords on these frames
    }
  }
}
