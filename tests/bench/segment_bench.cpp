// Automatic 3D segmentation (issue "Automatic 3D segmentation"): graph segmentation of a
// 1.5M-vertex generated room (paper mode, the defaults) and MRF grouping of its supervertices.
// Median of 5 runs each:
//   graph_1500k_{normals,edges,sort,union_find,small_merge}  the phases (GraphSegmentationStats)
//   graph_1500k_wall                 the whole graph segmentation            target 0.5 s
//   graph_1500k_cpu                  its CPU seconds, all threads (wall on a shared machine waits)
//   read_ply_1500k                   format::read_mesh of the same mesh written as binary PLY
//   graph_1500k_with_read            read + graph segmentation               target 0.7 s
//   mrf_1500k_wall                   supervertex graph + features + grouping target 0.5 s
//   graph_1500k_peak_rss_ratio       peak RSS growth during graph segmentation / mesh bytes, target 1.5
//   baseline_std_sort_edges          std::sort of as many 64-bit keys as the graph has edges
//   oce_1500k_{supervertices,regions}_r{0,1}  OCE per stage, exact and boundary tolerance 1
//   graph_3500k_*, mrf_3500k_*       a 3.5M-vertex room: growth per vertex against 1.5M, target 1.2
// plus supervertex and region counts, the scannet mode on the same mesh, and, when
// ../shared/data is present, the default and scannet modes on scannet/scene0000_00 against its
// annotation (void-aware, SEG-35): supervertex and region OCE, merged-object regions (target ≤ 3),
// crossing share (target ≤ 3 %), seconds (SEG-36). `--quick`: 200k vertices, 1 run.

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "algorithms/graph_segmentation.hpp"
#include "algorithms/mrf_grouping.hpp"
#include "algorithms/oce.hpp"
#include "algorithms/scene_generator.hpp"
#include "algorithms/segmentation_quality.hpp"
#include "format/mesh_io.hpp"
#include "model/mesh.hpp"
#include "ops/segment.hpp"
#include "tests/support/real_scan.hpp"
#include "tests/bench/bench_report.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;
using Positions = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Faces = Eigen::Matrix<std::uint32_t, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Colors = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 3, Eigen::RowMajor>;

namespace {

// kB of a /proc/self/status field (VmRSS, VmHWM).
long status_kb(const char* field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string key = std::string(field) + ":";
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0) return std::atol(line.c_str() + key.size());
  return -1;
}
// Resets VmHWM to the current RSS (Linux ≥ 4.0); false when the kernel refuses.
bool reset_peak_rss() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
  return static_cast<bool>(out);
}

// User + system seconds of the whole process (all threads): on a shared machine, wall time
// includes waiting for a core, this does not.
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

