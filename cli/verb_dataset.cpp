// scenemark dataset plan|run|run-task|slurm|collect: whole datasets as batch work
// (spec/dataset.md). The work is dataset/'s; this file parses and prints.
#include <array>
#include <csignal>
#include <cstdio>

#include "cli/cli_support.hpp"
#include "dataset/collect.hpp"
#include "dataset/local_runner.hpp"
#include "dataset/plan.hpp"
#include "dataset/slurm.hpp"
#include "dataset/stages.hpp"
#include "dataset/task.hpp"

namespace sm::cli {

namespace {

namespace fs = std::filesystem;

struct DatasetArgs {
  dataset::PlanRequest plan;
  std::string work;
  unsigned jobs = 1;
  std::size_t task = 0;
  bool force = false, submit = false;
  std::uint64_t memory_mb = 0;
  dataset::SlurmOptions slurm;
  std::vector<std::size_t> tasks;
  std::array<CLI::Option*, 5> slurm_given{};  // --partition, --time, --mem, --cpus-per-task, --max-parallel
};

std::atomic<bool> g_stop{false};
extern "C" void request_stop(int) { g_stop.store(true); }

std::string executable() {
  std::error_code ec;
  const auto self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : self.string();
}

std::string stage_help() {
  std::string text = "Stages, in the order they run:";
  for (const auto& s : dataset::stage_registry()) {
    text += "\n  " + s.name + ": " + s.summary;
    for (const auto& p : s.parameters)
      text += "\n      " + s.name + "." + p.name + " (default " + (p.default_value.empty() ? "unset" : p.default_value) +
              "): " + p.help;
  }
  return text;
}

// Prints the collected state; exit 0 when every task is ok, else 4 (a scene failed or never ran).
VerbResult print_collected(const dataset::CollectReport& c, const std::string& work, const GlobalOptions& options) {
  const auto& s = c.summary;
  std::printf("%zu tasks: %zu ok, %zu failed, %zu not run\n", s.tasks, s.ok, s.failed, s.missing);
  for (const auto& r : s.scenes)
    if (r.status != "ok")
      std::printf("  task %zu %s: %s%s%s\n", r.task, r.scene.c_str(), r.status.c_str(), r.error.empty() ? "" : ": ",
                  r.error.c_str());
  if (!options.quiet)
    std::fprintf(stderr, "summary: %s\ncontact sheet: %s\n", c.summary_file.c_str(), c.contact_sheet.c_str());
  if (c.failed.empty() && c.missing.empty()) return ok;
  std::string list;
  for (const auto t : c.failed) list += (list.empty() ? "" : ",") + std::to_string(t);
  for (const auto t : c.missing) list += (list.empty() ? "" : ",") + std::to_string(t);
  std::printf("run them again: scenemark dataset run %s   (or on Slurm: scenemark dataset slurm %s --tasks %s --submit)\n",
              work.c_str(), work.c_str(), list.c_str());
  return invalid_input;
}

VerbResult run_plan(const DatasetArgs& a, const GlobalOptions& options) {
  auto made = dataset::make_plan(a.plan);
  if (!made) {
    report(made.error());
    const auto code = made.error().code;
    return code == ErrorCode::invalid_argument || code == ErrorCode::unsupported ? usage : exit_code_for(made.error());
  }
  std::string stages;
  for (const auto& s : made->plan.stages) stages += (stages.empty() ? "" : ",") + s.name;
  std::printf("planned %zu tasks (%s) in %s\n", made->plan.tasks.size(), stages.c_str(), made->file.c_str());
  if (!made->ignored.empty() && !options.quiet)
    for (const auto& name : made->ignored)
      std::fprintf(stderr, "scenemark: warning: %s: not a %s scene, ignored\n", name.c_str(), a.plan.layout.c_str());
  return ok;
}

VerbResult run_local(const DatasetArgs& a, const GlobalOptions& options) {
  dataset::LocalRunOptions o;
  o.jobs = a.jobs;
  o.executable = executable();
  o.force = a.force;
  o.memory_limit_mb = a.memory_mb;
  o.stop = &g_stop;
  o.on_event = [&](const dataset::RunEvent& e) {
    if (options.quiet || e.kind == dataset::RunEvent::Kind::started) return;
    const std::size_t done = e.finished + e.skipped;
    if (e.kind == dataset::RunEvent::Kind::skipped)
      std::fprintf(stderr, "[%zu/%zu] %-8s %s (current)\n", done, e.total, "skipped", e.scene.c_str());
    else
      std::fprintf(stderr, "[%zu/%zu] %-8s %s in %.2f s%s%s   (%zu running, %zu failed)\n", done, e.total, e.status.c_str(),
                   e.scene.c_str(), e.seconds, e.error.empty() ? "" : ": ", e.error.c_str(), e.running, e.failed);
  };
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  auto ran = dataset::run_locally(a.work, o);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (!ran) return report(ran.error());
  std::printf("ran %zu tasks (%zu ok, %zu failed), skipped %zu current, in %.2f s with -j %u\n", ran->ran, ran->ok, ran->failed,
              ran->skipped, ran->wall_seconds, a.jobs);
  auto collected = dataset::collect(a.work);
  if (!collected) return report(collected.error());
  const VerbResult result = print_collected(*collected, a.work, options);
  if (ran->interrupted) {
    std::fprintf(stderr, "scenemark: error: interrupted: run again to resume\n");
    return invalid_input;
  }
  return result;
}

VerbResult run_one_task(const DatasetArgs& a, const GlobalOptions& options) {
  auto plan = dataset::read_plan(a.work);
  if (!plan) return report(plan.error());
  dataset::TaskRunOptions o;
  o.force = a.force;
  if (!options.quiet) o.progress = [](const std::string& line) { std::fprintf(stderr, "  %s\n", line.c_str()); };
  return static_cast<VerbResult>(dataset::run_task_reporting(a.work, *plan, a.task, o));
}

VerbResult run_slurm(DatasetArgs a, const GlobalOptions& options) {
  auto plan = dataset::read_plan(a.work);
  if (!plan) return report(plan.error());
  a.slurm.executable = executable();
  if (const auto written = dataset::written_slurm_options(a.work)) {  // DS-34
    const auto keep = [&](std::size_t option, auto& value, const auto& previous) {
      if (a.slurm_given[option]->count() == 0) value = previous;
    };
    keep(0, a.slurm.partition, written->partition);
    keep(1, a.slurm.time_limit, written->time_limit);
    keep(2, a.slurm.memory_mb, written->memory_mb);
    keep(3, a.slurm.cpus_per_task, written->cpus_per_task);
    keep(4, a.slurm.max_parallel, written->max_parallel);
  }
  a.slurm.tasks = a.tasks;
  if (auto spec = dataset::array_spec(a.tasks, plan->tasks.size()); !spec) return report(spec.error());
  auto phases = dataset::write_slurm_scripts(a.work, *plan, a.slurm);
  if (!phases) return report(phases.error());
  for (const auto& phase : *phases)
    std::printf("wrote %s (%zu %s tasks)\n", phase.script.c_str(), phase.count, phase.name.c_str());
  const std::string command = dataset::submit_command(*phases, a.slurm);
  if (!a.submit) {
    std::printf("submit with: %s\n", command.c_str());
    return ok;
  }
  auto jobs = dataset::submit_slurm(a.work, *phases, a.slurm);
  if (!jobs) return report(jobs.error());
  std::string list;
  for (const auto& job : *jobs) list += (list.empty() ? "" : ",") + job;
  std::printf("submitted job %s (%s)\n", list.c_str(), command.c_str());
  if (!options.quiet)
    std::fprintf(stderr, "follow it with: squeue -j %s; then: scenemark dataset collect %s\n", list.c_str(), a.work.c_str());
  return ok;
}

}  // namespace

Verb add_dataset(CLI::App& app, const GlobalOptions& options) {
  auto a = std::make_shared<DatasetArgs>();
  CLI::App* cmd = app.add_subcommand("dataset", "Whole datasets as batch work: plan, run locally or on Slurm, collect");
  cmd->require_subcommand(1);

  CLI::App* plan = cmd->add_subcommand("plan", "One task per scene of a dataset folder, written as WORK/plan.json");
  plan->add_option("dir", a->plan.dataset, "Dataset folder")->required();
  plan->add_option("--layout", a->plan.layout, "scannet | scenenn | generated")->required()
      ->check(CLI::IsMember({"scannet", "scenenn", "generated"}));
  plan->add_option("--stages", a->plan.stages, "Comma-separated stages (default import,segment,export,render)");
  plan->add_option("--param", a->plan.settings, "STAGE.NAME=VALUE, a stage parameter (repeatable)");
  plan->add_option("-o,--output", a->plan.work, "Work folder")->required();
  plan->footer(stage_help());

  CLI::App* run = cmd->add_subcommand("run", "Run the plan on this machine, N tasks at a time; resumes, skips current tasks");
  run->add_option("work", a->work, "Work folder")->required();
  run->add_option("-j,--jobs", a->jobs, "Tasks at a time (default 1)")->check(CLI::Range(1u, 1024u));
  run->add_option("--memory-limit", a->memory_mb, "Address-space limit per task, MiB (default none)");
  run->add_flag("-f,--force", a->force, "Run current tasks again too");

  CLI::App* task = cmd->add_subcommand("run-task", "Run one task of the plan in this process (what runners call)");
  task->add_option("work", a->work, "Work folder")->required();
  task->add_option("--task", a->task, "Task index (0 …)")->required();
  task->add_flag("-f,--force", a->force, "Run it even when its result is current");

  CLI::App* slurm = cmd->add_subcommand("slurm", "Write an sbatch job-array script for the plan (and submit it)");
  slurm->add_option("work", a->work, "Work folder (on a filesystem the nodes share)")->required();
  slurm->add_flag("--submit", a->submit, "Submit it with sbatch");
  // DS-34: each of these, when not given, keeps what the script already in WORK/slurm says.
  a->slurm_given = {slurm->add_option("--partition", a->slurm.partition, "Partition (default: the cluster's, or the script's)"),
                    slurm->add_option("--time", a->slurm.time_limit, "Time limit per task (sbatch --time)"),
                    slurm->add_option("--mem", a->slurm.memory_mb, "Memory per task, MiB (sbatch --mem)"),
                    slurm->add_option("--cpus-per-task", a->slurm.cpus_per_task, "CPUs per task (default 1)")
                        ->check(CLI::Range(1u, 1024u)),
                    slurm->add_option("--max-parallel", a->slurm.max_parallel, "At most this many array tasks at once")};
  slurm->add_option("--tasks", a->tasks, "Only these tasks (a re-run of failed ones)")->delimiter(',');

  CLI::App* collect = cmd->add_subcommand("collect", "Gather the results into WORK/summary.json and WORK/contact_sheet.png");
  collect->add_option("work", a->work, "Work folder")->required();

  return {cmd, [=, &options]() -> VerbResult {
            if (plan->parsed()) return run_plan(*a, options);
            if (run->parsed()) return run_local(*a, options);
            if (task->parsed()) return run_one_task(*a, options);
            if (slurm->parsed()) return run_slurm(*a, options);
            auto collected = dataset::collect(a->work);
            if (!collected) return report(collected.error());
            return print_collected(*collected, a->work, options);
          }};
}

}  // namespace sm::cli
