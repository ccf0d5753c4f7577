#pragma once
// `dataset slurm`: an sbatch job-array script whose array task N runs task N of the plan
// (spec/dataset.md, DS-30 … DS-33). Slurm schedules, requeues and accounts; nothing of that is
// done here.

#include <filesystem>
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

// WORK/slurm/dataset.sbatch; its array covers the whole plan.
Result<std::filesystem::path> write_slurm_script(const std::filesystem::path& work, const format::DatasetPlan& plan,
                                                 const SlurmOptions& options);

// The sbatch command line for the script (with --array=… when `options.tasks` is set).
std::vector<std::string> sbatch_arguments(const std::filesystem::path& script, const SlurmOptions& options);

// "0-19", "3,7,12": an array specification; indices are checked against the plan.
Result<std::string> array_spec(const std::vector<std::size_t>& tasks, std::size_t plan_size);

// Submits with sbatch --parsable; returns the job id and appends it to WORK/slurm/jobs.txt.
Result<std::string> submit_slurm(const std::filesystem::path& work, const std::filesystem::path& script,
                                 const SlurmOptions& options);

}  // namespace sm::dataset
