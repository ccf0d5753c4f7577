#pragma once
// The idempotence key of a task (spec/dataset.md, DS-10): a hash of the tool version, the
// layout, the stages with their parameters, and the task's inputs. A task whose key is the one
// its last successful result was made under is not run again.

#include <filesystem>
#include <string>

#include "format/dataset_files.hpp"

namespace sm::dataset {

// "scenemark 0.1.0": the version that keys are made with.
std::string tool_version();

// Every regular file under `folder` (recursively, sorted by relative path) with its size and
// modification time: what a task's inputs are known by, without reading them (DS-11).
Result<std::string> input_fingerprint(const std::filesystem::path& folder);

// 16 hex digits of an xxh3 hash over this build's tool version, the plan's layout and stages,
// and `fingerprint`.
// A part of a scene's work (a chunk of frames, the finish) mixes its phase and chunk in, so
// that each part is current on its own.
std::string task_key(const format::DatasetPlan& plan, const format::PlannedTask& task, const std::string& fingerprint);

// The key of task `index` from its inputs as they are now.
Result<std::string> current_task_key(const format::DatasetPlan& plan, std::size_t index);

// 16 lower-case hex digits of `v`.
std::string hex_digits(std::uint64_t v);

// 16 hex digits of the xxh64 of a file's bytes (outputs, DS-21).
Result<std::string> file_digest(const std::filesystem::path& path);

}  // namespace sm::dataset
