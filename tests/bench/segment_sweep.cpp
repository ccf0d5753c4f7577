// The sweep behind spec/segmentation.md's segmentation defaults (SEG-9, SEG-19, SEG-37): one
// segmentation configuration per run, on the real scan scene0000_00 (void-aware truth, SEG-35)
// or on a generated room, printing supervertex and region counts, both OCEs (tolerance 0, and 1 on
// generated rooms), merged-object regions, the crossing share (SEG-36) and seconds.
//   segment_sweep [--scene real|SEED] [--vertices N] [--pushed] [--noise M]
//                 [--mode scan|paper|scannet] [--k K] [--scale S] [--smoothing S] [--color-weight C]
//                 [--gamma G] [--color-sigma S] [--normal-sigma S] [--kappa K] [--no-regions]
// Unset options keep ops::SegmentRequest's defaults.

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <cmath>
#include <string>

#include "algorithms/graph_segmentation.hpp"
#include "algorithms/mrf_grouping.hpp"
#include "algorithms/oce.hpp"
#include "algorithms/scene_generator.hpp"
#include "algorithms/segmentation_quality.hpp"
#include "ops/segment.hpp"
#include "tests/support/real_scan.hpp"

using namespace sm;
using Colors = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 3, Eigen::RowMajor>;

namespace {
double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
}  // namespace

