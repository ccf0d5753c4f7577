#include "dataset/slurm.hpp"

#include <algorithm>
#include <fstream>
#include <limits>

#include "dataset/child_process.hpp"
#include "format/atomic_file.hpp"

namespace sm::dataset {

namespace fs = std::filesystem;

namespace {

// A word for bash, whatever it holds.
std::string quoted(const std::string& text) {
  std::string q = "'";
  for (const char c : text) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// sbatch options are read from #SBATCH lines up to the first blank: values must not hold
// spaces or line breaks.
Status check_word(const std::string& value, const char* option) {
  if (value.find_first_of(" \t\n\r'\"") != std::string::npos)
    return Error(ErrorCode::invalid_argument, "'" + value + "' holds a space or a quote", option);
  return {};
}

}  // namespace

Result<std::string> array_spec(const std::vector<std::size_t>& tasks, std::size_t plan_size) {
  if (plan_size == 0) return Error(ErrorCode::invalid_argument, "the plan has no tasks");
  if (tasks.empty()) return "0-" + std::to_string(plan_size - 1);
  std::vector<std::size_t> sorted = tasks;
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  std::string spec;
  for (const auto t : sorted) {
    if (t >= plan_size)
      return Error(ErrorCode::out_of_range, "task " + std::to_string(t) + " is not in the plan (0 … " + std::to_string(plan_size - 1) + ")",
                   "--tasks");
    spec += (spec.empty() ? "" : ",") + std::to_string(t);
  }
  return spec;
}

Result<fs::path> write_slurm_script(const fs::path& work_in, const format::DatasetPlan& plan, const SlurmOptions& o) {
  std::error_code ec;
  const fs::path work = fs::absolute(work_in, ec).lexically_normal();
  SM_TRY(check_word(o.partition, "--partition"));
  SM_TRY(check_word(o.time_limit, "--time"));
  if (o.cpus_per_task < 1) return Error(ErrorCode::invalid_argument, "needs at least one CPU", "--cpus-per-task");
  if (o.executable.empty() || !fs::path(o.executable).is_absolute())
    return Error(ErrorCode::invalid_argument, "the scenemark executable must be given as an absolute path", o.executable);
  auto array = array_spec({}, plan.tasks.size());
  if (!array) return array.error();
  const fs::path dir = work / "slurm", logs = dir / "logs";
  fs::create_directories(logs, ec);
  if (ec) return Error(ErrorCode::io, "cannot create: " + ec.message(), logs.string());
  // Slurm expands %A (array job) and %a (array task) in --output; a path with spaces cannot be
  // an #SBATCH value, so the logs go to a path sbatch reads as one word.
  SM_TRY(check_word(logs.string(), "the work folder"));

  std::string s = "#!/bin/bash\n";
  s += "# Written by `scenemark dataset slurm` (spec/dataset.md, DS-30): array task N runs task N of\n";
  s += "# " + (work / "plan.json").string() + ". Re-run some tasks with: sbatch --array=3,7 " + (dir / "dataset.sbatch").string() + "\n";
  s += "#SBATCH --job-name=scenemark-dataset\n";
  s += "#SBATCH --array=" + *array + (o.max_parallel ? "%" + std::to_string(o.max_parallel) : "") + "\n";
  s += "#SBATCH --output=" + (logs / "%A_%a.out").string() + "\n";
  s += "#SBATCH --open-mode=append\n";
  s += "#SBATCH --ntasks=1\n";
  s += "#SBATCH --cpus-per-task=" + std::to_string(o.cpus_per_task) + "\n";
  s += "#SBATCH --requeue\n";  // a node failure puts the task back in the queue (Slurm's retry)
  if (!o.partition.empty()) s += "#SBATCH --partition=" + o.partition + "\n";
  if (!o.time_limit.empty()) s += "#SBATCH --time=" + o.time_limit + "\n";
  if (o.memory_mb) s += "#SBATCH --mem=" + std::to_string(o.memory_mb) + "M\n";
  s += "set -euo pipefail\n";
  s += "exec " + quoted(o.executable) + " --quiet dataset run-task " + quoted(work.string()) + " --task \"$SLURM_ARRAY_TASK_ID\"\n";
  const fs::path script = dir / "dataset.sbatch";
  SM_TRY(format::write_atomically(script, [&](int fd) {
    return format::write_all(fd, std::as_bytes(std::span(s.data(), s.size())), script.string());
  }));
  fs::permissions(script, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec, fs::perm_options::add, ec);
  return script;
}

std::vector<std::string> sbatch_arguments(const fs::path& script, const SlurmOptions& o) {
  std::vector<std::string> args{"--parsable"};
  if (!o.tasks.empty()) {
    // The indices were checked against the plan by the caller (array_spec).
    const std::string spec = *array_spec(o.tasks, std::numeric_limits<std::size_t>::max());
    args.push_back("--array=" + spec + (o.max_parallel ? "%" + std::to_string(o.max_parallel) : ""));
  }
  args.push_back(script.string());
  return args;
}

Result<std::string> submit_slurm(const fs::path& work, const fs::path& script, const SlurmOptions& options) {
  auto out = run_and_capture("sbatch", sbatch_arguments(script, options));
  if (!out) return out.error();
  // --parsable prints "jobid" or "jobid;cluster".
  std::string job = out->substr(0, out->find_first_of(";\n"));
  if (job.empty() || job.find_first_not_of("0123456789") != std::string::npos)
    return Error(ErrorCode::io, "sbatch printed '" + *out + "', not a job id");
  std::ofstream jobs(work / "slurm" / "jobs.txt", std::ios::app);
  jobs << job << '\n';
  if (!jobs) return Error(ErrorCode::io, "cannot record the job id", (work / "slurm" / "jobs.txt").string());
  return job;
}

}  // namespace sm::dataset
