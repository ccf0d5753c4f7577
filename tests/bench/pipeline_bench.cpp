// Whole-process speed (issue 24, spec/format.md "Whole-process speed"): what a user runs, timed as
// processes — wall time, CPU time (user + system of the child) and peak resident set — on
// generated meshes of 100k, 1.5M and 3.5M vertices:
//   import_segment   `import` then `segment --mode scannet --no-regions`
//   segment_export   … then `export scannet`
//   label, undo, info, labels_create   one small edit (or read) each on the segmented document
// Side by side, alternating within each round, with ScanNet's Segmentator (`segmentator
// MESH.ply 0.01 20`: read PLY → segs.json) when SM_SEGMENTATOR names its binary; always with
// the pure compute on the same mesh (PLY read, scannet-mode graph segmentation, in a forked child),
// so the ratio of whole process to compute is printed whether or not the anchor is there.
// Medians over the rounds (3; --quick: one round on 100k only). --sizes 100000,1500000 picks sizes;
// SM_PIPELINE_CLI=PATH times another scenemark binary the same way (before and after a change).
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "algorithms/graph_segmentation.hpp"
#include "format/mesh_io.hpp"
#include "tests/bench/bench_report.hpp"
#include "tests/support/run_command.hpp"

extern char** environ;

using namespace sm;
namespace fs = std::filesystem;

