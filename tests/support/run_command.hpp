#pragma once
// Runs the scenemark executable as a user would, capturing exit code, stdout and stderr.

#include <string>
#include <vector>

namespace sm::testing {

struct CommandResult {
  int exit_code = -1;
  std::string out, err;
  long peak_rss_kib = 0;  // the process's peak resident set (getrusage of the child)
};

// Runs `program` with `args` (no shell: arguments are passed as they are).
CommandResult run_command(const std::string& program, const std::vector<std::string>& args);

}  // namespace sm::testing
