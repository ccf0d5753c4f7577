// The local dataset runner (spec/dataset.md): 20 generated 100k-vertex scenes through import,
// segment, export and render, sequentially (-j 1, the baseline) and with -j 2; the throughput
// ratio against the target of 1.8 on a 2-core machine, and the peak resident set per task.
// --quick: 4 scenes of 20k vertices.
#include <sched.h>
#include <sys/resource.h>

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
  double cpu = 0;  // user + system seconds of the task processes
  std::vector<double> task_seconds;
  std::vector<double> peak_mib;
};

// CPU time of the reaped children (the task processes), user + system.
double children_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_CHILDREN, &usage);
  const auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

// Runs `body` with this process (and so the task processes it starts) on one CPU.
template <typename F>
auto on_one_cpu(F&& body) {
  cpu_set_t all, one;
  sched_getaffinity(0, sizeof all, &all);
  CPU_ZERO(&one);
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &all)) {
      CPU_SET(c, &one);
      break;
    }
  sched_setaffinity(0, sizeof one, &one);
  auto result = body();
  sched_setaffinity(0, sizeof all, &all);
  return result;
}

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
  const double cpu_before = children_cpu_seconds();
  auto report = dataset::run_locally(work, options);
  const double cpu = children_cpu_seconds() - cpu_before;
  if (!report || report->failed) {
    std::fprintf(stderr, "run -j %u: %s\n", jobs, report ? "a task failed" : report.error().what().c_str());
    std::exit(1);
  }
  Run r;
  r.wall = report->wall_seconds;
  r.cpu = cpu;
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
  // The same sequential run with every task on one core: what -j 2 gains over tasks that do
  // not parallelise inside (a task's segmentation and rendering use both cores otherwise).
  const Run one_core = on_one_cpu([&] { return run(dataset_dir, root / "work_j1_one_core", 1); });
  const double load_after = load_average();
  const double speedup = sequential.wall / parallel.wall;
  // The sequential run already keeps `cpu / wall` cores busy; -j 2 can at most keep both busy
  // with the same work, so its ratio is bounded by 2 / (cpu / wall) of the sequential run.
  const double busy_j1 = sequential.cpu / sequential.wall, busy_j2 = parallel.cpu / parallel.wall;

  bench::Report report("dataset");
  const std::string tag = std::to_string(scenes) + "x" + std::to_string(vertices / 1000) + "k";
  report.figure("run_" + tag + "_j1_wall (baseline)", sequential.wall, "s");
  report.figure("run_" + tag + "_j2_wall", parallel.wall, "s");
  report.figure("throughput_j1", static_cast<double>(scenes) / sequential.wall, "scn/s");
  report.figure("throughput_j2", static_cast<double>(scenes) / parallel.wall, "scn/s");
  report.figure("throughput_j2_over_j1", speedup, "x", 1.8, "higher");
  report.figure("cores_busy_j1", busy_j1, "cores");
  report.figure("cores_busy_j2", busy_j2, "cores");
  report.figure("ratio_bound_2_over_busy_j1", 2.0 / busy_j1, "x");
  report.figure("run_" + tag + "_j1_one_core_wall", one_core.wall, "s");
  report.figure("throughput_j2_over_j1_one_core", one_core.wall / parallel.wall, "x");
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
