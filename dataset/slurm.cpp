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

std::optional<SlurmOptions> written_slurm_options(const fs::path& work) {
  std::ifstream in(work / "slurm" / "dataset.sbatch");
  if (!in) return std::nullopt;
  SlurmOptions o;
  const auto value_of = [](const std::string& line, const std::string& option) -> std::optional<std::string> {
    const std::string prefix = "#SBATCH " + option + "=";
    if (!line.starts_with(prefix)) return std::nullopt;
    return line.substr(prefix.size());
  };
  const auto whole = [](const std::string& text) -> std::uint64_t {
    std::uint64_t n = 0;
    for (const char c : text) {
      if (c < '0' || c > '9') break;
      n = n * 10 + static_cast<std::uint64_t>(c - '0');
    }
    return n;
  };
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) break;  // sbatch reads directives up to the first blank line, and so do we
    if (auto v = value_of(line, "--partition")) o.partition = *v;
    if (auto v = value_of(line, "--time")) o.time_limit = *v;
    if (auto v = value_of(line, "--mem")) o.memory_mb = whole(*v);
    if (auto v = value_of(line, "--cpus-per-task")) o.cpus_per_task = static_cast<unsigned>(std::max<std::uint64_t>(1, whole(*v)));
    if (auto v = value_of(line, "--array"); v && v->find('%') != std::string::npos)
      o.max_parallel = static_cast<unsigned>(whole(v->substr(v->find('%') + 1)));
  }
  return o;
}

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

namespace {

// The plan's phases as contiguous ranges (make_plan orders them so).
std::vector<SlurmPhase> phases_of(const format::DatasetPlan& plan, const fs::path& dir) {
  std::vector<SlurmPhase> phases;
  for (const auto& task : plan.tasks) {
    const std::string name(format::phase_name(task.phase));
    if (phases.empty() || phases.back().name != name)
      phases.push_back({name, dir / (phases.empty() ? "dataset.sbatch" : name + ".sbatch"), task.index, 0});
    ++phases.back().count;
  }
  return phases;
}

// The share of a re-run's task list in a phase, as array indices of that phase.
std::vector<std::size_t> share_of(const SlurmPhase& phase, const std::vector<std::size_t>& tasks) {
  std::vector<std::size_t> share;
  for (const auto t : tasks)
    if (t >= phase.first && t < phase.first + phase.count) share.push_back(t - phase.first);
  return share;
}

}  // namespace

Result<std::vector<SlurmPhase>> write_slurm_scripts(const fs::path& work_in, const format::DatasetPlan& plan,
                                                    const SlurmOptions& o) {
  std::error_code ec;
  const fs::path work = fs::absolute(work_in, ec).lexically_normal();
  SM_TRY(check_word(o.partition, "--partition"));
  SM_TRY(check_word(o.time_limit, "--time"));
  if (o.cpus_per_task < 1) return Error(ErrorCode::invalid_argument, "needs at least one CPU", "--cpus-per-task");
  if (o.executable.empty() || !fs::path(o.executable).is_absolute())
    return Error(ErrorCode::invalid_argument, "the scenemark executable must be given as an absolute path", o.executable);
  if (plan.tasks.empty()) return Error(ErrorCode::invalid_argument, "the plan has no tasks");
  const fs::path dir = work / "slurm", logs = dir / "logs";
  fs::create_directories(logs, ec);
  if (ec) return Error(ErrorCode::io, "cannot create: " + ec.message(), logs.string());
  // Slurm expands %A (array job) and %a (array task) in --output; a path with spaces cannot be
  // an #SBATCH value, so the logs go to a path sbatch reads as one word.
  SM_TRY(check_word(logs.string(), "the work folder"));

  auto phases = phases_of(plan, dir);
  for (const auto& phase : phases) {
    const std::string task = phase.first == 0 ? "\"$SLURM_ARRAY_TASK_ID\""
                                              : "$((" + std::to_string(phase.first) + " + SLURM_ARRAY_TASK_ID))";
    std::string s = "#!/bin/bash\n";
    s += "# Written by `scenemark dataset slurm` (spec/dataset.md, DS-30): array task N runs task " +
         (phase.first == 0 ? std::string("N") : std::to_string(phase.first) + " + N") + " of\n";
    s += "# " + (work / "plan.json").string() + " (" + phase.name + " tasks). Re-run some with: scenemark dataset slurm " +
         work.string() + " --tasks 3,7 --submit\n";
    s += "#SBATCH --job-name=scenemark-" + phase.name + "\n";
    s += "#SBATCH --array=0-" + std::to_string(phase.count - 1) + (o.max_parallel ? "%" + std::to_string(o.max_parallel) : "") + "\n";
    s += "#SBATCH --output=" + (logs / "%A_%a.out").string() + "\n";
    s += "#SBATCH --open-mode=append\n";
    s += "#SBATCH --ntasks=1\n";
    s += "#SBATCH --cpus-per-task=" + std::to_string(o.cpus_per_task) + "\n";
    s += "#SBATCH --requeue\n";  // a node failure puts the task back in the queue (Slurm's retry)
    if (!o.partition.empty()) s += "#SBATCH --partition=" + o.partition + "\n";
    if (!o.time_limit.empty()) s += "#SBATCH --time=" + o.time_limit + "\n";
    if (o.memory_mb) s += "#SBATCH --mem=" + std::to_string(o.memory_mb) + "M\n";
    s += "set -euo pipefail\n";
    s += "exec " + quoted(o.executable) + " --quiet dataset run-task " + quoted(work.string()) + " --task " + task + "\n";
    SM_TRY(format::write_atomically(phase.script, [&](int fd) {
      return format::write_all(fd, std::as_bytes(std::span(s.data(), s.size())), phase.script.string());
    }));
    fs::permissions(phase.script, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec, fs::perm_options::add, ec);
  }
  return phases;
}

