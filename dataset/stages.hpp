#pragma once
// The stages a dataset task runs, as a registry (spec/dataset.md, DS-5 … DS-8). A stage is a
// name, its parameters with their defaults, and a function that does its work on the task's
// working document and output folder.

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "format/dataset_files.hpp"
#include "ops/history.hpp"

namespace sm::dataset {

using StageParameters = std::map<std::string, std::string>;

// What a chunk of frames leaves in its folder: its masks as one journal record over the scene
// task's document (DS-9).
inline constexpr const char* kChunkMasksFile = "masks.journal";

// What the stages of one task share while it runs.
struct TaskContext {
  const format::DatasetPlan& plan;
  const format::PlannedTask& task;      // with the key of its inputs as they are now
  std::filesystem::path output;         // the folder this attempt writes (staged, DS-20)
  std::optional<ops::History> document;  // the working document, once a stage made it
  std::vector<std::string> warnings;
  std::map<std::string, std::uint64_t> counts;

  // Ids for the working document's changes and regions, drawn from the task's key: the same
  // inputs and parameters give the same document, region ids and pictures (DS-21).
  ops::UuidGenerator ids() const;
  // Metadata for a change a stage records ("scenemark dataset" as the author, now).
  ops::ChangeMeta meta(std::string title) const;
};

struct StageParameter {
  std::string name;
  std::string default_value;  // "" is a value too: "not set, the stage's own default"
  std::string help;
  std::vector<std::string> choices;  // empty: any value the stage's check accepts
};

struct Stage {
  std::string name;
  std::string summary;
  std::vector<StageParameter> parameters;
  bool creates_document = false;  // import, reconstruct: must come first
  // Checks the values once, at plan time (after defaults are filled in).
  std::function<Status(const StageParameters&)> check;
  std::function<Status(TaskContext&, const StageParameters&)> run;

  const StageParameter* parameter(std::string_view parameter_name) const;
};

// The document's counts (vertices, regions, frames, masks, …) into the task's result.
void count_document(TaskContext& c);

// Every stage, in the order a task runs them.
const std::vector<Stage>& stage_registry();
const Stage* find_stage(std::string_view name);

// The stages of a plan from "import,segment,export" and "stage.name=value" settings: unknown or
// a wrong order, two stages that make the document, duplicates, an unknown parameter or a bad value are errors
// (invalid_argument) that say what is possible. `render` is added when missing: the contact
// sheet shows it (DS-6). Export's format defaults to the layout's own.
Result<std::vector<format::DatasetStage>> plan_stages(const std::string& list, const std::vector<std::string>& settings,
                                                      const std::string& layout);

// The checks plan_stages makes, on stages read back from a plan.json a hand may have edited
// (DS-36): known stages in order, the first making the document, render last, every parameter of
// each stage present and no other, each value valid. `where` names the file in errors.
Status check_stages(const std::vector<format::DatasetStage>& stages, const std::string& where);

}  // namespace sm::dataset
