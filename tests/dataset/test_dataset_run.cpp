// Plans and the local runner end to end (spec/dataset.md): independent, idempotent tasks over
// generated scenes; a killed task and a corrupted scene.
#include <doctest/doctest.h>

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>

#include "dataset/child_process.hpp"
#include "dataset/local_runner.hpp"
#include "format/document_store.hpp"
#include "format/image_io.hpp"
#include "tests/dataset/dataset_fixture.hpp"

using namespace sm;
using testing::GeneratedDataset;

namespace {

namespace fs = std::filesystem;

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

bool has_leftovers(const fs::path& scenes) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(scenes, ec))
    if (e.path().filename().string().front() == '.') return true;
  return false;
}

}  // namespace

TEST_CASE("DS-1 DS-22 plan and run over four generated scenes complete every task with a summary and a contact sheet") {
  GeneratedDataset data(4);
  auto planned = data.plan();
  REQUIRE_MESSAGE(planned.exit_code == 0, planned.err);
  CHECK(planned.out.find("planned 4 tasks (import,segment,export,render)") != std::string::npos);
  auto plan = format::read_dataset_plan(data.work / "plan.json");
  REQUIRE(plan);
  CHECK(plan->tasks.size() == 4);
  CHECK(plan->tasks[2].scene == "scene_02");

  auto ran = data.run();
  REQUIRE_MESSAGE(ran.exit_code == 0, (ran.out + ran.err));
  CHECK(ran.out.find("ran 4 tasks (4 ok, 0 failed), skipped 0") != std::string::npos);
  for (std::size_t i = 0; i < 4; ++i) {
    const auto r = testing::result_of(data.work, GeneratedDataset::scene_name(i));
    CHECK(r.status == "ok");
    CHECK(r.counts.at("regions") > 1);
    CHECK(r.counts.at("supervertices") >= r.counts.at("regions"));
    CHECK(r.counts.at("exported_files") > 2);
    CHECK(r.stages.size() == 5);  // import, segment, export, render, save
    CHECK(r.peak_rss_kib > 0);
    CHECK(fs::exists(data.work / "scenes" / r.scene / "scene.smk"));
    CHECK(fs::exists(data.work / "scenes" / r.scene / "export" / (r.scene + "_vh_clean_2.ply")));
  }
  const std::string summary = testing::file_text(data.work / "summary.json");
  CHECK(summary.find("\"ok\": 4") != std::string::npos);
  CHECK(count_of(summary, "\"status\": \"ok\"") == 4);
  auto sheet = format::read_image(data.work / "contact_sheet.png");
  REQUIRE(sheet);
  CHECK(sheet->width > 2 * 320);
  CHECK(sheet->height > 2 * 240);

  // A task's document opens and holds the segmentation it reports.
  auto info = testing::scenemark({"info", (data.work / "scenes" / "scene_01" / "scene.smk").string(), "--json"});
  CHECK(info.exit_code == 0);
}

TEST_CASE("DS-10 a second run skips every task and leaves every result as it was") {
  GeneratedDataset data(4);
  REQUIRE(data.plan().exit_code == 0);
  REQUIRE(data.run().exit_code == 0);
  std::vector<std::string> before;
  for (std::size_t i = 0; i < 4; ++i)
    before.push_back(testing::file_text(data.work / "scenes" / GeneratedDataset::scene_name(i) / "result.json"));

  REQUIRE(data.plan().exit_code == 0);  // planning again keeps the keys
  auto again = data.run();
  REQUIRE_MESSAGE(again.exit_code == 0, (again.out + again.err));
  CHECK(again.out.find("ran 0 tasks (0 ok, 0 failed), skipped 4 current") != std::string::npos);
  for (std::size_t i = 0; i < 4; ++i)
    CHECK(testing::file_text(data.work / "scenes" / GeneratedDataset::scene_name(i) / "result.json") == before[i]);
  auto task = testing::scenemark({"dataset", "run-task", data.work.string(), "--task", "3"});
  CHECK(task.exit_code == 0);
  CHECK(task.out.find("skipped") != std::string::npos);

  // Other parameters are other keys: every task runs again.
  REQUIRE(data.plan(data.work, {"--param", "segment.mode=scannet"}).exit_code == 0);
  auto replanned = data.run();
  REQUIRE_MESSAGE(replanned.exit_code == 0, (replanned.out + replanned.err));
  CHECK(replanned.out.find("ran 4 tasks (4 ok, 0 failed), skipped 0") != std::string::npos);
}

