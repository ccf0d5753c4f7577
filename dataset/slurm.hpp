#pragma once
// `dataset slurm`: sbatch job-array scripts whose array tasks run the plan's tasks
// (spec/dataset.md, DS-30 … DS-33). Slurm schedules, requeues and accounts; nothing of that is
// done here.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "format/dataset_files.hpp"

namespace sm::dataset {

struct SlurmOptions {
  std::string executable;          // scenemark on the shared filesystem
  std::string partition;           // empty: the cluster's default
  std::string time_limit;          // sbatch --time; empty: the partition's
  std::uint64_t memory_mb = 0;     // sbatch --mem per task; 0: the partition's default
  unsigned cpus_per_task = 1;
  unsigned max_parallel = 0;       // array throttle %M; 0: none
  std::vector<std::size_t> tasks;  // a re-run of these only (sbatch --array=…); empty: all
};

// DS-34: the sbatch options (partition, time, mem, cpus-per-task, max-parallel) that the
// WORK/slurm/dataset.sbatch already there was written with; nullopt when there is none. A later
// `dataset slurm` (a re-run with --tasks) keeps each one its command line does not give.
std::optional<SlurmOptions> written_slurm_options(const std::filesystem::path& work);

// One job array: the tasks [first, first + count) of the plan, array task N running task
// first + N. A plan without a `project` stage is one phase, dataset.sbatch; with it, the scene
// tasks (dataset.sbatch), the chunks of frames (frames.sbatch) and the finishes (finish.sbatch),
// each submitted to wait for the one before (DS-9, DS-30).
struct SlurmPhase {
  std::string name;  // scene | frames | finish
  std::filesystem::path script;
  std::size_t first = 0, count = 0;
};

// Writes the phases' scripts into WORK/slurm/.
Result<std::vector<SlurmPhase>> write_slurm_scripts(const std::filesystem::path& work, const format::DatasetPlan& plan,
                                                    const SlurmOptions& options);

// The sbatch command line of a phase: --array=… for its share of `options.tasks` (empty when a
// re-run has none in this phase), --dependency=afterany:JOB when `after_job` is set.
std::vector<std::string> sbatch_arguments(const SlurmPhase& phase, const SlurmOptions& options,
                                          const std::string& after_job = {});

// "0-19", "3,7,12": an array specification; indices are checked against the plan.
Result<std::string> array_spec(const std::vector<std::size_t>& tasks, std::size_t plan_size);

// How to submit the phases by hand: one line of shell.
std::string submit_command(const std::vector<SlurmPhase>& phases, const SlurmOptions& options);

// Submits each phase with sbatch --parsable, every one after the one before; returns the job
// ids and appends them to WORK/slurm/jobs.txt.
Result<std::vector<std::string>> submit_slurm(const std::filesystem::path& work, const std::vector<SlurmPhase>& phases,
                                              const SlurmOptions& options);

}  // namespace sm::dataset