int main(int argc, char** argv) {
  std::string scene = "real";
  std::size_t vertices = 200'000;
  bool pushed = false;
  double noise = 0.001;
  ops::SegmentRequest request;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--scene") scene = value();
    else if (a == "--vertices") vertices = std::strtoull(value(), nullptr, 10);
    else if (a == "--pushed") pushed = true;
    else if (a == "--noise") noise = std::atof(value());
    else if (a == "--mode") {  // first: it resets every option to the mode's
      const auto mode = ops::segment_mode(value());
      if (!mode) {
        std::fprintf(stderr, "--mode: scan, paper or scannet\n");
        return 2;
      }
      request = ops::SegmentRequest::of(*mode);
    }
    else if (a == "--k") request.graph.k = std::atof(value());
    else if (a == "--scale") request.graph.weight_scale = std::atof(value());
    else if (a == "--smoothing") request.graph.smoothing = std::atof(value());
    else if (a == "--color-weight") request.graph.color_weight = std::atof(value());
    else if (a == "--reference-edge") request.graph.reference_edge_length = std::atof(value());
    else if (a == "--convex") request.graph.convex_squaring = true;
    else if (a == "--gamma") request.mrf.gamma = std::atof(value());
    else if (a == "--color-sigma") request.mrf.color_sigma = std::atof(value());
    else if (a == "--normal-sigma") request.mrf.normal_sigma = std::atof(value());
    else if (a == "--kappa") request.mrf.prior_strength = std::atof(value());
    else if (a == "--contrast") request.mrf.contrast_sigma = std::atof(value());
    else if (a == "--no-size") request.mrf.size_weighted = false;
    else if (a == "--no-boundary") request.mrf.boundary_weighted = false;
    else if (a == "--no-regions") request.group_regions = false;
    else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }
  if (auto problem = request.validate(); !problem.empty()) {
    std::fprintf(stderr, "%s\n", problem.c_str());
    return 2;
  }

  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> positions;
  Eigen::Matrix<std::uint32_t, Eigen::Dynamic, 3, Eigen::RowMajor> faces;
  Colors colors;
  std::vector<std::int32_t> truth;
  std::vector<std::string> names;
  if (scene == "real") {
    const auto scan = testing::load_scene0000_00();
    if (!scan) {
      std::printf("no ../shared/data\n");
      return 0;
    }
    positions = scan->mesh->position_matrix();
    faces = scan->mesh->face_matrix();
    colors = Eigen::Map<const Colors>(scan->mesh->colors()[0].data(), static_cast<Eigen::Index>(scan->mesh->vertex_count()), 3);
    truth = scan->truth;
    names = scan->name;
  } else {
    algo::SceneOptions o;
    o.seed = std::strtoull(scene.c_str(), nullptr, 10);
    o.target_vertices = vertices;
    o.position_noise = noise;
    o.pushed_together = pushed;
    auto room = algo::generate_scene(o);
    positions = std::move(room.positions);
    faces = std::move(room.faces);
    colors = std::move(room.colors);
    truth.assign(room.instance_of_vertex.data(), room.instance_of_vertex.data() + room.instance_of_vertex.size());
    for (const auto& i : room.instances) names.push_back(i.category);
  }
  double t = now();
  const auto g = algo::graph_segmentation(positions, faces, colors, request.graph);
  const double graph_s = now() - t;
  t = now();
  std::vector<std::uint32_t> region(g.supervertex_count);
  std::uint32_t regions = g.supervertex_count;
  if (request.group_regions) {
    const auto r = algo::mrf_grouping(faces, g.normals, colors, g.supervertex, g.supervertex_count, request.mrf);
    region = r.region;
    regions = r.region_count;
  } else {
    for (std::uint32_t s = 0; s < regions; ++s) region[s] = s;
  }
  const double mrf_s = now() - t;
  {  // the scan's colour and normal noise: median over supervertices of the within-supervertex σ
    const std::size_t S = g.supervertex_count;
    std::vector<double> n(S), sc(S * 3), qc(S * 3), sn(S * 3);
    for (std::size_t v = 0; v < truth.size(); ++v) {
      const auto s2 = g.supervertex[v];
      n[s2] += 1;
      for (int k = 0; k < 3; ++k) {
        const double x = colors(static_cast<Eigen::Index>(v), k) / 255.0;
        sc[3 * s2 + k] += x, qc[3 * s2 + k] += x * x, sn[3 * s2 + k] += g.normals(static_cast<Eigen::Index>(v), k);
      }
    }
    std::vector<double> cs, ns;
    for (std::size_t s2 = 0; s2 < S; ++s2) {
      if (n[s2] < 10) continue;
      double var = 0, len = 0;
      for (int k = 0; k < 3; ++k) {
        const double m = sc[3 * s2 + k] / n[s2];
        var += qc[3 * s2 + k] / n[s2] - m * m;
        len += (sn[3 * s2 + k] / n[s2]) * (sn[3 * s2 + k] / n[s2]);
      }
      cs.push_back(std::sqrt(std::max(var, 0.0) / 3));
      ns.push_back(std::sqrt(std::max(0.0, 1 - std::sqrt(len))));
    }
    std::sort(cs.begin(), cs.end());
    std::sort(ns.begin(), ns.end());
    if (!cs.empty()) std::printf("colour σ within supervertices: median %.4f; normal spread median %.4f\n", cs[cs.size() / 2], ns[ns.size() / 2]);
  }
  const auto q = algo::segmentation_figures(truth, g.supervertex, region);
  std::printf("mean edge %.4f m, k used %g\n", g.stats.mean_edge_length, g.stats.k_used);
  std::printf("%s | %zu V: %u SV (1 per %.0f), %u regions | OCE SV %.3f regions %.3f", request.describe().c_str(),
              truth.size(), g.supervertex_count, static_cast<double>(truth.size()) / g.supervertex_count, regions,
              q.supervertex_oce, q.region_oce);
  if (scene != "real") {
    const std::span<const std::array<std::uint32_t, 3>> f(reinterpret_cast<const std::array<std::uint32_t, 3>*>(faces.data()),
                                                          static_cast<std::size_t>(faces.rows()));
    const auto t1 = algo::without_label_boundaries(truth, f, 1);
    std::vector<std::uint32_t> rv(g.supervertex.size());
    for (std::size_t v = 0; v < rv.size(); ++v) rv[v] = region[g.supervertex[v]];
    std::printf(" (r1: SV %.3f regions %.3f)", algo::oce(t1, g.supervertex).oce, algo::oce(t1, rv).oce);
  }
  std::printf(" | merged %zu | crossing %.2f %% | %.2f + %.2f s\n", q.merged_regions.size(), 100.0 * q.crossing_share, graph_s,
              mrf_s);
  for (const auto& m : q.merged_regions) {
    std::printf("   region %u:", m.segment);
    for (std::size_t k = 0; k < m.objects.size(); ++k)
      std::printf(" %s#%d (%zu of %zu)", names[static_cast<std::size_t>(m.objects[k])].c_str(), m.objects[k], m.inside[k], m.size[k]);
    std::printf(" (+%zu void)\n", m.void_vertices);
  }
  return 0;
}