TEST_CASE("DS-16 a task killed midway leaves its folder untouched, and the next run completes the dataset") {
  GeneratedDataset data(4, 30'000);
  REQUIRE(data.plan().exit_code == 0);

  // Run task 1 alone and kill it once it has started segmenting.
  int pipe_fds[2];
  REQUIRE(::pipe(pipe_fds) == 0);
  const std::string work = data.work.string();
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::dup2(pipe_fds[1], STDERR_FILENO);
    ::close(pipe_fds[0]);
    ::execl(SM_CLI_PATH, SM_CLI_PATH, "dataset", "run-task", work.c_str(), "--task", "1", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(pipe_fds[1]);
  std::string seen;
  char buffer[256];
  for (ssize_t n; seen.find("segment …") == std::string::npos && (n = ::read(pipe_fds[0], buffer, sizeof buffer)) > 0;)
    seen.append(buffer, static_cast<std::size_t>(n));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::close(pipe_fds[0]);
  REQUIRE_MESSAGE(seen.find("segment …") != std::string::npos, seen);
  REQUIRE(WIFSIGNALED(status));
  CHECK(!fs::exists(data.work / "scenes" / "scene_01"));  // nothing half-written in its place
  CHECK(has_leftovers(data.work / "scenes"));           // the staging folder it was writing

  auto collected = testing::scenemark({"--quiet", "dataset", "collect", data.work.string()});
  CHECK(collected.exit_code == 4);
  CHECK(collected.out.find("task 1 scene_01: missing") != std::string::npos);

  auto ran = data.run();
  REQUIRE_MESSAGE(ran.exit_code == 0, (ran.out + ran.err));
  CHECK(ran.out.find("ran 4 tasks (4 ok, 0 failed)") != std::string::npos);
  CHECK(testing::result_of(data.work, "scene_01").status == "ok");
  CHECK(!has_leftovers(data.work / "scenes"));
}

TEST_CASE("DS-14 a corrupted scene fails alone, named in the summary, and the others complete") {
  GeneratedDataset data(4);
  {
    std::ofstream broken(data.dir / "scene_02" / "scene.smk", std::ios::binary | std::ios::trunc);
    broken << "this is not a scenemark document";
  }
  REQUIRE(data.plan().exit_code == 0);
  auto ran = data.run();
  CHECK(ran.exit_code == 4);
  CHECK(ran.out.find("ran 4 tasks (3 ok, 1 failed)") != std::string::npos);
  CHECK(ran.out.find("task 2 scene_02: failed: stage import:") != std::string::npos);
  CHECK(ran.out.find("--tasks 2") != std::string::npos);
  const auto failed = testing::result_of(data.work, "scene_02");
  CHECK(failed.status == "failed");
  CHECK(failed.failed_stage == "import");
  CHECK(failed.error.find("scene.smk") != std::string::npos);
  for (const char* scene : {"scene_00", "scene_01", "scene_03"}) CHECK(testing::result_of(data.work, scene).status == "ok");
  const std::string summary = testing::file_text(data.work / "summary.json");
  CHECK(summary.find("\"failed\": 1") != std::string::npos);
  CHECK(summary.find("\"scene\": \"scene_02\"") != std::string::npos);
  CHECK(fs::exists(data.work / "contact_sheet.png"));

  // Running again retries only the failed task, which fails the same way.
  auto again = data.run();
  CHECK(again.exit_code == 4);
  CHECK(again.out.find("ran 1 tasks (0 ok, 1 failed), skipped 3") != std::string::npos);
}

TEST_CASE("DS-6 an unknown stage, two stages that make the document, a wrong order or an unknown parameter is refused with the reason") {
  GeneratedDataset data(1);
  auto unknown = data.plan(data.work, {"--stages", "import,colorize"});
  CHECK(unknown.exit_code == 2);
  CHECK(unknown.err.find("unknown stage 'colorize'") != std::string::npos);
  CHECK(unknown.err.find("import, reconstruct") != std::string::npos);  // names what there is
  auto twice = data.plan(data.work, {"--stages", "import,reconstruct,segment"});
  CHECK(twice.exit_code == 2);
  CHECK(twice.err.find("stage 'reconstruct' would replace the document 'import' made") != std::string::npos);
  auto order = data.plan(data.work, {"--stages", "segment,import"});
  CHECK(order.exit_code == 2);
  auto first = data.plan(data.work, {"--stages", "segment"});
  CHECK(first.exit_code == 2);
  CHECK(first.err.find("first stage must make the document") != std::string::npos);
  auto parameter = data.plan(data.work, {"--param", "segment.colour=red"});
  CHECK(parameter.exit_code == 2);
  CHECK(parameter.err.find("has no parameter 'colour'") != std::string::npos);
  auto value = data.plan(data.work, {"--param", "segment.gamma=lots"});
  CHECK(value.exit_code == 2);
  CHECK(value.err.find("gamma=lots is not a number") != std::string::npos);
  CHECK(!fs::exists(data.work / "plan.json"));
  auto bad_task = testing::scenemark({"dataset", "run-task", data.work.string(), "--task", "0"});
  CHECK(bad_task.exit_code == 4);  // no plan
  CHECK(bad_task.err.find("no plan.json") != std::string::npos);
}

TEST_CASE("DS-30 the sbatch script runs task N of the plan as array task N") {
  GeneratedDataset data(3);
  REQUIRE(data.plan().exit_code == 0);
  auto written = testing::scenemark({"dataset", "slurm", data.work.string(), "--partition", "gpu", "--mem", "2048"});
  REQUIRE_MESSAGE(written.exit_code == 0, written.err);
  const std::string script = testing::file_text(data.work / "slurm" / "dataset.sbatch");
  CHECK(script.find("#SBATCH --array=0-2\n") != std::string::npos);
  CHECK(script.find("#SBATCH --partition=gpu\n") != std::string::npos);
  CHECK(script.find("#SBATCH --mem=2048M\n") != std::string::npos);
  CHECK(script.find("#SBATCH --requeue\n") != std::string::npos);
  CHECK(script.find("dataset run-task '" + fs::absolute(data.work).lexically_normal().string() +
                    "' --task \"$SLURM_ARRAY_TASK_ID\"") != std::string::npos);
  auto rerun = testing::scenemark({"dataset", "slurm", data.work.string(), "--tasks", "2,0"});
  CHECK(rerun.exit_code == 0);
  CHECK(rerun.out.find("sbatch --parsable --array=0,2 ") != std::string::npos);
  auto outside = testing::scenemark({"dataset", "slurm", data.work.string(), "--tasks", "3"});
  CHECK(outside.exit_code == 4);
  CHECK(outside.err.find("task 3 is not in the plan") != std::string::npos);
}

TEST_CASE("DS-2 DS-7 ScanNet and SceneNN dataset folders are planned one task per scan and imported with their annotation") {
  GeneratedDataset data(2);
  const fs::path scannet = data.temp.path() / "scannet", scenenn = data.temp.path() / "scenenn";
  fs::create_directories(scannet / "scans");
  fs::create_directories(scenenn);
  for (std::size_t i = 0; i < 2; ++i) {
    const std::string truth = (data.dir / GeneratedDataset::scene_name(i) / "ground_truth.smk").string();
    const std::string id = "scene000" + std::to_string(i) + "_00", nn = "00" + std::to_string(i);
    REQUIRE(testing::scenemark({"--quiet", "export", "scannet", truth, "-o", (scannet / "scans" / id).string()}).exit_code == 0);
    REQUIRE(testing::scenemark({"--quiet", "export", "scenenn", truth, "--scene", nn, "-o", (scenenn / nn).string()}).exit_code == 0);
  }
  fs::create_directories(scannet / "scans" / "notes");  // no scan: ignored, and said so

  auto planned = testing::scenemark({"dataset", "plan", scannet.string(), "--layout", "scannet", "--stages", "import,export",
                                     "-o", (data.temp.path() / "w_scannet").string()});
  REQUIRE_MESSAGE(planned.exit_code == 0, planned.err);
  CHECK(planned.out.find("planned 2 tasks (import,export,render)") != std::string::npos);
  CHECK(planned.err.find("notes: not a scannet scene, ignored") != std::string::npos);
  auto ran = data.run(data.temp.path() / "w_scannet");
  REQUIRE_MESSAGE(ran.exit_code == 0, (ran.out + ran.err));
  const auto imported = testing::result_of(data.temp.path() / "w_scannet", "scene0001_00");
  CHECK(imported.counts.at("labelled_regions") > 3);  // the ground truth's objects, as segGroups
  CHECK(fs::exists(data.temp.path() / "w_scannet" / "scenes" / "scene0001_00" / "export" / "scene0001_00.aggregation.json"));

  REQUIRE(testing::scenemark({"--quiet", "dataset", "plan", scenenn.string(), "--layout", "scenenn", "-o",
                              (data.temp.path() / "w_scenenn").string()}).exit_code == 0);
  auto nn = data.run(data.temp.path() / "w_scenenn");
  REQUIRE_MESSAGE(nn.exit_code == 0, (nn.out + nn.err));
  const auto scene = testing::result_of(data.temp.path() / "w_scenenn", "001");
  CHECK(scene.counts.at("regions") > 1);
  CHECK(fs::exists(data.temp.path() / "w_scenenn" / "scenes" / "001" / "export" / "001.xml"));

  auto nothing = testing::scenemark({"dataset", "plan", scenenn.string(), "--layout", "generated", "-o",
                                     (data.temp.path() / "w_none").string()});
  CHECK(nothing.exit_code == 4);
  CHECK(nothing.err.find("no generated scene in it") != std::string::npos);
}

TEST_CASE("DS-16 DS-17 a task process that dies gets a failed result from the runner, and the next run repairs it") {
  GeneratedDataset data(2, 30'000);
  REQUIRE(data.plan().exit_code == 0);
  // DS-17: 50 MiB of address space is less than a task needs: each fails with "out of memory".
  auto starved = testing::scenemark({"--quiet", "dataset", "run", data.work.string(), "--memory-limit", "50"});
  CHECK(starved.exit_code == 4);
  CHECK(starved.out.find("ran 2 tasks (0 ok, 2 failed)") != std::string::npos);
  CHECK(testing::result_of(data.work, "scene_00").error.find("out of memory") != std::string::npos);

  // DS-16: a task process killed by a signal writes nothing; the runner writes its failure.
  // The first scene's document is replaced by a FIFO nobody writes to (the inputs' fingerprint
  // lists regular files only), so its task blocks opening it until the kill: the kill lands
  // while the task runs however fast tasks are and however loaded the machine (a long-lived
  // worker once finished both tasks before a test slowed by a parallel one could find it).
  const fs::path document = data.dir / GeneratedDataset::scene_name(0) / "scene.smk";
  const fs::path aside = data.temp.path() / "scene_00.smk";
  fs::rename(document, aside);
  REQUIRE(::mkfifo(document.c_str(), 0644) == 0);
  const fs::path log = data.work / "logs" / "scene_00.log";
  fs::remove(log);  // the starved run's
  const std::string work = data.work.string();
  const pid_t runner = ::fork();
  REQUIRE(runner >= 0);
  if (runner == 0) {
    ::execl(SM_CLI_PATH, SM_CLI_PATH, "--quiet", "dataset", "run", work.c_str(), "-j", "1", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const std::string children = "/proc/" + std::to_string(runner) + "/task/" + std::to_string(runner) + "/children";
  pid_t task = 0;
  for (int tries = 0; tries < 20000 && task == 0; ++tries) {
    std::ifstream in(children);
    if (!(in >> task)) task = 0;
    if (task == 0) ::usleep(100);
  }
  REQUIRE_MESSAGE(task > 0, "no task process appeared");
  // Killed only once it holds the task (its log open): a worker killed before the runner handed
  // it the task is replaced, and its successor would take the task and block on the FIFO.
  for (int tries = 0; tries < 20000 && !fs::exists(log); ++tries) ::usleep(100);
  REQUIRE_MESSAGE(fs::exists(log), "the task never started");
  ::kill(task, SIGKILL);
  int status = 0;
  ::waitpid(runner, &status, 0);
  CHECK(WEXITSTATUS(status) == 4);
  const auto dead = testing::result_of(data.work, "scene_00");
  CHECK(dead.status == "failed");
  CHECK(dead.error.find("the task process ended abnormally") != std::string::npos);
  CHECK(dead.error.find("logs/scene_00.log") != std::string::npos);
  CHECK(dead.key.empty());  // never current: the next run retries it

  fs::remove(document);
  fs::rename(aside, document);
  auto repaired = data.run();
  REQUIRE_MESSAGE(repaired.exit_code == 0, (repaired.out + repaired.err));
  CHECK(repaired.out.find("2 ok, 0 failed") != std::string::npos);
}

TEST_CASE("DS-23 a task's document finds its frames' images through links to the input, and a forced run leaves the images") {
  GeneratedDataset data(1, 10'000, 3);
  REQUIRE(data.plan().exit_code == 0);
  auto ran = data.run();
  REQUIRE_MESSAGE(ran.exit_code == 0, (ran.out + ran.err));
  const fs::path folder = data.work / "scenes" / GeneratedDataset::scene_name(0);
  const fs::path input = data.dir / GeneratedDataset::scene_name(0);
  for (const char* head : {"color", "depth"}) {
    CHECK(fs::is_symlink(folder / head));
    CHECK(fs::equivalent(folder / head, input / head));
  }
  auto store = format::DocumentStore::open(folder / "scene.smk", format::OpenMode::read);
  REQUIRE_MESSAGE(store, store.error().what());
  const auto& frames = store->history().current().frames();
  REQUIRE(frames.size() == 3);
  for (const auto& frame : frames) {
    CHECK(fs::is_regular_file(folder / frame.color_image));
    CHECK(fs::is_regular_file(folder / frame.depth_image));
  }
  // The links are not outputs: the result lists what the task wrote, not the input's images.
  for (const auto& output : testing::result_of(data.work, GeneratedDataset::scene_name(0)).outputs)
    CHECK_MESSAGE(output.first.rfind("color", 0) != 0, output.first);

  // What the app and `project --align` do with the document: read its frames' colour images.
  auto aligned = testing::scenemark({"--quiet", "project", (folder / "scene.smk").string(), "--align"});
  CHECK_MESSAGE(aligned.exit_code == 0, (aligned.out + aligned.err));

  // A forced run replaces the task's folder, links and all, and the images stay where they are.
  auto forced = testing::scenemark({"--quiet", "dataset", "run", data.work.string(), "--force"});
  REQUIRE_MESSAGE(forced.exit_code == 0, (forced.out + forced.err));
  for (const auto& frame : frames) CHECK(fs::is_regular_file(input / frame.color_image));
  CHECK(fs::is_symlink(folder / "color"));
}

TEST_CASE("DS-16 a runner with threads execs run-task for each task, and completes the plan as the workers do") {
  GeneratedDataset data(3);  // generated in this process: its thread pool has run, so forks are unsafe
  REQUIRE_FALSE(dataset::single_threaded());
  REQUIRE(data.plan().exit_code == 0);
  dataset::LocalRunOptions options;
  options.jobs = 2;
  options.executable = SM_CLI_PATH;
  std::size_t finished = 0;
  options.on_event = [&](const dataset::RunEvent& e) {
    if (e.kind == dataset::RunEvent::Kind::finished) ++finished;
    CHECK(e.running <= 2);
  };
  auto report = dataset::run_locally(data.work, options);
  REQUIRE_MESSAGE(report, report.error().what());
  CHECK(report->ok == 3);
  CHECK(report->failed == 0);
  CHECK(finished == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto result = testing::result_of(data.work, GeneratedDataset::scene_name(i));
    CHECK(result.status == "ok");
    CHECK(result.context.at("pid") != std::to_string(::getpid()));  // each in a process of its own
  }
}

TEST_CASE("DS-36 a hand-edited plan.json is checked as `plan` checks: bad values, missing parameters, an unknown layout") {
  GeneratedDataset data(1);
  REQUIRE(data.plan().exit_code == 0);
  const fs::path file = data.work / "plan.json";
  auto original = format::read_file(file);
  REQUIRE(original);
  const auto edited = [&](const std::string& from, const std::string& to) {
    std::string text = *original;
    const auto at = text.find(from);
    REQUIRE_MESSAGE(at != std::string::npos, from);
    text.replace(at, from.size(), to);
    std::ofstream(file, std::ios::trunc) << text;
    return testing::scenemark({"dataset", "run-task", data.work.string(), "--task", "0"});
  };
  auto width = edited("\"width\": \"320\"", "\"width\": \"wide\"");
  CHECK(width.exit_code == 4);
  CHECK_MESSAGE(width.err.find("width=wide is not a number") != std::string::npos, width.err);
  auto choice = edited("\"view\": \"iso\"", "\"view\": \"sideways\"");
  CHECK(choice.exit_code == 4);
  CHECK_MESSAGE(choice.err.find("view=sideways: must be one of: iso, top") != std::string::npos, choice.err);
  auto missing = edited("\"gamma\": \"\",", "");
  CHECK(missing.exit_code == 4);
  CHECK_MESSAGE(missing.err.find("stage 'segment' lacks its parameter 'gamma'") != std::string::npos, missing.err);
  auto extra = edited("\"gamma\": \"\",", "\"gamma\": \"\", \"colour\": \"red\",");
  CHECK(extra.exit_code == 4);
  CHECK(extra.err.find("has no parameter 'colour'") != std::string::npos);
  auto layout = edited("\"layout\": \"generated\"", "\"layout\": \"sceneNN\"");
  CHECK(layout.exit_code == 4);
  CHECK_MESSAGE(layout.err.find("unknown layout 'sceneNN'") != std::string::npos, layout.err);
  // The plan as written still runs.
  std::ofstream(file, std::ios::trunc) << *original;
  auto fine = testing::scenemark({"--quiet", "dataset", "run-task", data.work.string(), "--task", "0"});
  CHECK_MESSAGE(fine.exit_code == 0, fine.err);
}
