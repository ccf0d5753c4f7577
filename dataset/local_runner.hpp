#pragma once
// `dataset run WORK -j N`: the plan on this machine, N tasks at a time, each in its own child
// process (`scenemark dataset run-task`), so that a scene that crashes or runs out of memory
// fails alone (spec/dataset.md, DS-15 … DS-18). Tasks whose results are current are skipped, so a
// run after an interruption resumes where it stopped.

#include <atomic>
#include <filesystem>
#include <functional>
#include <string>

#include "model/error.hpp"

namespace sm::dataset {

struct RunEvent {
  enum class Kind { started, finished, skipped } kind = Kind::started;
  std::size_t task = 0;
  std::string scene;
  std::string status;  // finished: "ok" | "failed"
  std::string error;   // failed: the task's message
  double seconds = 0;
  std::size_t finished = 0, skipped = 0, failed = 0, running = 0, total = 0;  // counts after this event
};

struct LocalRunOptions {
  unsigned jobs = 1;
  std::string executable;               // the scenemark to run tasks with
  bool force = false;                   // re-run current tasks too
  std::uint64_t memory_limit_mb = 0;    // per task; 0: none
  const std::atomic<bool>* stop = nullptr;  // set (by a signal handler): start nothing more
  std::function<void(const RunEvent&)> on_event;
};

struct LocalRunReport {
  std::size_t total = 0, ran = 0, skipped = 0, ok = 0, failed = 0;
  bool interrupted = false;
  double wall_seconds = 0;
};

Result<LocalRunReport> run_locally(const std::filesystem::path& work, const LocalRunOptions& options);

}  // namespace sm::dataset
