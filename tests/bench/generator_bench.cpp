// Synthetic scene generation time at 1.5M vertices (target ≤ 2 s on the 2-core machine) and at
// 3.5M, with the vertex counts reached. Baseline in the same run: sparse marching cubes alone on
// an analytic sphere field of about 1.5M vertices, i.e. what the meshing costs without a scene.
#include <sys/resource.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "algorithms/marching_cubes.hpp"
#include "algorithms/scene_generator.hpp"
#include "tests/bench/bench_report.hpp"

using namespace sm;

namespace {

double cpu_seconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

void generate(bench::Report& report, std::size_t vertices, int runs, std::optional<double> target) {
  algo::SceneOptions o;
  o.seed = 1;
  o.target_vertices = vertices;
  algo::SceneResult r;
  const double cpu0 = cpu_seconds();
  const double wall = bench::median_seconds(runs, [&] { r = algo::generate_scene(o); });
  const double cpu = (cpu_seconds() - cpu0) / runs;
  const std::string tag = std::to_string(vertices / 1000) + "k";
  report.figure("generate_" + tag, wall, "s", target);
  report.figure("generate_" + tag + "_cpu", cpu, "s");
  report.figure("vertices_" + tag, static_cast<double>(r.positions.rows()), "count");
  report.figure("vertex_error_" + tag, 100.0 * std::abs(static_cast<double>(r.positions.rows()) / static_cast<double>(vertices) - 1.0),
                "%", 5.0);
  report.figure("faces_" + tag, static_cast<double>(r.faces.rows()), "count");
  report.figure("instances_" + tag, static_cast<double>(r.instances.size()), "count");
  report.figure("meshing_passes_" + tag, r.meshing_passes, "count");
}

// Marching cubes on |p| − r over the blocks of its narrow band, sized for about `vertices`.
void sphere_baseline(bench::Report& report, std::size_t vertices, int runs) {
  const double r = 1.0;
  const double h = r * std::sqrt(4.0 * M_PI * 1.5 / static_cast<double>(vertices));  // mean |n|₁ = 1.5
  algo::MarchingCubesOptions o;
  o.voxel_size = h;
  o.origin = Eigen::Vector3d::Constant(-1.1 * r + 0.37 * h);
  o.dims = Eigen::Vector3i::Constant(static_cast<int>(std::ceil(2.2 * r / h)) + 1);
  o.block_size = 8;
  std::vector<Eigen::Vector3i> blocks;
  const int nb = (o.dims.x() - 2) / 8 + 1;
  const double half_diagonal = std::sqrt(3.0) * 4 * h;
  for (int z = 0; z < nb; ++z)
    for (int y = 0; y < nb; ++y)
      for (int x = 0; x < nb; ++x) {
        const Eigen::Vector3d c = o.origin + 8 * h * (Eigen::Vector3d(x, y, z) + Eigen::Vector3d::Constant(0.5));
        if (std::abs(c.norm() - r) <= half_diagonal + h) blocks.emplace_back(x, y, z);
      }
  algo::MarchingCubesResult m;
  const double wall = bench::median_seconds(runs, [&] {
    m = algo::marching_cubes(o, blocks, [&](std::size_t, const Eigen::Vector3i& b, std::span<float> s) {
      for (int z = 0; z < 9; ++z)
        for (int y = 0; y < 9; ++y)
          for (int x = 0; x < 9; ++x)
            s[(z * 9 + y) * 9 + x] = static_cast<float>(
                (o.origin + h * (b * 8 + Eigen::Vector3i(x, y, z)).cast<double>()).norm() - r);
    });
  });
  const std::string tag = std::to_string(vertices / 1000) + "k";
  report.figure("marching_cubes_sphere_" + tag, wall, "s");
  report.figure("marching_cubes_sphere_vertices_" + tag, static_cast<double>(m.positions.rows()), "count");
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = bench::quick_mode(argc, argv);
  bench::Report report("generator");
  if (quick) {
    generate(report, 200'000, 1, std::nullopt);
    sphere_baseline(report, 200'000, 1);
    return 0;
  }
  generate(report, 1'500'000, 3, 2.0);
  generate(report, 3'500'000, 3, std::nullopt);
  sphere_baseline(report, 1'500'000, 3);
  return 0;
}
