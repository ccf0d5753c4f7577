// Reconstruction as a dataset stage (spec/dataset.md DS-7): the scene's mesh fused from its
// RGB-D frames, then the stages after it as on an imported mesh.
#include <doctest/doctest.h>

#include "tests/dataset/dataset_fixture.hpp"

namespace fs = std::filesystem;
using namespace sm;
using sm::testing::GeneratedDataset;

TEST_CASE("DS-7 reconstruct fuses each scene's frames into its mesh, and a scene without a trajectory fails alone, named") {
  GeneratedDataset data(2, 10'000, 8, 160, 120);
  fs::remove(data.dir / "scene_01" / "trajectory.log");
  auto planned = data.plan(data.work, {"--stages", "reconstruct,segment,project", "--param", "reconstruct.voxel=0.04",
                                       "--param", "project.chunks=2"});
  REQUIRE_MESSAGE(planned.exit_code == 0, planned.err);
  auto ran = data.run(data.work, 2);
  CHECK(ran.exit_code != 0);
  const auto made = testing::result_of(data.work, "scene_00");
  REQUIRE_MESSAGE(made.status == "ok", made.error);
  CHECK(made.counts.at("frames") == 8);
  CHECK(made.counts.at("vertices") > 1000);
  CHECK(made.counts.at("regions") > 1);
  const auto finished = testing::result_of(data.work, "scene_00.finish");
  CHECK(finished.status == "ok");
  CHECK(finished.counts.at("masks") == 8);  // the reconstruction's frames are projected like any others
  const auto broken = testing::result_of(data.work, "scene_01");
  CHECK(broken.status == "failed");
  CHECK(broken.failed_stage == "reconstruct");
  CHECK(broken.error.find("trajectory.log") != std::string::npos);

  auto bad = data.plan(data.work, {"--stages", "reconstruct,segment", "--param", "reconstruct.voxel=-1"});
  CHECK(bad.exit_code != 0);
  CHECK(bad.err.find("voxel=-1 is not positive") != std::string::npos);
  auto outside = data.plan(data.work, {"--stages", "reconstruct", "--param", "reconstruct.trajectory=../x.log"});
  CHECK(outside.exit_code != 0);
  CHECK(outside.err.find("not a file name inside the scene's folder") != std::string::npos);
}
