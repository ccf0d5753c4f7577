// The plan on a real Slurm cluster (spec/dataset.md, DS-33): a single-node cluster on localhost
// started by the test (munged, slurmctld, slurmd from Debian's packages), the job array
// submitted, its outputs compared with the local runner's, the daemons stopped in every case.
#include <doctest/doctest.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <thread>

#include "tests/dataset/dataset_fixture.hpp"

using namespace sm;
using testing::GeneratedDataset;

namespace {

namespace fs = std::filesystem;

const std::string kCluster = std::string(SM_SOURCE_DIR_PATH) + "/tests/dataset/slurm_single_node.sh";

// Why the cluster cannot be started here, or empty when it can.
std::string why_no_cluster() {
  if (::geteuid() != 0) return "not root: munged, slurmctld and slurmd need root to run jobs as their users";
  for (const char* tool : {"/usr/sbin/munged", "/usr/sbin/slurmctld", "/usr/sbin/slurmd", "/usr/bin/sbatch", "/usr/bin/squeue"})
    if (::access(tool, X_OK) != 0)
      return std::string(tool) + " is missing (scripts/install-deps.sh installs munge and slurm-wlm)";
  return {};
}

// Starts the cluster; stops it on every way out of the test (the daemons must not outlive it).
class Cluster {
 public:
  explicit Cluster(fs::path state) : state_(std::move(state)) {
    auto started = testing::run_command("/usr/bin/timeout", {"60", "/bin/bash", kCluster, "start", state_.string()});
    started_ = started.exit_code == 0;
    log_ = started.out + started.err;
    ::setenv("SLURM_CONF", (state_ / "slurm.conf").c_str(), 1);
  }
  ~Cluster() {
    testing::run_command("/usr/bin/timeout", {"30", "/bin/bash", kCluster, "stop", state_.string()});
    ::unsetenv("SLURM_CONF");
  }
  bool started() const { return started_; }
  const std::string& log() const { return log_; }

 private:
  fs::path state_;
  bool started_ = false;
  std::string log_;
};

bool job_in_queue(const std::string& job) {
  auto q = testing::run_command("/usr/bin/squeue", {"-h", "-j", job, "-o", "%i %T"});
  return q.exit_code == 0 && !q.out.empty();
}

}  // namespace

TEST_CASE("DS-33 a single-node Slurm cluster runs the plan as job arrays and its outputs equal the local runner's") {
  if (const std::string why = why_no_cluster(); !why.empty()) {
    MESSAGE("skipped: " << why);
    return;
  }
  // With projection in chunks (DS-9): three job arrays, each waiting for the one before.
  GeneratedDataset data(4, 10'000, 3);
  const fs::path local = data.temp.path() / "local", cluster_work = data.temp.path() / "slurm";
  REQUIRE(data.plan(local, testing::projection_stages(2)).exit_code == 0);
  REQUIRE(data.plan(cluster_work, testing::projection_stages(2)).exit_code == 0);
  auto ran = data.run(local);
  REQUIRE_MESSAGE(ran.exit_code == 0, (ran.out + ran.err));

  Cluster cluster(data.temp.path() / "cluster");
  REQUIRE_MESSAGE(cluster.started(), cluster.log());
  auto submitted = testing::scenemark({"--quiet", "dataset", "slurm", cluster_work.string(), "--submit"});
  REQUIRE_MESSAGE(submitted.exit_code == 0, (submitted.out + submitted.err));
  const auto at = submitted.out.find("submitted job ");
  REQUIRE(at != std::string::npos);
  const std::string jobs = submitted.out.substr(at + 14, submitted.out.find(' ', at + 14) - at - 14);
  std::vector<std::string> job;  // scene, frames and finish arrays
  for (std::size_t from = 0; from <= jobs.size();) {
    const auto comma = std::min(jobs.find(',', from), jobs.size());
    job.push_back(jobs.substr(from, comma - from));
    from = comma + 1;
  }
  REQUIRE(job.size() == 3);

  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (job_in_queue(jobs) && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(250));
  REQUIRE_MESSAGE(!job_in_queue(jobs), "jobs " << jobs << " still queued after 300 s");

  auto collected = testing::scenemark({"--quiet", "dataset", "collect", cluster_work.string()});
  REQUIRE_MESSAGE(collected.exit_code == 0, (collected.out + collected.err));
  CHECK(collected.out.find("16 tasks: 16 ok, 0 failed, 0 not run") != std::string::npos);
  auto plan = format::read_dataset_plan(local / "plan.json");
  REQUIRE(plan);
  std::size_t first_of_phase[3] = {0, 4, 12};
  for (const auto& task : plan->tasks) {
    CAPTURE(task.name());
    const auto on_cluster = testing::result_of(cluster_work, task.name());
    const auto here = testing::result_of(local, task.name());
    const auto phase = static_cast<std::size_t>(task.phase);
    CHECK(on_cluster.status == "ok");
    CHECK(on_cluster.key == here.key);
    CHECK(on_cluster.counts == here.counts);
    CHECK(on_cluster.outputs == here.outputs);  // every output file, byte for byte, and the document's content
    CHECK(on_cluster.context.at("SLURM_ARRAY_JOB_ID") == job[phase]);
    CHECK(on_cluster.context.at("SLURM_ARRAY_TASK_ID") == std::to_string(task.index - first_of_phase[phase]));
  }
  // A second submission finds every task current.
  auto again = testing::scenemark({"dataset", "run-task", cluster_work.string(), "--task", "0"});
  CHECK(again.out.find("skipped") != std::string::npos);
}
