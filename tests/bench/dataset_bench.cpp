// The local dataset runner (spec/dataset.md): 20 generated 100k-vertex scenes through import,
// segment, export and render, sequentially (-j 1, the baseline) and with -j 2; the throughput
// ratio against the target of 1.8 on a 2-core machine, and the peak resident set per task.
// --quick: 4 scenes of 20k vertices.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <random>
#include <thread>

#include "dataset/local_runner.hpp"
#include "dataset/plan.hpp"
#include "format/scene_folder.hpp"
#include "tests/bench/bench_report.hpp"

using namespace sm;
namespace fs = std::filesystem;

namespace {

struct Run {
  double wall = 0;
  std::vector<double> task_seconds;
  std::vector<double> peak_mib;
};

Run run(const fs::path& dataset_dir, const fs::path& work, unsigned jobs) {
  dataset::PlanRequest request;
  request.dataset = dataset_dir;
  request.layout = "generated";
  request.work = work;
  auto plan = dataset::make_plan(request);
  if (!plan) {
    std::fprintf(stderr, "plan: %s\n", plan.error().what().c_str());
    std::exit(1);
  }
  dataset::LocalRunOptions options;
  options.jobs = jobs;
  options.executable = SM_CLI_PATH;
  auto report = dataset::run_locally(work, options);
  if (!report || report->failed) {
    std::fprintf(stderr, "run -j %u: %s\n", jobs, report ? "a task failed" : report.error().what().c_str());
    std::exit(1);
  }
  Run r;
  r.wall = report->wall_seconds;
  for (const auto& task : plan->plan.tasks) {
    auto result = format::read_task_result(dataset::result_path(work, task));
    if (!result) continue;
    r.task_seconds.push_back(result->seconds);
    r.peak_mib.push_back(static_cast<double>(result->peak_rss_kib) / 1024.0);
  }
  return r;
}

// The 1-minute load average: on a machine that other work keeps busy, -j 2 has no second core
// to gain, and the ratio says so rather than the runner.
double load_average() {
  double load = 0;
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &load) != 1) load = 0;
    std::fclose(f);
  }
  return load;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = bench::quick_mode(argc, argv);
  const std::size_t scenes = quick ? 4 : 20, vertices = quick ? 20'000 : 100'000;
  std::random_device entropy;
  const fs::path root = fs::temp_directory_path() / ("scenemark-dataset-bench-" + std::to_string(entropy()));
  const fs::path dataset_dir = root / "dataset";
  fs::create_directories(dataset_dir);
  std::printf("generating %zu scenes of %zu vertices in %s\n", scenes, vertices, dataset_dir.c_str());
  for (std::size_t i = 0; i < scenes; ++i) {
    ops::GenerateRequest request;
    request.scene.seed = 100 + i;
    request.scene.target_vertices = vertices;
    request.frames.count = 2;
    request.frames.width = 64;
    request.frames.height = 48;
    auto scene = ops::generate(request);
    if (!scene) return std::fprintf(stderr, "generate: %s\n", scene.error().what().c_str()), 1;
    char name[32];
    std::snprintf(name, sizeof name, "scene_%02zu", i);
    if (auto w = format::write_scene_folder(dataset_dir / name, *scene, request, false); !w)
      return std::fprintf(stderr, "write: %s\n", w.error().what().c_str()), 1;
  }

  const double load_before = load_average();
  const Run sequential = run(dataset_dir, root / "work_j1", 1);
  const Run parallel = run(dataset_dir, root / "work_j2", 2);
  const double load_after = load_average();
  const double speedup = sequential.wall / parallel.wall;

  bench::Report report("dataset");
  const std::string tag = std::to_string(scenes) + "x" + std::to_string(vertices / 1000) + "k";
  report.figure("run_" + tag + "_j1_wall (baseline)", sequential.wall, "s");
  report.figure("run_" + tag + "_j2_wall", parallel.wall, "s");
  report.figure("throughput_j1", static_cast<double>(scenes) / sequential.wall, "scn/s");
  report.figure("throughput_j2", static_cast<double>(scenes) / parallel.wall, "scn/s");
  report.figure("throughput_j2_over_j1", speedup, "x", 1.8, "higher");
  report.figure("task_median_j1", median(sequential.task_seconds), "s");
  report.figure("task_median_j2", median(parallel.task_seconds), "s");
  report.figure("task_peak_rss_median", median(parallel.peak_mib), "MiB");
  report.figure("task_peak_rss_max", *std::max_element(parallel.peak_mib.begin(), parallel.peak_mib.end()), "MiB");
  report.figure("hardware_threads", std::thread::hardware_concurrency(), "");
  report.figure("load_average_before", load_before, "");
  report.figure("load_average_after", load_after, "");
  std::error_code ec;
  fs::remove_all(root, ec);
  return 0;
}
