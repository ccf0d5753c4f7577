#pragma once
// Long-lived task processes for the local runner (spec/dataset.md DS-16): one per slot, forked
// from the single-threaded runner, each running the tasks it is handed one after another. A
// process per task started with a fresh heap, and on the test VM first-touch page faults were
// most of a small task's time (0.29 s a task as separate processes, 0.09 s in a process that
// keeps its heap). A worker that dies takes only its current task with it; the next task of its
// slot gets a new worker.

#include <sys/types.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <vector>

#include "dataset/child_process.hpp"

namespace sm::dataset {

class TaskWorkers {
 public:
  // `run` runs one task in a worker and returns run-task's exit code. This process must be
  // single-threaded whenever a worker is started (see single_threaded()).
  TaskWorkers(std::function<int(std::size_t task)> run, std::uint64_t memory_limit_bytes,
              std::vector<std::vector<int>> cpus_of_slot);
  ~TaskWorkers();  // ends the workers (they finish their task first) and waits for them
  TaskWorkers(const TaskWorkers&) = delete;
  TaskWorkers& operator=(const TaskWorkers&) = delete;

  // Hands `task` to the worker of `slot` (starting one when it has none), its output into `log`.
  // Returns the worker's pid.
  Result<pid_t> start(std::size_t slot, std::size_t task, const std::filesystem::path& log);
  // How the slot's task ended, once it has: the exit code its worker reported (with the task's
  // own peak resident set), or how the worker died.
  std::optional<ChildExit> poll(std::size_t slot);
  // Blocks until a worker replies or ends, or `timeout_ms` passes: the runner hands out the
  // next task the moment one ends instead of on its next 10 ms tick (5 % of a 0.1 s task).
  void wait(int timeout_ms) const;
  void kill_all(int signal);

 private:
  struct Worker {
    pid_t pid = 0;
    int to = -1, from = -1;  // request and reply pipes
  };
  Status launch(std::size_t slot);
  void retire(Worker& worker);

  std::function<int(std::size_t)> run_;
  std::uint64_t memory_limit_;
  std::vector<std::vector<int>> cpus_;
  std::vector<Worker> workers_;
  void (*previous_sigpipe_)(int) = nullptr;
};

}  // namespace sm::dataset
