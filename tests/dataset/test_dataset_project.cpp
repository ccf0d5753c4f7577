// Projection as dataset work (spec/dataset.md DS-9): a scene task, one task per chunk of frames,
// a finish that gathers them; the result is the document one projection of every frame makes.
#include <doctest/doctest.h>

#include "dataset/task_key.hpp"
#include "format/document_store.hpp"
#include "format/frame_images.hpp"
#include "ops/project_masks.hpp"
#include "ops/summary.hpp"
#include "tests/dataset/dataset_fixture.hpp"

namespace fs = std::filesystem;
using namespace sm;
using sm::testing::GeneratedDataset;

namespace {

// The scene task's document with every frame projected at once, as `scenemark project` does.
std::string projected_at_once(const fs::path& scene_document, const fs::path& images) {
  auto store = format::DocumentStore::open(scene_document, format::OpenMode::read);
  REQUIRE_MESSAGE(store, store.error().what());
  const auto& h = store->history();
  auto history = ops::History::restored(h.base(), h.changes(), h.current());
  REQUIRE(history);
  auto done = history->edit({"test", 0, "Project", ""}, [&](ops::ChangeBuilder& b) -> Status {
    auto r = ops::project_masks(b, ops::ProjectRequest{}, format::frame_image_source(images, b.document()));
    return r ? Status{} : Status{r.error()};
  });
  REQUIRE_MESSAGE(done, done.error().what());
  return dataset::hex_digits(ops::summarize(*history).content_hash);
}

}  // namespace

TEST_CASE("DS-9 projection runs as a scene task, a task per chunk of frames and a finish, and equals one projection of every frame") {
  GeneratedDataset data(2, 10'000, 5);
  auto planned = data.plan(data.work, testing::projection_stages(3));
  REQUIRE_MESSAGE(planned.exit_code == 0, planned.err);
  auto plan = format::read_dataset_plan(data.work / "plan.json");
  REQUIRE(plan);
  REQUIRE(plan->tasks.size() == 2 + 2 * 3 + 2);
  CHECK(plan->tasks[0].phase == format::TaskPhase::scene);
  CHECK(plan->tasks[2].phase == format::TaskPhase::frames);
  CHECK(plan->tasks[2].after == std::vector<std::size_t>{0});
  CHECK(plan->tasks[7].name() == "scene_01.frames-3-of-3");
  CHECK(plan->tasks[8].name() == "scene_00.finish");
  CHECK(plan->tasks[8].after == std::vector<std::size_t>{0, 2, 3, 4});

  auto ran = data.run(data.work, 2);
  REQUIRE_MESSAGE(ran.exit_code == 0, (ran.out + ran.err));
  CHECK(ran.out.find("10 tasks: 10 ok, 0 failed") != std::string::npos);
  std::size_t chunk_frames = 0;
  for (const char* chunk : {"scene_00.frames-1-of-3", "scene_00.frames-2-of-3", "scene_00.frames-3-of-3"}) {
    const auto r = testing::result_of(data.work, chunk);
    CHECK(r.status == "ok");
    chunk_frames += r.counts.at("chunk_frames");
    CHECK(fs::exists(data.work / "scenes" / chunk / "masks.journal"));
    CHECK_FALSE(fs::exists(data.work / "scenes" / chunk / "scene.smk"));  // a chunk leaves masks, not a document
  }
  CHECK(chunk_frames == 5);  // the chunks tile the frames
  const auto finish = testing::result_of(data.work, "scene_00.finish");
  CHECK(finish.counts.at("masks") == 5);
  CHECK(finish.outputs.count("export/instance/4.png") == 1);  // the export sees the gathered masks
  CHECK(finish.outputs.at("content_hash") ==
        projected_at_once(data.work / "scenes" / "scene_00" / "scene.smk", data.dir / "scene_00"));

  // Nothing changed: nothing runs. A damaged scene fails with its chunks and finish, named; the
  // other scene stays done.
  auto again = data.run(data.work, 2);
  CHECK(again.out.find("skipped 10 current") != std::string::npos);
  {
    std::FILE* f = std::fopen((data.dir / "scene_01" / "scene.smk").c_str(), "r+b");
    REQUIRE(f);
    std::fseek(f, 100, SEEK_SET);
    std::fputs("damage", f);
    std::fclose(f);
  }
  auto broken = data.run(data.work, 2);
  CHECK(broken.exit_code != 0);
  CHECK(broken.out.find("skipped 5 current") != std::string::npos);
  CHECK(testing::result_of(data.work, "scene_01").status == "failed");
  const auto chunk = testing::result_of(data.work, "scene_01.frames-2-of-3");
  CHECK(chunk.status == "failed");
  CHECK(chunk.error.find("needs task 1 (scene_01) done first") != std::string::npos);
  CHECK(testing::result_of(data.work, "scene_01.finish").status == "failed");
  CHECK(testing::result_of(data.work, "scene_00.finish").status == "ok");
}

TEST_CASE("DS-9 DS-30 with projection the Slurm scripts are three job arrays, each waiting for the one before") {
  GeneratedDataset data(2, 10'000, 3);
  REQUIRE(data.plan(data.work, testing::projection_stages(2)).exit_code == 0);
  auto written = testing::scenemark({"dataset", "slurm", data.work.string()});
  REQUIRE_MESSAGE(written.exit_code == 0, written.err);
  const std::string scenes = testing::file_text(data.work / "slurm" / "dataset.sbatch");
  const std::string frames = testing::file_text(data.work / "slurm" / "frames.sbatch");
  const std::string finish = testing::file_text(data.work / "slurm" / "finish.sbatch");
  CHECK(scenes.find("#SBATCH --array=0-1\n") != std::string::npos);
  CHECK(frames.find("#SBATCH --array=0-3\n") != std::string::npos);
  CHECK(frames.find("--task $((2 + SLURM_ARRAY_TASK_ID))") != std::string::npos);
  CHECK(finish.find("#SBATCH --array=0-1\n") != std::string::npos);
  CHECK(finish.find("--task $((6 + SLURM_ARRAY_TASK_ID))") != std::string::npos);
  CHECK(written.out.find("--dependency=afterany:$job1") != std::string::npos);
  CHECK(written.out.find("--dependency=afterany:$job2") != std::string::npos);
  // A re-run of tasks 3 and 7 submits only the phases that hold them.
  auto rerun = testing::scenemark({"dataset", "slurm", data.work.string(), "--tasks", "3,7"});
  REQUIRE(rerun.exit_code == 0);
  const fs::path slurm = fs::absolute(data.work).lexically_normal() / "slurm";
  CHECK(rerun.out.find("--array=1 " + (slurm / "frames.sbatch").string()) != std::string::npos);
  CHECK(rerun.out.find("--dependency=afterany:$job2 --array=1 " + (slurm / "finish.sbatch").string()) != std::string::npos);
  CHECK(rerun.out.find("sbatch --parsable --array=1 " + (slurm / "frames.sbatch").string()) != std::string::npos);
  CHECK(rerun.out.find("sbatch --parsable --array=0") == std::string::npos);  // no scene task to re-run
}
