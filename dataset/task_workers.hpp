#pragma once
// Long-lived task processes for the local runner (spec/dataset.md DS-16): one per slot, forked
// from the single-threaded runner, each running the tasks it is handed one after another. A
// process per task started with a fresh heap, and on the test VM first-touch page faults were
// most of a small task's time (0.29 s a task as separate processes, 0.09 s in a process that
// keeps its heap). A worker commits a task (flush, rename) on a second thread while it computes
// the next, so each slot holds up to two tasks. A worker that dies takes only the tasks it held
// with it; the next task of its slot gets a new worker.

#include <sys/types.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <vector>

#include "dataset/child_process.hpp"

namespace sm::dataset {

// The second half of a task in a worker: commits it, says what became of it on `log_fd` and
// returns run-task's exit code.
using TaskCommit = std::function<int(int log_fd)>;
// The first half: runs the task up to its commit.
using TaskCompute = std::function<TaskCommit(std::size_t task)>;

struct WorkerEvent {
  std::size_t task = 0;
  bool finished = false;  // false: computed, its commit under way, and the slot free for the next
  ChildExit exit;         // when finished: the exit code the worker reported, or how it died
};

class TaskWorkers {
 public:
  // This process must be single-threaded whenever a worker is started (see single_threaded()).
  TaskWorkers(TaskCompute compute, std::uint64_t memory_limit_bytes, std::vector<std::vector<int>> cpus_of_slot);
  ~TaskWorkers();  // ends the workers (they finish their task first) and waits for them
  TaskWorkers(const TaskWorkers&) = delete;
  TaskWorkers& operator=(const TaskWorkers&) = delete;

  // Hands `task` to the worker of `slot` (starting one when it has none), its output into `log`.
  // Call it when the slot holds no task or its last one is computed. Returns the worker's pid.
  Result<pid_t> start(std::size_t slot, std::size_t task, const std::filesystem::path& log);
  // What became of the slot's tasks since the last call: computed, finished with the exit code
  // its worker reported (and the task's own peak resident set), or, when the worker died, each
  // task it held finished with how it died.
  std::vector<WorkerEvent> poll(std::size_t slot);
  // Blocks until a worker replies or ends, or `timeout_ms` passes: the runner hands out the
  // next task the moment one ends instead of on its next 10 ms tick (5 % of a 0.1 s task).
  void wait(int timeout_ms) const;
  void kill_all(int signal);

 private:
  struct Worker {
    pid_t pid = 0;
    int to = -1, from = -1;          // request and reply pipes
    std::vector<std::size_t> held;  // tasks handed to it and not finished
  };
  Status launch(std::size_t slot);
  void retire(Worker& worker);
  void read_replies(std::size_t slot);
  // The slot's worker has ended (reaped, `exit`): the tasks it held finish with that.
  void bury(std::size_t slot, const ChildExit& exit);

  TaskCompute compute_;
  std::uint64_t memory_limit_;
  std::vector<std::vector<int>> cpus_;
  std::vector<Worker> workers_;
  std::vector<std::vector<WorkerEvent>> events_;  // of each slot, not yet polled
  void (*previous_sigpipe_)(int) = nullptr;
};

}  // namespace sm::dataset
