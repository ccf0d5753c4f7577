#pragma once
// The files of a dataset work folder (spec/dataset.md): the plan (plan.json), one result per
// task (scenes/<scene>/result.json) and the summary (summary.json). Plain values here; the
// dataset library (dataset/) decides what goes into them. All are written atomically.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "model/error.hpp"

namespace sm::format {

inline constexpr int kDatasetPlanVersion = 1;  // phase, chunk, chunks, after: optional fields

// One stage of every task and the parameters it runs with (DS-5).
struct DatasetStage {
  std::string name;
  std::map<std::string, std::string> parameters;
};

// What part of a scene's work a task does (DS-9). Without a `project` stage a scene is one
// task; with it, the scene task runs the stages before `project`, one task per chunk of frames
// projects its share, and the finish task gathers the chunks and runs the stages after.
enum class TaskPhase { scene, frames, finish };
std::string_view phase_name(TaskPhase phase);

struct PlannedTask {
  std::size_t index = 0;
  std::string scene;   // the scene's name, unique within the plan
  std::string source;  // absolute path of the scene's input folder
  std::string key;     // idempotence key at plan time (DS-10)
  TaskPhase phase = TaskPhase::scene;
  std::size_t chunk = 0, chunks = 1;  // frames: chunk `chunk` of `chunks`
  std::vector<std::size_t> after;     // the tasks whose outputs this one reads
  // Names the task's output folder, lock and log: the scene's name, "<scene>.frames-2-of-4"
  // or "<scene>.finish".
  std::string name() const;
};

struct DatasetPlan {
  int version = kDatasetPlanVersion;
  std::string tool;    // "scenemark 0.1.0": part of every key
  std::string layout;  // scannet | scenenn | generated
  std::string source;  // the dataset folder, absolute
  std::vector<DatasetStage> stages;
  std::vector<PlannedTask> tasks;
};

Status write_dataset_plan(const std::filesystem::path& path, const DatasetPlan& plan);
// Errors name the file and the entry (corrupt_data), or the path (io).
Result<DatasetPlan> read_dataset_plan(const std::filesystem::path& path);

struct StageTiming {
  std::string name;
  double seconds = 0;
};

// What one attempt at a task left: written by the task (or, when its process died, by the
// runner that saw it die).
struct TaskResult {
  std::size_t task = 0;
  std::string scene;
  std::string status;  // "ok" | "failed"
  std::string key;     // the key the task ran under
  std::string error;   // the failure, naming file and stage (failed only)
  std::string failed_stage;
  std::vector<StageTiming> stages;               // the stages that ran, in order
  std::map<std::string, std::uint64_t> counts;   // vertices, supervertices, regions, …
  std::vector<std::string> warnings;
  std::map<std::string, std::string> outputs;    // relative path → xxh64 of its bytes; "content_hash"
  std::map<std::string, std::string> context;    // host, pid, Slurm job and array ids, …
  double seconds = 0;
  std::uint64_t peak_rss_kib = 0;  // peak resident set of the process that ran the task
  std::string finished_utc;        // ISO 8601
};

Status write_task_result(const std::filesystem::path& path, const TaskResult& result);
Result<TaskResult> read_task_result(const std::filesystem::path& path);

// summary.json: every planned task, with its latest result or "missing" (DS-22).
struct DatasetSummary {
  std::string tool, work, layout;
  std::size_t tasks = 0, ok = 0, failed = 0, missing = 0;
  double seconds = 0;                // sum of the tasks' own times
  std::uint64_t peak_rss_kib = 0;    // the largest of the tasks'
  std::vector<TaskResult> scenes;    // status "missing" where no result exists
};

Status write_dataset_summary(const std::filesystem::path& path, const DatasetSummary& summary);

}  // namespace sm::format