template <typename T>
double median(std::vector<T> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = bench::quick_mode(argc, argv);
  const int runs = quick ? 1 : 5;
  const std::size_t target = quick ? 200'000 : 1'500'000;
  const std::string tag = quick ? "200k" : "1500k";

  algo::SceneOptions scene;
  scene.seed = 1;
  scene.target_vertices = target;
  scene.position_noise = 0.001;  // 1 mm: a good reconstruction's roughness
  std::printf("generating a %zu-vertex room ...\n", target);
  const auto room = algo::generate_scene(scene);
  const auto nv = room.positions.rows();
  const auto nf = room.faces.rows();
  const double mesh_bytes = static_cast<double>(nv) * (12 + 3) + static_cast<double>(nf) * 12;
  std::printf("%lld vertices, %lld faces, %.1f MB of mesh arrays\n", static_cast<long long>(nv),
              static_cast<long long>(nf), mesh_bytes / 1e6);

  bench::Report report("segment");
  const auto paper = algo::GraphSegmentationOptions::paper();

  // Peak RSS growth of one graph segmentation (the first, so nothing is cached anywhere).
  double rss_ratio = -1, rss_growth_mb = -1;
  {
    const bool reset = reset_peak_rss();
    const long before = status_kb("VmRSS");
    auto r = algo::graph_segmentation(room.positions, room.faces, paper);
    const long peak = status_kb("VmHWM");
    if (reset && before > 0 && peak > 0) {
      rss_growth_mb = static_cast<double>(peak - before) / 1024.0;
      rss_ratio = static_cast<double>(peak - before) * 1024.0 / mesh_bytes;
    }
  }

  std::vector<double> normals_s, edges_s, sort_s, uf_s, small_s, whole_s, cpu_s;
  algo::GraphSegmentationResult g;
  for (int i = 0; i < runs; ++i) {
    const double cpu0 = cpu_seconds();
    double t = bench::median_seconds(1, [&] { g = algo::graph_segmentation(room.positions, room.faces, paper); });
    cpu_s.push_back(cpu_seconds() - cpu0);
    whole_s.push_back(t);
    normals_s.push_back(g.stats.normals_s);
    edges_s.push_back(g.stats.edges_s);
    sort_s.push_back(g.stats.sort_s);
    uf_s.push_back(g.stats.union_find_s);
    small_s.push_back(g.stats.small_merge_s);
  }
  report.figure("graph_" + tag + "_edges", median(edges_s), "s");
  report.figure("graph_" + tag + "_normals", median(normals_s), "s");
  report.figure("graph_" + tag + "_sort", median(sort_s), "s");
  report.figure("graph_" + tag + "_union_find", median(uf_s), "s");
  report.figure("graph_" + tag + "_small_merge", median(small_s), "s");
  report.figure("graph_" + tag + "_wall", median(whole_s), "s", quick ? std::optional<double>{} : 0.5);
  report.figure("graph_" + tag + "_cpu", median(cpu_s), "s");
  report.figure("graph_" + tag + "_supervertices", g.supervertex_count, "count");
  report.figure("graph_" + tag + "_vertices_per_supervertex", static_cast<double>(nv) / g.supervertex_count, "count");
  if (rss_ratio >= 0) {
    report.figure("graph_" + tag + "_peak_rss_growth", rss_growth_mb, "MiB");
    report.figure("graph_" + tag + "_mesh_bytes", mesh_bytes / (1024.0 * 1024.0), "MiB");
    report.figure("graph_" + tag + "_peak_rss_ratio", rss_ratio, "x", 1.5);
  }

  // The same mesh through a binary PLY file.
  testing::TempDir dir;
  const auto ply = dir.path() / "room.ply";
  {
    model::MeshData data;
    data.positions.resize(static_cast<std::size_t>(nv));
    data.colors.resize(static_cast<std::size_t>(nv));
    data.faces.resize(static_cast<std::size_t>(nf));
    for (Eigen::Index v = 0; v < nv; ++v) {
      data.positions[v] = room.positions.row(v).transpose();
      data.colors[v] = {room.colors(v, 0), room.colors(v, 1), room.colors(v, 2)};
    }
    for (Eigen::Index f = 0; f < nf; ++f) data.faces[f] = {room.faces(f, 0), room.faces(f, 1), room.faces(f, 2)};
    auto mesh = model::Mesh::create(std::move(data));
    SM_ASSERT(mesh.has_value(), "mesh");
    const auto written = format::write_ply(ply, **mesh);
    SM_ASSERT(written.ok(), "write_ply");
  }
  const double read_s = bench::median_seconds(runs, [&] {
    auto m = format::read_mesh(ply);
    SM_ASSERT(m.has_value(), "read_mesh");
  });
  report.figure("read_ply_" + tag, read_s, "s");
  report.figure("graph_" + tag + "_with_read", read_s + median(whole_s), "s", quick ? std::optional<double>{} : 0.7);

  // MRF grouping: adjacency, features and the optimiser, as the segment command runs them.
  algo::MrfGroupingResult m;
  const double mrf_s = bench::median_seconds(runs, [&] {
    m = algo::mrf_grouping(room.faces, g.normals, room.colors, g.supervertex, g.supervertex_count, {});
  });
  report.figure("mrf_" + tag + "_wall", mrf_s, "s", 0.5);
  report.figure("mrf_" + tag + "_regions", m.region_count, "count");
  report.figure("mrf_" + tag + "_supervertices_per_region", static_cast<double>(g.supervertex_count) / m.region_count,
                "count");
  report.figure("mrf_" + tag + "_evaluations", static_cast<double>(m.evaluations), "count");

  // OCE per stage against the generator's truth, exact (R = 0) and with boundary tolerance 1
  // (SEG-34).
  {
    std::vector<std::uint32_t> region_of_vertex(g.supervertex.size());
    for (std::size_t v = 0; v < region_of_vertex.size(); ++v) region_of_vertex[v] = m.region[g.supervertex[v]];
    const std::span<const std::array<std::uint32_t, 3>> faces(
        reinterpret_cast<const std::array<std::uint32_t, 3>*>(room.faces.data()), static_cast<std::size_t>(nf));
    const std::span<const std::int32_t> instances(room.instance_of_vertex.data(), static_cast<std::size_t>(nv));
    for (unsigned rings : {0u, 1u}) {
      const auto truth = algo::without_label_boundaries(instances, faces, rings);
      const std::string r = "_r" + std::to_string(rings);
      report.figure("oce_" + tag + "_supervertices" + r, algo::oce(truth, std::span<const std::uint32_t>(g.supervertex)).oce, "");
      report.figure("oce_" + tag + "_regions" + r, algo::oce(truth, std::span<const std::uint32_t>(region_of_vertex)).oce, "");
    }
  }

  // The default segmentation (scan mode, SEG-39) on the same room: its k follows the mesh's
  // resolution (SEG-37) and its grouping is contrast-sensitive (SEG-38).
  {
    const ops::SegmentRequest defaults;
    algo::GraphSegmentationResult d;
    const double t = bench::median_seconds(runs, [&] { d = algo::graph_segmentation(room.positions, room.faces, room.colors, defaults.graph); });
    algo::MrfGroupingResult dm;
    const double tm = bench::median_seconds(runs, [&] {
      dm = algo::mrf_grouping(room.faces, d.normals, room.colors, d.supervertex, d.supervertex_count, defaults.mrf);
    });
    report.figure("scan_mode_" + tag + "_graph_wall", t, "s", quick ? std::optional<double>{} : 0.5);
    report.figure("scan_mode_" + tag + "_mrf_wall", tm, "s", 0.5);
    report.figure("scan_mode_" + tag + "_supervertices", d.supervertex_count, "count");
    report.figure("scan_mode_" + tag + "_vertices_per_supervertex", static_cast<double>(nv) / d.supervertex_count, "count");
    report.figure("scan_mode_" + tag + "_regions", dm.region_count, "count");
    const std::span<const std::array<std::uint32_t, 3>> faces(
        reinterpret_cast<const std::array<std::uint32_t, 3>*>(room.faces.data()), static_cast<std::size_t>(nf));
    const std::span<const std::int32_t> instances(room.instance_of_vertex.data(), static_cast<std::size_t>(nv));
    for (unsigned rings : {0u, 1u}) {
      const auto q = algo::segmentation_figures(algo::without_label_boundaries(instances, faces, rings), d.supervertex, dm.region);
      const std::string r = "_r" + std::to_string(rings);
      report.figure("scan_mode_" + tag + "_oce_supervertices" + r, q.supervertex_oce, "");
      report.figure("scan_mode_" + tag + "_oce_regions" + r, q.region_oce, "", rings == 1 ? std::optional<double>(q.supervertex_oce) : std::nullopt);
      if (rings == 0) {
        report.figure("scan_mode_" + tag + "_merged_object_regions", static_cast<double>(q.merged_regions.size()), "count", 3.0);
        report.figure("scan_mode_" + tag + "_crossing_share", q.crossing_share, "", 0.03);
      }
    }
  }

  // Baseline: a plain comparison sort of as many 64-bit keys as the graph has edges.
  {
    std::vector<std::uint64_t> keys(g.stats.edges);
    std::mt19937_64 rng(1);
    const double base = bench::median_seconds(runs, [&] {
      for (auto& k : keys) k = rng();
      std::sort(keys.begin(), keys.end());
    });
    report.figure("baseline_std_sort_edges", base, "s");
  }

  // scannet mode on the same mesh (3 directed edges per face).
  {
    const auto scannet = algo::GraphSegmentationOptions::scannet();
    algo::GraphSegmentationResult s;
    const double t = bench::median_seconds(runs, [&] { s = algo::graph_segmentation(room.positions, room.faces, scannet); });
    report.figure("scannet_mode_" + tag + "_wall", t, "s");
    report.figure("scannet_mode_" + tag + "_supervertices", s.supervertex_count, "count");
  }

  // Linear growth: the same pipeline on a 3.5M-vertex room (Segmentator: 9.9 s, 2.8x its 1.5M time).
  if (!quick) {
    algo::SceneOptions big_scene = scene;
    big_scene.target_vertices = 3'500'000;
    const auto big = algo::generate_scene(big_scene);
    algo::GraphSegmentationResult bg;
    const double t = bench::median_seconds(3, [&] { bg = algo::graph_segmentation(big.positions, big.faces, paper); });
    algo::MrfGroupingResult bm;
    const double tm = bench::median_seconds(3, [&] {
      bm = algo::mrf_grouping(big.faces, bg.normals, big.colors, bg.supervertex, bg.supervertex_count, {});
    });
    const double vertex_ratio = static_cast<double>(big.positions.rows()) / static_cast<double>(nv);
    report.figure("graph_3500k_vertices", static_cast<double>(big.positions.rows()), "count");
    report.figure("graph_3500k_wall", t, "s");
    report.figure("graph_3500k_growth_per_vertex_ratio", t / median(whole_s) / vertex_ratio, "x", 1.2);
    report.figure("graph_3500k_supervertices", bg.supervertex_count, "count");
    report.figure("mrf_3500k_wall", tm, "s", 0.5);
    report.figure("mrf_3500k_regions", bm.region_count, "count");
  }

  // The real scan, when present (issue 21): the default segmentation and scannet mode with
  // the figures of SEG-36 against its annotation (unlabelled segments void, SEG-35).
  if (const auto scan = testing::load_scene0000_00()) {
    const auto sv = static_cast<Eigen::Index>(scan->mesh->vertex_count());
    const auto p = scan->mesh->position_matrix();
    const auto f = scan->mesh->face_matrix();
    const Colors c = Eigen::Map<const Colors>(scan->mesh->colors()[0].data(), sv, 3);
    for (const auto segment_mode : {ops::SegmentMode::scan, ops::SegmentMode::paper, ops::SegmentMode::scannet}) {
      const auto request = ops::SegmentRequest::of(segment_mode);
      const bool other = segment_mode != ops::SegmentMode::scan;  // the targets apply to the default only
      const std::string mode = ops::to_string(segment_mode);
      algo::GraphSegmentationResult r;
      const double t = bench::median_seconds(runs, [&] { r = algo::graph_segmentation(p, f, c, request.graph); });
      algo::MrfGroupingResult mr;
      const double tm = bench::median_seconds(runs, [&] {
        mr = algo::mrf_grouping(f, r.normals, c, r.supervertex, r.supervertex_count, request.mrf);
      });
      const auto q = algo::segmentation_figures(scan->truth, r.supervertex, mr.region);
      const std::string key = "scene0000_00_" + mode;
      report.figure(key + "_graph_wall", t, "s");
      report.figure(key + "_mrf_wall", tm, "s");
      report.figure(key + "_supervertices", r.supervertex_count, "count");
      report.figure(key + "_regions", mr.region_count, "count");
      report.figure(key + "_supervertex_oce", q.supervertex_oce, "");
      report.figure(key + "_region_oce", q.region_oce, "", other ? std::optional<double>{} : q.supervertex_oce);
      report.figure(key + "_merged_object_regions", static_cast<double>(q.merged_regions.size()), "count",
                    other ? std::optional<double>{} : 3.0);
      report.figure(key + "_crossing_share", q.crossing_share, "", other ? std::optional<double>{} : 0.03);
      for (const auto& m : q.merged_regions) {
        std::string objects;
        for (const auto o : m.objects) objects += " " + std::to_string(o);
        std::printf("  %s: region %u holds objects%s (+%zu void vertices)\n", mode.c_str(), m.segment, objects.c_str(),
                    m.void_vertices);
      }
    }
  } else {
    std::printf("(no ../shared/data: the real-scan figures are skipped)\n");
  }
  return 0;
}
