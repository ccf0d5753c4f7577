#include "dataset/task.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <utility>
#include <cstdlib>
#include <ctime>

#include "dataset/child_process.hpp"
#include "dataset/frame_links.hpp"
#include "dataset/plan.hpp"
#include "dataset/stages.hpp"
#include "dataset/task_key.hpp"
#include "dataset/task_lock.hpp"
#include "format/atomic_file.hpp"
#include "format/document_store.hpp"
#include "format/journal.hpp"
#include "format/staged_folder.hpp"
#include "ops/summary.hpp"

namespace sm::dataset {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

// Where the attempt ran: the host and, under Slurm, the job and array ids that its accounting
// knows the attempt by (DS-32).
std::map<std::string, std::string> run_context() {
  std::map<std::string, std::string> context;
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) == 0) context["host"] = host;
  context["pid"] = std::to_string(getpid());
  for (const char* name : {"SLURM_JOB_ID", "SLURM_ARRAY_JOB_ID", "SLURM_ARRAY_TASK_ID", "SLURM_RESTART_COUNT", "SLURM_CLUSTER_NAME"})
    if (const char* value = std::getenv(name)) context[name] = value;
  return context;
}

// The folders a task writes into; the first attempt (or a runner recording a dead one) makes them.
Status make_work_folders(const fs::path& work) {
  std::error_code ec;
  for (const char* folder : {"locks", "scenes", "logs"}) {
    fs::create_directories(work / folder, ec);
    if (ec) return Error(ErrorCode::io, "cannot create: " + ec.message(), (work / folder).string());
  }
  return {};
}

// Staging folders that a killed attempt left beside the task's folder.
void remove_leftovers(const fs::path& scenes, const std::string& scene) {
  std::error_code ec;
  const std::string partial = "." + scene + ".partial", old = "." + scene + ".old";
  for (const auto& entry : fs::directory_iterator(scenes, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(partial, 0) == 0 || name.rfind(old, 0) == 0) fs::remove_all(entry.path(), ec);
  }
}

// The digests of what the task wrote, so that two runs can be compared file by file (DS-21).
// The document file and a chunk's masks journal are left out: their change times differ from
// run to run; the content hash stands for them.
Status digest_outputs(const fs::path& folder, format::TaskResult& result) {
  std::error_code ec;
  for (fs::recursive_directory_iterator it(folder, ec), end; it != end; it.increment(ec)) {
    if (ec) return Error(ErrorCode::io, "cannot list: " + ec.message(), folder.string());
    if (it->is_symlink(ec) || !it->is_regular_file(ec)) continue;  // the frames' images, linked in
    const std::string relative = it->path().lexically_relative(folder).generic_string();
    if (relative.rfind("scene.smk", 0) == 0 || relative == kChunkMasksFile) continue;
    auto digest = file_digest(it->path());
    if (!digest) return digest.error();
    result.outputs[relative] = *digest;
  }
  return {};
}

// The document a part of a scene's work starts from: the scene task's, which must have
// succeeded under its current key (DS-9).
// A task this one reads the outputs of must have succeeded under its current key.
Status require_done(const fs::path& work, const format::DatasetPlan& plan, const format::PlannedTask& input) {
  auto key = current_task_key(plan, input.index);
  if (key && task_is_current(work, plan, input.index, *key)) return {};
  return Error(ErrorCode::precondition, "it needs task " + std::to_string(input.index) + " (" + input.name() +
                                            ") done first, and that has no current successful result",
               result_path(work, input).string());
}

Result<ops::History> scene_document(const fs::path& work, const format::DatasetPlan& plan, const format::PlannedTask& task,
                                    ops::UuidGenerator ids) {
  const auto& scene_task = plan.tasks.at(task.after.front());
  SM_TRY(require_done(work, plan, scene_task));
  auto store = format::DocumentStore::open(scene_output(work, scene_task) / "scene.smk", format::OpenMode::read);
  if (!store) return store.error();
  const auto& h = store->history();
  return ops::History::restored(h.base(), h.changes(), h.current(), std::move(ids));
}

