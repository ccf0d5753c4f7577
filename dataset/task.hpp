#pragma once
// One task of a plan, run in this process (spec/dataset.md, DS-12 … DS-21): its stages one
// after another on a working document, the outputs written into a staged folder that replaces
// WORK/scenes/<scene> once the task is over, with result.json. A stage that fails fails the
// task (with a message naming the stage and the file), never the process.

#include <filesystem>
#include <functional>

#include "format/dataset_files.hpp"

namespace sm::dataset {

struct TaskRunOptions {
  bool force = false;                                // run even when the key is unchanged
  std::function<void(const std::string&)> progress;  // "segment …", "segment: 0.42 s"
};

struct TaskOutcome {
  format::TaskResult result;  // the result now on disk (the earlier one when skipped)
  bool skipped = false;
};

// Errors are what stops the task from being attempted at all: a bad index, a task running in
// another process (conflict), a work folder that cannot be written.
Result<TaskOutcome> run_task(const std::filesystem::path& work, const format::DatasetPlan& plan, std::size_t index,
                             const TaskRunOptions& options = {});

// Runs task `index` as `scenemark dataset run-task` does, saying on stdout / stderr what became of
// it; returns run-task's exit code: 0 ok or skipped, 4 failed (its result says why), 5 held by
// another process, 3 an error before the task could be attempted.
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
