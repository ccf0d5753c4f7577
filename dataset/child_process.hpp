#pragma once
// Child processes for the local runner and for sbatch (spec/dataset.md, DS-17): started
// without a shell, output to a log file, optionally with an address-space limit.

#include <sys/types.h>

#include <sched.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "model/error.hpp"

namespace sm::dataset {

struct ChildSpec {
  std::string program;
  std::vector<std::string> args;
  std::filesystem::path log;           // stdout and stderr (truncated first)
  std::uint64_t memory_limit_bytes = 0;  // RLIMIT_AS; 0: none
  std::vector<int> cpus;                 // the CPUs it may run on; empty: those of this process
};

// What a task process gets between fork and its work: stdin from /dev/null, the address-space
// limit, the CPUs. Prepared before the fork; apply() makes only async-signal-safe calls.
class ChildLimits {
 public:
  ChildLimits(std::uint64_t memory_limit_bytes, const std::vector<int>& cpus);
  void apply() const;

 private:
  std::uint64_t memory_limit_;
  bool pinned_;
  cpu_set_t cpus_;
};

// Whether this process runs one thread only (a fork of it is then safe to run more code in).
bool single_threaded();

// This process's peak resident set (VmHWM, KiB) since it started or since the last
// reset_peak_rss(); getrusage's lifetime peak where /proc has none.
std::uint64_t peak_rss_kib();
// Starts the peak over at the current resident set: a worker's next task is measured alone.
void reset_peak_rss();

// The CPUs this process may run on, in order.
std::vector<int> allowed_cpus();

Result<pid_t> spawn_child(const ChildSpec& spec);

struct ChildExit {
  int exit_code = -1;  // when it exited
  int signal = 0;      // when a signal ended it
  std::uint64_t peak_rss_kib = 0;
  std::string describe() const;  // "exit 4", "killed by signal 9 (Killed)"
};

// The child's exit if it has ended (reaps it), else nothing. Only `pid` is waited for.
std::optional<ChildExit> poll_child(pid_t pid);
// The child's exit, waiting for it to end.
ChildExit wait_child(pid_t pid);

// Runs `program` to its end; its stdout, or an error with its stderr and exit.
Result<std::string> run_and_capture(const std::string& program, const std::vector<std::string>& args);

}  // namespace sm::dataset
