#pragma once
// `dataset plan`: one task per scene of a dataset folder, written as WORK/plan.json
// (spec/dataset.md, DS-1 … DS-4).

#include <filesystem>
#include <string>
#include <vector>

#include "format/dataset_files.hpp"

namespace sm::dataset {

struct PlanRequest {
  std::filesystem::path dataset;        // DIR
  std::string layout;                   // scannet | scenenn | generated
  std::string stages = "import,segment,export,render";
  std::vector<std::string> settings;    // "segment.mode=scannet", …
  std::filesystem::path work;           // WORK
};

struct PlanReport {
  format::DatasetPlan plan;
  std::filesystem::path file;        // WORK/plan.json
  std::vector<std::string> ignored;  // sub-folders that are no scene of the layout
};

// Writes WORK/plan.json (creating WORK); an existing plan is replaced, and the results of tasks
// whose keys did not change stay valid (DS-4).
Result<PlanReport> make_plan(const PlanRequest& request);

// WORK/plan.json, read and checked.
Result<format::DatasetPlan> read_plan(const std::filesystem::path& work);

// The stages task `task` runs (DS-9): every stage of the plan for a whole scene; with a
// `project` stage, the ones before it (scene), `project` alone (frames) or the ones after it
// (finish, which first gathers the chunks' masks).
std::vector<format::DatasetStage> task_stages(const format::DatasetPlan& plan, const format::PlannedTask& task);

// Paths inside a work folder (DS-3).
std::filesystem::path plan_path(const std::filesystem::path& work);
std::filesystem::path scene_output(const std::filesystem::path& work, const format::PlannedTask& task);
std::filesystem::path result_path(const std::filesystem::path& work, const format::PlannedTask& task);
std::filesystem::path log_path(const std::filesystem::path& work, const format::PlannedTask& task);

}  // namespace sm::dataset