// Applies the masks of every chunk of frames the finish task waits for, as one change.
Status gather_chunks(const fs::path& work, const format::DatasetPlan& plan, const format::PlannedTask& task,
                     TaskContext& context) {
  std::vector<ops::Op> ops;
  std::size_t frames = 0;
  for (std::size_t k = 1; k < task.after.size(); ++k) {
    const auto& chunk = plan.tasks.at(task.after[k]);
    SM_TRY(require_done(work, plan, chunk));
    const fs::path file = scene_output(work, chunk) / kChunkMasksFile;
    std::error_code ec;
    if (!fs::exists(file, ec)) continue;  // a chunk without frames
    auto bytes = format::read_file(file, std::size_t{1} << 34);
    if (!bytes) return bytes.error();
    auto journal = format::decode_journal(std::as_bytes(std::span(bytes->data(), bytes->size())));
    if (!journal) return journal.error();
    if (journal->torn_at || !journal->header_problem.empty() || journal->changes.size() != 1)
      return Error(ErrorCode::corrupt_data, "does not hold exactly one whole change" +
                                                (journal->torn_reason.empty() ? "" : ": " + journal->torn_reason), file.string());
    if (journal->base_head != context.document->head())
      return Error(ErrorCode::conflict, "was made over another version of the scene's document (run task " +
                                            std::to_string(chunk.index) + " again)",
                   file.string());
    const auto& change = journal->changes.front();
    ops.insert(ops.end(), change.ops.begin(), change.ops.end());
    frames += change.ops.size();  // one mask op a frame
  }
  if (ops.empty()) return {};
  auto done = context.document->edit(context.meta("Project masks into " + std::to_string(frames) + " frames"),
                                     [&](ops::ChangeBuilder& b) -> Status {
                                       for (auto& op : ops) SM_TRY(b.add(std::move(op)));
                                       return {};
                                     });
  if (!done) return done.error();
  context.counts["masks"] = frames;
  return {};
}

Status run_stages(const fs::path& work, const format::DatasetPlan& plan, const format::PlannedTask& task,
                  const fs::path& staging, const TaskRunOptions& options, format::TaskResult& result) {
  TaskContext context{plan, task, staging, std::nullopt, {}, {}};
  result.status = "ok";
  const auto fail = [&](const std::string& stage, const Error& error) {
    result.status = "failed";
    result.failed_stage = stage;
    result.error = "stage " + stage + ": " + error.what();
  };
  if (task.phase != format::TaskPhase::scene) {
    const auto start = Clock::now();
    auto document = scene_document(work, plan, task, context.ids());
    if (document) context.document.emplace(std::move(*document));
    Status gathered = document ? Status{} : Status{document.error()};
    if (gathered && task.phase == format::TaskPhase::finish) gathered = gather_chunks(work, plan, task, context);
    if (gathered) count_document(context);
    result.stages.push_back({"inputs", seconds_since(start)});
    if (!gathered) fail("inputs", gathered.error());
  }
  for (const auto& stage : result.status == "ok" ? task_stages(plan, task) : std::vector<format::DatasetStage>{}) {
    const Stage* known = find_stage(stage.name);
    if (options.progress) options.progress(stage.name + " …");
    const auto start = Clock::now();
    Status done;
    try {
      if (!known || !known->run)
        done = Error(ErrorCode::unsupported, "this scenemark cannot run it");
      else if (!known->creates_document && !context.document)
        done = Error(ErrorCode::precondition, "no document: no earlier stage made one");
      else
        done = known->run(context, stage.parameters);
    } catch (const std::bad_alloc&) {
      done = Error(ErrorCode::io, "out of memory");  // a per-task memory limit was reached (DS-17)
    } catch (const std::exception& e) {
      done = Error(ErrorCode::corrupt_data, e.what());
    }
    result.stages.push_back({stage.name, seconds_since(start)});
    if (options.progress) options.progress(stage.name + ": " + (done ? "done" : "failed"));
    if (!done) {
      fail(stage.name, done.error());
      break;
    }
  }
  for (const auto& [name, count] : context.counts) result.counts[name] = count;
  result.warnings = context.warnings;
  if (result.status == "ok" && context.document) {
    result.outputs["content_hash"] = hex_digits(ops::summarize(*context.document).content_hash);
    // A chunk of frames leaves its masks (kChunkMasksFile), not a document.
    if (task.phase != format::TaskPhase::frames) {
      const auto start = Clock::now();
      Status linked = link_frame_images(context.document->current(), task.source, staging);
      auto store = format::DocumentStore::create(staging / "scene.smk", std::move(*context.document));
      if (!store) fail("save", Error(ErrorCode::io, "saving the document: " + store.error().what()));
      else if (!linked) fail("save", linked.error());
      result.stages.push_back({"save", seconds_since(start)});
    }
  }
  return digest_outputs(staging, result);
}

}  // namespace

bool task_is_current(const fs::path& work, const format::DatasetPlan& plan, std::size_t index, const std::string& key) {
  if (index >= plan.tasks.size() || key.empty()) return false;
  auto result = format::read_task_result(result_path(work, plan.tasks[index]));
  return result && result->status == "ok" && result->key == key;
}

