// app_bench: the desktop app under Xvfb + llvmpipe on a generated scene (1.5M vertices; --quick:
// 200k): start and open, redraw while navigating (coarse level) and still (full detail), and
// the view's update after a merge, and the stroke preview's update per mouse event while dragging.
// Targets from issue 9: ≤ 2 s, ≤ 100 ms, ≤ 50 ms; issue 25: preview ≤ 16 ms. Every figure
// is the median over several launches; the baseline is the app started without a document.
// Usage: app_bench [--quick] [--keep DIR]   (DIR keeps the generated scene between runs)
#include <algorithm>
#include <chrono>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "tests/app/virtual_display.hpp"
#include "tests/bench/bench_report.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;
using namespace std::chrono_literals;

int main(int argc, char** argv) {
  const bool quick = bench::quick_mode(argc, argv);
  std::string keep;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], "--keep") == 0) keep = argv[i + 1];
  testing::TempDir temp;
  const std::filesystem::path dir = keep.empty() ? temp.path() : std::filesystem::path(keep);
  const std::string vertices = quick ? "200000" : "1500000";
  const auto doc = dir / "scene.smk";
  if (!std::filesystem::exists(doc)) {
    std::filesystem::create_directories(dir);
    std::printf("generating a %s-vertex scene in %s …\n", vertices.c_str(), dir.c_str());
    auto g = testing::run_command(SM_CLI_PATH, {"--quiet", "generate", "--seed", "2", "--vertices", vertices, "--frames", "2",
                                                "-o", dir.string()});
    if (g.exit_code != 0) return std::fprintf(stderr, "generate failed: %s\n", g.err.c_str()), 1;
    auto s = testing::run_command(SM_CLI_PATH, {"--quiet", "segment", doc.string()});
    if (s.exit_code != 0) return std::fprintf(stderr, "segment failed: %s\n", s.err.c_str()), 1;
    // The segmentation is in the journal until saved; each launch copies the file alone.
    auto f = testing::run_command(SM_CLI_PATH, {"--quiet", "save", doc.string()});
    if (f.exit_code != 0) return std::fprintf(stderr, "save failed: %s\n", f.err.c_str()), 1;
  }
  testing::VirtualDisplay display;
  // One launch of the app in bench mode; its "metric value unit" lines (empty map: it failed).
  const auto launch_app = [&](const std::vector<std::string>& document) {
    const auto out = dir / "bench.txt";
    std::filesystem::remove(out);
    const auto launch = std::chrono::duration_cast<std::chrono::nanoseconds>(
                            std::chrono::steady_clock::now().time_since_epoch()).count();
    std::vector<std::string> args = document;
    args.insert(args.end(), {"--bench", out.string(), "--bench-launch", std::to_string(launch)});
    testing::Child app(SM_APP_PATH, args, testing::gui_environment(display), dir / "bench.log");
    const auto outcome = app.wait(180s);
    std::map<std::string, double> m;
    if (outcome.exit_code != 0) {
      std::fprintf(stderr, "scenemark-app --bench failed:\n%s\n", outcome.err.c_str());
      return m;
    }
    std::ifstream in(out);
    for (std::string line; std::getline(in, line);) {
      std::istringstream row(line);
      std::string name;
      double value = 0;
      if (row >> name >> value) m[name] = value;
    }
    return m;
  };
  // Launches vary (page cache, the other sessions on the machine): medians of several, and the
  // app started without a document in between (the baseline: window, GL context, first frame).
  const int launches = quick ? 3 : 5;
  std::map<std::string, std::vector<double>> runs, baseline_runs;
  // Each launch opens a fresh copy: the bench's merge is journaled, and a journal growing from
  // launch to launch would make every open replay more.
  const auto copy = dir / "bench-copy.smk";
  for (int i = 0; i < launches; ++i) {
    std::filesystem::remove(copy.string() + ".journal");
    std::filesystem::copy_file(doc, copy, std::filesystem::copy_options::overwrite_existing);
    auto m = launch_app({copy.string()});
    if (m.empty()) return 1;
    for (const auto& [k, v] : m) runs[k].push_back(v);
    auto b = launch_app({});
    if (b.empty()) return 1;
    baseline_runs["start_open"].push_back(b["start_open"]);
  }
  const auto median_of = [](std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  std::map<std::string, double> m;
  for (const auto& [k, v] : runs) m[k] = median_of(v);
  std::printf("start_open of each launch:");
  for (double v : runs["start_open"]) std::printf(" %.3f", v);
  std::printf(" s\n");
  const std::string scale = quick ? "200k" : "1500k";
  bench::Report report("app");
  report.figure("vertices_" + scale, m["vertices"], "count");
  report.figure("coarse_faces_" + scale, m["coarse_faces"], "count");
  report.figure("start_open_" + scale, m["start_open"], "s", 2.0);
  report.figure("baseline_start_without_document", median_of(baseline_runs["start_open"]), "s");
  report.figure("open_in_app_" + scale, m["open"], "s");
  report.figure("open_waiting_for_worker_" + scale, m["open_wait"], "s");
  report.figure("redraw_moving_" + scale, m["redraw_moving"] * 1e3, "ms", 100.0);
  report.figure("redraw_moving_max_" + scale, m["redraw_moving_max"] * 1e3, "ms");
  report.figure("redraw_still_" + scale, m["redraw_still"] * 1e3, "ms");
  // APP-35: a preview that touched nothing was not measured.
  if (m["stroke_preview_regions"] < 2) {
    std::printf("STROKE PREVIEW NOT MEASURED: the stroke across the view touched fewer than two regions\n");
    return 1;
  }
  report.figure("stroke_preview_update_" + scale, m["stroke_preview_update"] * 1e3, "ms", 16.0);
  report.figure("stroke_preview_update_max_" + scale, m["stroke_preview_update_max"] * 1e3, "ms");
  report.figure("stroke_preview_regions_" + scale, m["stroke_preview_regions"], "count");
  // The update and the coarse redraw it triggers (the redraw is the renderer's: redraw_moving).
  report.figure("stroke_preview_frame_" + scale, m["stroke_preview_frame"] * 1e3, "ms");
  // A merge that did not happen must not read as a fast one.
  if (!runs.contains("merge_view_total") || m["merge_recoloured_vertices"] == 0) {
    std::printf("MERGE NOT MEASURED: the app reported no merge (no region changed colour)\n");
    return 1;
  }
  report.figure("merge_command_" + scale, m["merge_command"] * 1e3, "ms");
  report.figure("merge_view_update_" + scale, m["merge_view_update"] * 1e3, "ms");
  report.figure("merge_view_draw_" + scale, m["merge_view_draw"] * 1e3, "ms");
  report.figure("merge_view_total_" + scale, m["merge_view_total"] * 1e3, "ms", 50.0);
  report.figure("merge_recoloured_vertices_" + scale, m["merge_recoloured_vertices"], "count");
  return 0;
}