std::vector<std::string> sbatch_arguments(const SlurmPhase& phase, const SlurmOptions& o, const std::string& after_job) {
  std::vector<std::string> args{"--parsable"};
  // A later phase waits for the one before to end, whatever became of its tasks: a task whose
  // scene failed fails itself, naming it (DS-14), instead of waiting for ever.
  if (!after_job.empty()) args.push_back("--dependency=afterany:" + after_job);
  if (!o.tasks.empty()) {
    const auto share = share_of(phase, o.tasks);
    if (share.empty()) return {};
    args.push_back("--array=" + *array_spec(share, phase.count) + (o.max_parallel ? "%" + std::to_string(o.max_parallel) : ""));
  }
  args.push_back(phase.script.string());
  return args;
}

std::string submit_command(const std::vector<SlurmPhase>& phases, const SlurmOptions& o) {
  // Each submitted phase's job id in a shell variable that the next one waits for.
  std::vector<std::string> lines;
  std::string previous;
  for (std::size_t i = 0; i < phases.size(); ++i) {
    auto args = sbatch_arguments(phases[i], o, previous.empty() ? "" : "$" + previous);
    if (args.empty()) continue;
    std::string line = "sbatch";
    for (const auto& arg : args) line += " " + arg;
    previous = "job" + std::to_string(i + 1);
    lines.push_back(previous + "=$(" + line + ")");
  }
  if (lines.empty()) return {};
  lines.back() = lines.back().substr(lines.back().find('=') + 3);  // the last needs no variable
  lines.back().pop_back();
  std::string command;
  for (const auto& line : lines) command += (command.empty() ? "" : " && ") + line;
  return command;
}

Result<std::vector<std::string>> submit_slurm(const fs::path& work, const std::vector<SlurmPhase>& phases,
                                              const SlurmOptions& options) {
  std::vector<std::string> jobs;
  for (const auto& phase : phases) {
    auto args = sbatch_arguments(phase, options, jobs.empty() ? "" : jobs.back());
    if (args.empty()) continue;  // a re-run with nothing in this phase
    auto out = run_and_capture("sbatch", args);
    if (!out) return out.error();
    // --parsable prints "jobid" or "jobid;cluster".
    std::string job = out->substr(0, out->find_first_of(";\n"));
    if (job.empty() || job.find_first_not_of("0123456789") != std::string::npos)
      return Error(ErrorCode::io, "sbatch printed '" + *out + "', not a job id");
    std::ofstream record(work / "slurm" / "jobs.txt", std::ios::app);
    record << job << '\n';
    if (!record) return Error(ErrorCode::io, "cannot record the job id", (work / "slurm" / "jobs.txt").string());
    jobs.push_back(job);
  }
  return jobs;
}

}  // namespace sm::dataset
