// Interactive refinement (issue "Interactive refinement and annotation") on a generated
// 1.5M-vertex document, segmented by the real pipeline. Median of 9 runs each, every edit undone
// before the next:
//   merge_1500k            merge two regions of median size (History::edit: build, apply, record) target 5 ms
//   merge_two_largest_1500k  the same for the two regions of most supervertices        target 5 ms
//   extract_1500k          extract 10 supervertices of the largest region              target 5 ms
//   split_500sv_1500k      split a region of 500 supervertices between two far ends    target 50 ms
//   pick_screen_100_1500k  the vertices under a 100-point screen stroke (iso, 1280×960) target 30 ms
//   baseline_render_iso_1500k  rasterizing the whole view once (what a full pick would cost)
//   pick_points_100_1500k  the nearest vertices of a 100-point 3D stroke
// and the simulated annotator's command counts on three generated scenes (500k vertices).
// `--quick`: 200k vertices, 3 runs, one effort scene.

#include <cstdio>

#include "algorithms/mrf_grouping.hpp"
#include "algorithms/rasterize.hpp"
#include "ops/effort.hpp"
#include "ops/generate.hpp"
#include "ops/refine.hpp"
#include "ops/segment.hpp"
#include "ops/stroke.hpp"
#include "tests/bench/bench_report.hpp"
#include "tests/support/scenes.hpp"

using namespace sm;

namespace {

struct Scene {
  ops::GenerateRequest request;
  ops::GeneratedScene generated;
};

Scene make_scene(std::uint64_t seed, std::size_t vertices) {
  Scene s;
  s.request.scene.seed = seed;
  s.request.scene.target_vertices = vertices;
  s.request.scene.position_noise = 0.001;
  s.request.frames.count = 0;
  auto g = ops::generate(s.request);
  SM_ASSERT(g.has_value(), "generate");
  s.generated = std::move(*g);
  return s;
}

void segment(ops::History& h, bool regions) {
  auto done = h.edit(testing::meta("Segment"), [&](ops::ChangeBuilder& b) -> Status {
    ops::SegmentRequest request;
    request.group_regions = regions;
    auto r = ops::segment(b, request);
    return r ? Status{} : Status{r.error()};
  });
  SM_ASSERT(done.has_value(), "segment");
}

// Median seconds of `edit` over `runs` runs, each undone afterwards.
double edit_seconds(ops::History& h, int runs, const std::function<Status(ops::ChangeBuilder&)>& edit) {
  return bench::median_seconds(runs, [&] {
    auto done = h.edit(testing::meta("bench"), edit);
    SM_ASSERT(done.has_value() && *done, "edit");
  });
}
}  // namespace

