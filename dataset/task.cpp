#include "dataset/task.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <utility>
#include <cstdlib>
#include <ctime>

#include "dataset/plan.hpp"
#include "dataset/stages.hpp"
#include "dataset/task_key.hpp"
#include "format/document_store.hpp"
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

std::uint64_t peak_rss_kib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<std::uint64_t>(usage.ru_maxrss);  // KiB on Linux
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

// An exclusive lock on the task for the life of the object: two attempts at one task (a
// requeued Slurm job beside a local run) must not write its folder at once.
class TaskLock {
 public:
  static Result<TaskLock> take(const fs::path& file, const std::string& what) {
    const int fd = ::open(file.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
    if (fd < 0) return Error(ErrorCode::io, std::string("cannot open the lock: ") + std::strerror(errno), file.string());
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd);
      return Error(ErrorCode::conflict, what + " is running in another process", file.string());
    }
    return TaskLock(fd);
  }
  TaskLock(TaskLock&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
  TaskLock& operator=(TaskLock&&) = delete;
  ~TaskLock() {
    if (fd_ >= 0) ::close(fd_);
  }

 private:
  explicit TaskLock(int fd) : fd_(fd) {}
  int fd_;
};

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
// The document file is left out: its change ids and times differ from run to run; its
// content hash stands for it.
Status digest_outputs(const fs::path& folder, format::TaskResult& result) {
  std::error_code ec;
  for (fs::recursive_directory_iterator it(folder, ec), end; it != end; it.increment(ec)) {
    if (ec) return Error(ErrorCode::io, "cannot list: " + ec.message(), folder.string());
    if (!it->is_regular_file(ec)) continue;
    const std::string relative = it->path().lexically_relative(folder).generic_string();
    if (relative.rfind("scene.smk", 0) == 0) continue;
    auto digest = file_digest(it->path());
    if (!digest) return digest.error();
    result.outputs[relative] = *digest;
  }
  return {};
}

Status run_stages(const format::DatasetPlan& plan, const format::PlannedTask& task, const fs::path& staging,
                  const TaskRunOptions& options, format::TaskResult& result) {
  TaskContext context{plan, task, staging, std::nullopt, {}, {}};
  result.status = "ok";
  for (const auto& stage : plan.stages) {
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
      result.status = "failed";
      result.failed_stage = stage.name;
      result.error = "stage " + stage.name + ": " + done.error().what();
      break;
    }
  }
  result.counts = context.counts;
  result.warnings = context.warnings;
  if (result.status == "ok" && context.document) {
    const auto start = Clock::now();
    result.outputs["content_hash"] = hex_digits(ops::summarize(*context.document).content_hash);
    auto store = format::DocumentStore::create(staging / "scene.smk", std::move(*context.document));
    if (!store) {
      result.status = "failed";
      result.failed_stage = "save";
      result.error = "saving the document: " + store.error().what();
    }
    result.stages.push_back({"save", seconds_since(start)});
  }
  return digest_outputs(staging, result);
}

}  // namespace

bool task_is_current(const fs::path& work, const format::DatasetPlan& plan, std::size_t index, const std::string& key) {
  if (index >= plan.tasks.size() || key.empty()) return false;
  auto result = format::read_task_result(result_path(work, plan.tasks[index]));
  return result && result->status == "ok" && result->key == key;
}

Result<TaskOutcome> run_task(const fs::path& work, const format::DatasetPlan& plan, std::size_t index,
                             const TaskRunOptions& options) {
  if (index >= plan.tasks.size())
    return Error(ErrorCode::out_of_range, "task " + std::to_string(index) + " is not in the plan (it has " +
                                              std::to_string(plan.tasks.size()) + ")", plan_path(work).string());
  const auto& task = plan.tasks[index];
  SM_TRY(make_work_folders(work));
  auto lock = TaskLock::take(work / "locks" / (task.scene + ".lock"), "task " + std::to_string(index) + " (" + task.scene + ")");
  if (!lock) return lock.error();

  const auto start = Clock::now();
  format::TaskResult result;
  result.task = index;
  result.scene = task.scene;
  result.context = run_context();
  auto key = current_task_key(plan, index);
  if (key) {
    result.key = *key;
    if (!options.force && task_is_current(work, plan, index, *key)) {
      auto earlier = format::read_task_result(result_path(work, task));
      if (earlier) return TaskOutcome{std::move(*earlier), true};
    }
  }
  remove_leftovers(work / "scenes", task.scene);
  Status written = format::write_folder_atomically(scene_output(work, task), true, [&](const fs::path& staging) -> Status {
    if (!key) {  // the inputs cannot be listed: the task fails, the others go on
      result.status = "failed";
      result.failed_stage = "inputs";
      result.error = key.error().what();
    } else {
      format::PlannedTask current = task;  // the stages see the key of the inputs as they are now
      current.key = *key;
      SM_TRY(run_stages(plan, current, staging, options, result));
    }
    result.seconds = seconds_since(start);
    result.peak_rss_kib = peak_rss_kib();
    result.finished_utc = utc_now();
    return format::write_task_result(staging / "result.json", result);
  });
  if (!written) return written.error();
  return TaskOutcome{std::move(result), false};
}

Status record_dead_task(const fs::path& work, const format::DatasetPlan& plan, std::size_t index, const std::string& why,
                        std::uint64_t peak_rss) {
  if (index >= plan.tasks.size()) return Error(ErrorCode::out_of_range, "task " + std::to_string(index) + " is not in the plan");
  const auto& task = plan.tasks[index];
  SM_TRY(make_work_folders(work));
  auto lock = TaskLock::take(work / "locks" / (task.scene + ".lock"), "task " + std::to_string(index) + " (" + task.scene + ")");
  if (!lock) return lock.error();
  remove_leftovers(work / "scenes", task.scene);
  format::TaskResult result;
  result.task = index;
  result.scene = task.scene;
  result.status = "failed";
  result.error = why + " (its output: " + log_path(work, task).string() + ")";
  result.peak_rss_kib = peak_rss;
  result.finished_utc = utc_now();
  return format::write_folder_atomically(scene_output(work, task), true, [&](const fs::path& staging) {
    return format::write_task_result(staging / "result.json", result);
  });
}

}  // namespace sm::dataset