namespace {

struct Cost {
  double wall = 0, cpu = 0, peak_mib = 0;
  Cost& operator+=(const Cost& o) {
    wall += o.wall, cpu += o.cpu, peak_mib = std::max(peak_mib, o.peak_mib);
    return *this;
  }
};

// Runs `argv` as a process (stdout and stderr to /dev/null) and measures it from outside: wall
// time around spawn and wait, the child's own rusage for CPU time and peak memory.
Cost run_process(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  const auto start = std::chrono::steady_clock::now();
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  SM_ASSERT_BENCH(spawned == 0);
  int status = 0;
  rusage usage{};
  SM_ASSERT_BENCH(wait4(pid, &status, 0, &usage) == pid);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string line;
    for (const auto& a : argv) line += a + " ";
    std::fprintf(stderr, "failed (status %d): %s\n", status, line.c_str());
    std::exit(1);
  }
  const auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return {wall, seconds(usage.ru_utime) + seconds(usage.ru_stime), static_cast<double>(usage.ru_maxrss) / 1024.0};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

struct Figures {
  std::map<std::string, std::vector<double>> values;
  void add(const std::string& row, const Cost& c) {
    values[row + "_wall"].push_back(c.wall);
    values[row + "_cpu"].push_back(c.cpu);
    values[row + "_peak"].push_back(c.peak_mib);
  }
  double at(const std::string& key) const {
    auto it = values.find(key);
    return it == values.end() ? 0 : median(it->second);
  }
};

std::vector<std::size_t> parse_sizes(int argc, char** argv, bool quick) {
  for (int i = 1; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--sizes") {
      std::vector<std::size_t> sizes;
      std::stringstream in(argv[i + 1]);
      for (std::string part; std::getline(in, part, ',');) sizes.push_back(std::stoul(part));
      return sizes;
    }
  if (quick) return {100'000};
  return {100'000, 1'500'000, 3'500'000};
}

std::string tag_of(std::size_t vertices) {
  return vertices >= 1'000'000 ? std::to_string(vertices / 100'000 * 100) + "k" : std::to_string(vertices / 1000) + "k";
}

// Pure compute on a mesh: the PLY read and the scannet-mode graph segmentation, medians.
struct Compute {
  double read_s = 0, segment_s = 0, mesh_mib = 0;
};

Compute compute(const std::string& ply, int rounds) {
  Compute c;
  model::MeshData data;
  c.read_s = bench::median_seconds(rounds, [&] {
    auto read = format::read_mesh(ply);
    SM_ASSERT_BENCH(read.has_value());
    data = std::move(*read);
  });
  auto mesh = model::Mesh::create(std::move(data));
  SM_ASSERT_BENCH(mesh.has_value());
  c.mesh_mib = static_cast<double>((*mesh)->memory_bytes()) / (1024.0 * 1024.0);
  const auto options = algo::GraphSegmentationOptions::scannet();
  c.segment_s = bench::median_seconds(rounds, [&] {
    auto s = algo::graph_segmentation((*mesh)->position_matrix(), (*mesh)->face_matrix(), options);
    SM_ASSERT_BENCH(s.supervertex_count > 0);
  });
  return c;
}

// compute() in a forked child, its figures sent back through a pipe: this process stays small
// and single-threaded, because on Linux a spawned process's peak resident set (ru_maxrss) starts
// from its parent's, which would count the bench's meshes into every process it measures.
Compute compute_in_child(const std::string& ply, int rounds) {
  int fds[2];
  SM_ASSERT_BENCH(::pipe(fds) == 0);
  const pid_t pid = ::fork();
  SM_ASSERT_BENCH(pid >= 0);
  if (pid == 0) {
    ::close(fds[0]);
    const Compute c = compute(ply, rounds);
    const bool sent = ::write(fds[1], &c, sizeof c) == static_cast<ssize_t>(sizeof c);
    ::_exit(sent ? 0 : 1);
  }
  ::close(fds[1]);
  Compute c;
  const bool got = ::read(fds[0], &c, sizeof c) == static_cast<ssize_t>(sizeof c);
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  SM_ASSERT_BENCH(got && WIFEXITED(status) && WEXITSTATUS(status) == 0);
  return c;
}

// The first region id the document lists (for `label --region`).
std::string first_region(const std::string& cli, const std::string& document) {
  auto r = testing::run_command(cli, {"--quiet", "regions", document, "--ids"});
  SM_ASSERT_BENCH(r.exit_code == 0);
  const auto comma = r.out.find_first_of(",\n");
  return r.out.substr(0, comma);
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = bench::quick_mode(argc, argv);
  // SM_PIPELINE_CLI: another build's scenemark (an earlier commit's, for before-and-after figures).
  const char* cli_env = std::getenv("SM_PIPELINE_CLI");
  const std::string cli = cli_env && *cli_env ? cli_env : SM_CLI_PATH;
  const char* anchor_env = std::getenv("SM_SEGMENTATOR");
  const std::string anchor = anchor_env && *anchor_env ? anchor_env : "";
  const int rounds = quick ? 1 : 3;
  std::random_device entropy;
  const fs::path root = fs::temp_directory_path() / ("scenemark-pipeline-bench-" + std::to_string(entropy()));
  fs::create_directories(root);
  std::printf("pipeline_bench of %s in %s, %d round(s); anchor: %s\n", cli.c_str(), root.c_str(), rounds,
              anchor.empty() ? "none (SM_SEGMENTATOR unset): ratios against in-process compute only" : anchor.c_str());

  bench::Report report("pipeline");
  std::map<std::size_t, Figures> by_size;
  for (const std::size_t vertices : parse_sizes(argc, argv, quick)) {
    const std::string tag = tag_of(vertices);
    const fs::path scene = root / ("scene_" + tag);
    auto g = testing::run_command(cli, {"--quiet", "generate", "--seed", "1", "--vertices", std::to_string(vertices),
                                        "--frames", "1", "--width", "64", "--height", "48", "-o", scene.string()});
    SM_ASSERT_BENCH(g.exit_code == 0);
    const std::string ply = (scene / "scene.ply").string(), doc = (root / ("doc_" + tag + ".smk")).string(),
                      out = (root / ("export_" + tag)).string();
    // The anchor writes segs.json beside its input: give it a copy of its own.
    const fs::path anchor_ply = root / ("anchor_" + tag + ".ply");
    fs::copy_file(ply, anchor_ply, fs::copy_options::overwrite_existing);

    Figures& f = by_size[vertices];
    for (int round = 0; round < rounds; ++round) {
      Cost importing = run_process({cli, "--quiet", "import", ply, "-o", doc, "--force"});
      Cost segmenting = run_process({cli, "--quiet", "segment", doc, "--mode", "scannet", "--no-regions"});
      Cost pipeline = importing;
      pipeline += segmenting;
      f.add("import", importing);
      f.add("segment", segmenting);
      f.add("import_segment", pipeline);
      Cost exporting = run_process({cli, "--quiet", "export", "scannet", doc, "-o", out, "--force"});
      f.add("export", exporting);
      pipeline += exporting;
      f.add("segment_export", pipeline);
      if (!anchor.empty()) f.add("segmentator", run_process({anchor, anchor_ply.string(), "0.01", "20"}));
      // Small edits, each a whole process on the segmented document.
      const std::string region = first_region(cli, doc);
      const std::string label = "chair" + std::to_string(round);
      f.add("labels_create", run_process({cli, "--quiet", "labels", "create", doc, label}));
      f.add("label", run_process({cli, "--quiet", "label", doc, label, "--region", region}));
      f.add("undo", run_process({cli, "--quiet", "undo", doc}));
      f.add("info", run_process({cli, "--quiet", "info", doc}));
    }
    // Pure compute on the same mesh, in a forked child of this process (see compute_in_child).
    const Compute c = compute_in_child(ply, rounds);
    const double read_s = c.read_s, segment_s = c.segment_s, mesh_mib = c.mesh_mib;
    report.figure("compute_read_ply_" + tag, read_s, "s");
    report.figure("compute_segment_scannet_" + tag, segment_s, "s");
    const double compute = read_s + segment_s;
    for (const char* row : {"import", "segment", "export", "import_segment", "segment_export"})
      for (const char* what : {"wall", "cpu"})
        report.figure(std::string(row) + "_" + tag + "_" + what, f.at(std::string(row) + "_" + what), "s");
    report.figure("import_segment_" + tag + "_peak", f.at("import_segment_peak"), "MiB");
    // Peak against the mesh's own arrays (positions, faces, colours, normals), target 1.5.
    report.figure("mesh_arrays_" + tag, mesh_mib, "MiB");
    report.figure("peak_over_mesh_arrays_import_segment_" + tag, f.at("import_segment_peak") / mesh_mib, "x", 1.5);
    report.figure("process_over_compute_import_segment_" + tag, f.at("import_segment_wall") / compute, "x");
    if (!anchor.empty()) {
      report.figure("segmentator_" + tag + "_wall", f.at("segmentator_wall"), "s");
      report.figure("segmentator_" + tag + "_cpu", f.at("segmentator_cpu"), "s");
      report.figure("segmentator_" + tag + "_peak", f.at("segmentator_peak"), "MiB");
      for (const char* row : {"import_segment", "segment_export"})
        for (const char* what : {"wall", "cpu"})
          report.figure(std::string("ratio_") + row + "_" + tag + "_" + what,
                        f.at(std::string("segmentator_") + what) / f.at(std::string(row) + "_" + what), "x", 5.0, "higher");
    }
    for (const char* row : {"labels_create", "label", "undo", "info"}) {
      report.figure(std::string(row) + "_" + tag + "_wall", f.at(std::string(row) + "_wall"), "s",
                    vertices >= 1'500'000 ? std::optional<double>(0.05) : std::nullopt);
      report.figure(std::string(row) + "_" + tag + "_peak", f.at(std::string(row) + "_peak"), "MiB");
    }
  }
  // Growth from 1.5M to 3.5M vertices against linear (target: within 10 %).
  if (by_size.contains(1'500'000) && by_size.contains(3'500'000))
    for (const char* row : {"import_segment_wall", "segment_export_wall", "import_segment_cpu"}) {
      const double growth = by_size[3'500'000].at(row) / by_size[1'500'000].at(row) / (3.5 / 1.5);
      report.figure(std::string("growth_3500k_over_linear_") + row, growth, "x", 1.1);
    }
  std::error_code ec;
  fs::remove_all(root, ec);
  return 0;
}