int main(int argc, char** argv) {
  const bool quick = bench::quick_mode(argc, argv);
  const int runs = quick ? 3 : 9;
  const std::size_t target = quick ? 200'000 : 1'500'000;
  const std::string tag = quick ? "200k" : "1500k";
  std::printf("generating and segmenting a %zu-vertex room ...\n", target);
  const Scene scene = make_scene(1, target);
  bench::Report report("refine");

  ops::History h = ops::scene_document(scene.generated, scene.request);
  segment(h, true);
  const auto& doc = h.current();
  const auto ids = doc.region_ids_sorted();
  std::printf("%zu vertices, %zu supervertices, %zu regions\n", doc.mesh().vertex_count(), doc.supervertex_count(),
              doc.region_count());

  // Merge: two regions of typical size (the median pair), each merge undone.
  {
    std::vector<model::RegionId> by_size = ids;
    std::sort(by_size.begin(), by_size.end(),
              [&](auto a, auto b) { return doc.region(a)->supervertices.size() < doc.region(b)->supervertices.size(); });
    auto merge_figure = [&](const std::string& name, model::RegionId a, model::RegionId b) {
      std::vector<double> t;
      for (int i = 0; i < runs; ++i) {
        t.push_back(edit_seconds(h, 1, [&](ops::ChangeBuilder& builder) -> Status {
          auto r = ops::merge_regions(builder, std::vector{a, b});
          return r ? Status{} : Status{r.error()};
        }));
        SM_ASSERT(h.undo(testing::meta("undo")).has_value(), "undo");
      }
      std::sort(t.begin(), t.end());
      report.figure(name, t[t.size() / 2] * 1e3, "ms", 5.0);
    };
    merge_figure("merge_" + tag, by_size[by_size.size() / 2], by_size[by_size.size() / 2 + 1]);
    merge_figure("merge_two_largest_" + tag, by_size[by_size.size() - 1], by_size[by_size.size() - 2]);
  }
  // Extract: 10 supervertices of the largest region.
  {
    model::RegionId largest = ids[0];
    for (auto id : ids)
      if (h.current().region(id)->supervertices.size() > h.current().region(largest)->supervertices.size()) largest = id;
    std::vector<model::SupervertexIndex> members(h.current().region(largest)->supervertices.begin(),
                                                 h.current().region(largest)->supervertices.end());
    std::sort(members.begin(), members.end());
    members.resize(std::min<std::size_t>(10, members.size() - 1));
    std::vector<double> t;
    for (int i = 0; i < runs; ++i) {
      t.push_back(edit_seconds(h, 1, [&](ops::ChangeBuilder& builder) -> Status {
        auto r = ops::extract_supervertices(builder, members);
        return r ? Status{} : Status{r.error()};
      }));
      SM_ASSERT(h.undo(testing::meta("undo")).has_value(), "undo");
    }
    std::sort(t.begin(), t.end());
    report.figure("extract_" + tag, t[t.size() / 2] * 1e3, "ms", 5.0);
  }
  // Pick: a 100-point horizontal screen stroke across the middle of the iso view.
  {
    ops::ScreenStroke stroke{ops::RenderView{}, 1280, 960, {}};
    for (int k = 0; k < 100; ++k) stroke.points.emplace_back(440.0f + 4.0f * k, 480.0f + 0.5f * k);
    std::size_t picked = 0;
    const double t = bench::median_seconds(runs, [&] {
      auto v = ops::stroke_vertices(h.current(), ops::Stroke{stroke});
      SM_ASSERT(v.has_value(), "pick");
      picked = v->size();
    });
    report.figure("pick_screen_100_" + tag, t * 1e3, "ms", 30.0);
    auto camera = ops::view_camera(h.current(), stroke.view, 1280, 960);
    algo::RasterOptions options;
    options.camera = camera->camera;
    options.far = 1e4;
    options.cull_back_faces = true;
    const auto& mesh = h.current().mesh();
    const double full = bench::median_seconds(runs, [&] { (void)algo::rasterize(mesh.position_matrix(), mesh.face_matrix(), options); });
    report.figure("baseline_render_iso_" + tag, full * 1e3, "ms");
    (void)picked;
    ops::PointStroke points;
    const auto p = mesh.positions();
    for (int k = 0; k < 100; ++k) points.points.push_back(p[(static_cast<std::size_t>(k) * 7919) % p.size()]);
    const double tp = bench::median_seconds(runs, [&] { SM_ASSERT(ops::stroke_vertices(h.current(), ops::Stroke{points}).has_value(), "points"); });
    report.figure("pick_points_100_" + tag, tp * 1e3, "ms");
  }
  // Split: a connected region of 500 supervertices — grown breadth-first over the supervertex
  // graph from the room's middle, merged from a one-region-per-supervertex segmentation — between
  // its first and its last supervertex reached (the farthest apart in the graph).
  {
    ops::History fine = ops::scene_document(scene.generated, scene.request);
    segment(fine, false);
    const auto& d = fine.current();
    const auto& mesh = d.mesh();
    const auto sv = d.segmentation()->supervertex_of_vertex();
    const auto graph = algo::supervertex_adjacency(mesh.face_matrix(), sv, static_cast<std::uint32_t>(d.supervertex_count()));
    std::vector<model::SupervertexIndex> order{sv[mesh.vertex_count() / 2]};
    std::vector<std::uint8_t> seen(d.supervertex_count(), 0);
    seen[order[0]] = 1;
    for (std::size_t k = 0; k < order.size() && order.size() < 500; ++k)
      for (std::uint32_t e = graph.offsets[order[k]]; e < graph.offsets[order[k] + 1] && order.size() < 500; ++e)
        if (!seen[graph.neighbour[e]]) {
          seen[graph.neighbour[e]] = 1;
          order.push_back(graph.neighbour[e]);
        }
    std::vector<model::RegionId> regions;
    for (auto s : order) regions.push_back(d.region_of(s));
    SM_ASSERT(fine.edit(testing::meta("merge 500"), [&](ops::ChangeBuilder& b) -> Status {
                    auto r = ops::merge_regions(b, regions);
                    return r ? Status{} : Status{r.error()};
                  }).has_value(),
              "merge 500");
    const auto ends = std::pair{order.begin(), order.end() - 1};
    std::vector<double> t;
    std::size_t parts = 0;
    for (int i = 0; i < runs; ++i) {
      t.push_back(edit_seconds(fine, 1, [&](ops::ChangeBuilder& b) -> Status {
        auto r = ops::split_region(b, {*ends.first, *ends.second});
        if (!r) return r.error();
        parts = r->created.size() + 1;
        return {};
      }));
      SM_ASSERT(fine.undo(testing::meta("undo")).has_value(), "undo");
    }
    std::sort(t.begin(), t.end());
    report.figure("split_500sv_" + tag, t[t.size() / 2] * 1e3, "ms", 50.0);
    report.figure("split_500sv_" + tag + "_parts", static_cast<double>(parts), "count");
  }

  // Effort on generated scenes.
  const int scenes = quick ? 1 : 3;
  for (int seed = 1; seed <= scenes; ++seed) {
    const Scene e = make_scene(static_cast<std::uint64_t>(seed) + 10, quick ? 100'000 : 500'000);
    ops::History eh = ops::scene_document(e.generated, e.request);
    segment(eh, true);
    const auto truth = ops::ground_truth_document(e.generated, e.request);
    ops::EffortReport r;
    const double t = bench::median_seconds(1, [&] {
      auto x = ops::simulate_annotation(eh.current(), truth.current());
      SM_ASSERT(x.has_value(), "effort");
      r = *x;
    });
    const std::string s = "effort_seed" + std::to_string(seed + 10) + "_";
    report.figure(s + "objects", static_cast<double>(r.objects), "count");
    report.figure(s + "regions_before", static_cast<double>(r.regions_before), "count");
    report.figure(s + "commands", static_cast<double>(r.commands()), "count");
    report.figure(s + "splits", static_cast<double>(r.splits), "count");
    report.figure(s + "extracts", static_cast<double>(r.extracts), "count");
    report.figure(s + "merges", static_cast<double>(r.merges), "count");
    report.figure(s + "labellings", static_cast<double>(r.labellings + r.label_creations), "count");
    report.figure(s + "oce_before", r.oce_before, "");
    report.figure(s + "oce_after", r.oce_after, "");
    report.figure(s + "seconds", t, "s");
  }
  return 0;
}
