#pragma once
// One task of a plan, run in this process (spec/dataset.md, DS-12 … DS-21): its stages one
// after another on a working document, the outputs written into a staged folder that replaces
// WORK/scenes/<scene> once the task is over, with result.json. A stage that fails fails the
// task (with a message naming the stage and the file), never the process.

#include <filesystem>
#include <functional>
#include <optional>

#include "dataset/task_lock.hpp"
#include "format/dataset_files.hpp"
#include "format/staged_folder.hpp"

namespace sm::dataset {

struct TaskRunOptions {
  bool force = false;                                // run even when the key is unchanged
  std::function<void(const std::string&)> progress;  // "segment …", "segment: 0.42 s"
};

struct TaskOutcome {
  format::TaskResult result;  // the result now on disk (the earlier one when skipped)
  bool skipped = false;
};

// A task whose stages have run, its outputs and result.json waiting in their staging folder and
// its lock still held; commit() makes them durable and moves them into place as
// WORK/scenes/<scene>. Two halves, so that a worker can compute its next task while this one's
// files reach the disk (DS-16). A skipped task has nothing to commit.
class StagedTask {
 public:
  StagedTask(StagedTask&&) noexcept = default;
  StagedTask& operator=(StagedTask&&) = delete;
  ~StagedTask() = default;  // uncommitted: the staging folder is removed, the lock released

  // The outcome, now on disk; an error when the folder could not be made durable or moved.
  Result<TaskOutcome> commit();

 private:
  friend Result<StagedTask> stage_task(const std::filesystem::path&, const format::DatasetPlan&, std::size_t,
                                       const TaskRunOptions&);
  StagedTask(TaskLock lock, std::optional<format::StagedFolder> folder, TaskOutcome outcome)
      : lock_(std::move(lock)), folder_(std::move(folder)), outcome_(std::move(outcome)) {}
  TaskLock lock_;
  std::optional<format::StagedFolder> folder_;
  TaskOutcome outcome_;
};

// Runs task `index` up to its commit. Errors are what stops the task from being attempted at
// all: a bad index, a task running in another process (conflict), a work folder that cannot be
// written.
Result<StagedTask> stage_task(const std::filesystem::path& work, const format::DatasetPlan& plan, std::size_t index,
                              const TaskRunOptions& options = {});

// stage_task, then commit.
Result<TaskOutcome> run_task(const std::filesystem::path& work, const format::DatasetPlan& plan, std::size_t index,
                             const TaskRunOptions& options = {});

// Says what became of a task as `scenemark dataset run-task` does, on `out_fd` (done, skipped)
// and `err_fd` (failed, warnings), and returns run-task's exit code: 0 ok or skipped, 4 failed
// (its result says why), 5 held by another process, 3 an error before the task could be
// attempted or while its outputs were moved into place.
int report_task(const Result<TaskOutcome>& outcome, int out_fd, int err_fd);

// run_task, reported on stdout / stderr.
int run_task_reporting(const std::filesystem::path& work, const format::DatasetPlan& plan, std::size_t index,
                       const TaskRunOptions& options);

// Whether task `index` has a successful result made under `key` (DS-10).
bool task_is_current(const std::filesystem::path& work, const format::DatasetPlan& plan, std::size_t index,
                     const std::string& key);

// Records that an attempt at the task died without writing its result (a signal, an abort):
// replaces its folder with a failed result naming `why` (DS-16).
Status record_dead_task(const std::filesystem::path& work, const format::DatasetPlan& plan, std::size_t index,
                        const std::string& why, std::uint64_t peak_rss_kib);

}  // namespace sm::dataset