Result<StagedTask> stage_task(const fs::path& work, const format::DatasetPlan& plan, std::size_t index,
                              const TaskRunOptions& options) {
  if (index >= plan.tasks.size())
    return Error(ErrorCode::out_of_range, "task " + std::to_string(index) + " is not in the plan (it has " +
                                              std::to_string(plan.tasks.size()) + ")", plan_path(work).string());
  const auto& task = plan.tasks[index];
  SM_TRY(make_work_folders(work));
  auto lock = TaskLock::take(work / "locks" / (task.name() + ".lock"), "task " + std::to_string(index) + " (" + task.name() + ")");
  if (!lock) return lock.error();

  const auto start = Clock::now();
  format::TaskResult result;
  result.task = index;
  result.scene = task.name();
  result.context = run_context();
  auto key = current_task_key(plan, index);
  if (key) {
    result.key = *key;
    if (!options.force && task_is_current(work, plan, index, *key)) {
      auto earlier = format::read_task_result(result_path(work, task));
      if (earlier) return StagedTask(std::move(*lock), std::nullopt, TaskOutcome{std::move(*earlier), true});
    }
  }
  remove_leftovers(work / "scenes", task.name());
  auto folder = format::StagedFolder::begin(scene_output(work, task), true);
  if (!folder) return folder.error();
  {
    format::DeferredFlush deferred;  // the commit flushes every file of the folder at once
    const fs::path& staging = folder->staging();
    if (!key) {  // the inputs cannot be listed: the task fails, the others go on
      result.status = "failed";
      result.failed_stage = "inputs";
      result.error = key.error().what();
    } else {
      format::PlannedTask current = task;  // the stages see the key of the inputs as they are now
      current.key = *key;
      SM_TRY(run_stages(work, plan, current, staging, options, result));
    }
    result.seconds = seconds_since(start);
    result.peak_rss_kib = peak_rss_kib();
    result.finished_utc = utc_now();
    SM_TRY(format::write_task_result(staging / "result.json", result));
  }
  return StagedTask(std::move(*lock), std::move(*folder), TaskOutcome{std::move(result), false});
}

Result<TaskOutcome> StagedTask::commit() {
  if (folder_) SM_TRY(folder_->commit());
  folder_.reset();
  return std::move(outcome_);
}

Result<TaskOutcome> run_task(const fs::path& work, const format::DatasetPlan& plan, std::size_t index,
                             const TaskRunOptions& options) {
  auto staged = stage_task(work, plan, index, options);
  if (!staged) return staged.error();
  return staged->commit();
}

int report_task(const Result<TaskOutcome>& outcome, int out_fd, int err_fd) {
  if (!outcome) {
    ::dprintf(err_fd, "scenemark: error: %s\n", outcome.error().what().c_str());
    return outcome.error().code == ErrorCode::conflict ? 5 : outcome.error().code == ErrorCode::io ? 3 : 4;
  }
  const auto& r = outcome->result;
  if (outcome->skipped) {
    ::dprintf(out_fd, "task %zu (%s): skipped, its result is current\n", r.task, r.scene.c_str());
    return 0;
  }
  if (r.status != "ok") {
    ::dprintf(err_fd, "scenemark: error: task %zu (%s): %s\n", r.task, r.scene.c_str(), r.error.c_str());
    return 4;
  }
  for (const auto& w : r.warnings) ::dprintf(err_fd, "scenemark: warning: %s\n", w.c_str());
  ::dprintf(out_fd, "task %zu (%s): ok in %.2f s\n", r.task, r.scene.c_str(), r.seconds);
  return 0;
}

int run_task_reporting(const fs::path& work, const format::DatasetPlan& plan, std::size_t index,
                       const TaskRunOptions& options) {
  auto outcome = run_task(work, plan, index, options);
  std::fflush(nullptr);  // what the stages printed comes before the verdict
  return report_task(outcome, STDOUT_FILENO, STDERR_FILENO);
}

Status record_dead_task(const fs::path& work, const format::DatasetPlan& plan, std::size_t index, const std::string& why,
                        std::uint64_t peak_rss) {
  if (index >= plan.tasks.size()) return Error(ErrorCode::out_of_range, "task " + std::to_string(index) + " is not in the plan");
  const auto& task = plan.tasks[index];
  SM_TRY(make_work_folders(work));
  auto lock = TaskLock::take(work / "locks" / (task.name() + ".lock"), "task " + std::to_string(index) + " (" + task.name() + ")");
  if (!lock) return lock.error();
  remove_leftovers(work / "scenes", task.name());
  format::TaskResult result;
  result.task = index;
  result.scene = task.name();
  result.status = "failed";
  result.error = why + " (its output: " + log_path(work, task).string() + ")";
  result.peak_rss_kib = peak_rss;
  result.finished_utc = utc_now();
  return format::write_folder_atomically(scene_output(work, task), true, [&](const fs::path& staging) {
    return format::write_task_result(staging / "result.json", result);
  });
}

}  // namespace sm::dataset
