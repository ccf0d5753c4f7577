#include "dataset/local_runner.hpp"

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <deque>
#include <fstream>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "dataset/child_process.hpp"
#include "dataset/plan.hpp"
#include "dataset/task.hpp"
#include "dataset/task_key.hpp"
#include "dataset/task_workers.hpp"

namespace sm::dataset {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

struct Running {
  pid_t pid = 0;
  std::size_t task = 0;
  std::size_t slot = 0;
  Clock::time_point start;
  bool computing = true;  // false: its worker commits it and has the slot's next task
};

// The CPUs of each of `jobs` slots: the allowed CPUs dealt out in turn, so that N tasks on N
// or more cores do not share one (a task's own thread pool sizes itself to its CPUs, DS-17).
// More jobs than CPUs: no pinning.
std::vector<std::vector<int>> cpu_slots(unsigned jobs) {
  const auto cpus = allowed_cpus();
  std::vector<std::vector<int>> slots(jobs);
  if (jobs < 2 || cpus.size() < jobs) return slots;
  for (std::size_t i = 0; i < cpus.size(); ++i) slots[i % jobs].push_back(cpus[i]);
  return slots;
}

// The last line a dead task printed ("what(): std::bad_alloc"), to say why it died.
std::string last_line(const fs::path& log) {
  std::ifstream in(log, std::ios::binary | std::ios::ate);
  if (!in) return {};
  const std::streamoff size = in.tellg();
  const std::streamoff from = std::max<std::streamoff>(0, size - 4096);
  in.seekg(from);
  std::string tail(static_cast<std::size_t>(size - from), '\0');
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  while (!tail.empty() && (tail.back() == '\n' || tail.back() == ' ')) tail.pop_back();
  const auto start = tail.find_last_of('\n');
  return start == std::string::npos ? tail : tail.substr(start + 1);
}

// What became of a task whose process reported it finished (or died holding it), counted into
// `report`. Exit 0: ok; exit 4: the task failed and said why in its result. Anything else is a
// process that died before it could: the runner writes the failure for it (DS-16). Exit 5 is a
// task that another process holds (DS-12): its result is that process's to write.
RunEvent record_finished(const fs::path& work, const format::DatasetPlan& plan, std::size_t index, const ChildExit& exit,
                         LocalRunReport& report) {
  const auto& task = plan.tasks[index];
  RunEvent e;
  e.kind = RunEvent::Kind::finished;
  e.task = index;
  e.scene = task.name();
  if (exit.signal != 0 || (exit.exit_code != 0 && exit.exit_code != 4 && exit.exit_code != 5)) {
    const std::string said = last_line(log_path(work, task));
    (void)record_dead_task(work, plan, index,
                           "the task process ended abnormally: " + exit.describe() + (said.empty() ? "" : ": " + said),
                           exit.peak_rss_kib);
  }
  auto result = format::read_task_result(result_path(work, task));
  if (result && result->status == "ok") {
    ++report.ok;
    e.status = "ok";
  } else {
    ++report.failed;
    e.status = "failed";
    e.error = result ? result->error : "no result: " + exit.describe();
  }
  return e;
}

}  // namespace

Result<LocalRunReport> run_locally(const fs::path& work, const LocalRunOptions& options) {
  auto plan = read_plan(work);
  if (!plan) return plan.error();
  if (options.jobs < 1) return Error(ErrorCode::invalid_argument, "needs at least one job", "-j");
  if (options.executable.empty()) return Error(ErrorCode::invalid_argument, "no scenemark executable to run tasks with");
  std::error_code ec;
  fs::create_directories(work / "logs", ec);
  if (ec) return Error(ErrorCode::io, "cannot create: " + ec.message(), (work / "logs").string());

  const auto start = Clock::now();
  LocalRunReport report;
  report.total = plan->tasks.size();
  auto emit = [&](RunEvent event) {
    event.finished = report.ok + report.failed;
    event.skipped = report.skipped;
    event.failed = report.failed;
    event.total = report.total;
    if (options.on_event) options.on_event(event);
  };

  // Current tasks are skipped here, without a process (DS-10); the child checks again, which
  // costs a listing of the inputs.
  std::deque<std::size_t> pending;
  for (std::size_t i = 0; i < plan->tasks.size(); ++i) {
    auto key = current_task_key(*plan, i);
    if (!options.force && key && task_is_current(work, *plan, i, *key)) {
      ++report.skipped;
      RunEvent e;
      e.kind = RunEvent::Kind::skipped;
      e.task = i;
      e.scene = plan->tasks[i].scene;
      e.status = "ok";
      emit(e);
    } else {
      pending.push_back(i);
    }
  }

  std::vector<Running> running;
  const auto slots = cpu_slots(options.jobs);
  // Long-lived task processes forked from this one (DS-16); a process with threads (a thread
  // pool that ran before) cannot be forked safely and execs `run-task` for each task instead.
  std::optional<TaskWorkers> workers;
  if (single_threaded())
    workers.emplace(
        [&work, &plan, force = options.force](std::size_t task) -> TaskCommit {
          TaskRunOptions o;
          o.force = force;
          auto staged = std::make_shared<Result<StagedTask>>(stage_task(work, *plan, task, o));
          return [staged](int log) {
            return report_task(*staged ? (*staged)->commit() : Result<TaskOutcome>(staged->error()), log, log);
          };
        },
        options.memory_limit_mb << 20, slots);
  auto stopping = [&] { return options.stop && options.stop->load(); };
  // Tasks being computed: a worker's task that is only being committed holds no slot.
  auto computing = [&] {
    return static_cast<std::size_t>(std::count_if(running.begin(), running.end(), [](const Running& r) { return r.computing; }));
  };
  // The first slot computing nothing (its worker may still be committing a task), or jobs.
  auto free_slot = [&] {
    std::size_t slot = 0;
    while (slot < options.jobs &&
           std::any_of(running.begin(), running.end(), [slot](const Running& r) { return r.computing && r.slot == slot; }))
      ++slot;
    return slot;
  };
  while (!pending.empty() || !running.empty()) {
    while (free_slot() < options.jobs && !stopping()) {
      // The first pending task whose inputs are done: a chunk of frames waits for its scene, a
      // finish for its chunks (DS-9). Whether they succeeded is the task's own check.
      const auto waiting = [&](std::size_t t) {
        return std::find(pending.begin(), pending.end(), t) != pending.end() ||
               std::any_of(running.begin(), running.end(), [t](const Running& r) { return r.task == t; });
      };
      const auto ready = std::find_if(pending.begin(), pending.end(), [&](std::size_t t) {
        return std::none_of(plan->tasks[t].after.begin(), plan->tasks[t].after.end(), waiting);
      });
      if (ready == pending.end()) break;
      const std::size_t i = *ready;
      pending.erase(ready);
      const auto& task = plan->tasks[i];
      ChildSpec spec;
      spec.program = options.executable;
      spec.args = {"--quiet", "dataset", "run-task", fs::absolute(work, ec).string(), "--task", std::to_string(i)};
      if (options.force) spec.args.push_back("--force");
      spec.log = log_path(work, task);
      spec.memory_limit_bytes = options.memory_limit_mb << 20;
      const std::size_t slot = free_slot();
      spec.cpus = slots[slot];
      auto pid = workers ? workers->start(slot, i, spec.log) : spawn_child(spec);
      if (!pid) {  // the machine refuses processes: stop starting, let the running ones end
        pending.clear();
        for (const auto& r : running) ::kill(r.pid, SIGTERM);
        return pid.error();
      }
      running.push_back({*pid, i, slot, Clock::now()});
      ++report.ran;
      RunEvent e;
      e.kind = RunEvent::Kind::started;
      e.task = i;
      e.scene = task.name();
      e.running = computing();
      emit(e);
    }
    if (stopping() && !pending.empty()) {
      report.interrupted = true;
      pending.clear();
    }
    // What the tasks did since the last look: a worker's task computed frees its slot; a
    // finished task (or its process's end) is recorded.
    std::vector<std::pair<std::size_t, ChildExit>> finished;  // (task, exit)
    bool progressed = false;
    if (workers) {
      for (std::size_t slot = 0; slot < options.jobs; ++slot)
        for (const auto& event : workers->poll(slot)) {
          if (event.finished) {
            finished.emplace_back(event.task, event.exit);
            continue;
          }
          for (auto& r : running)
            if (r.task == event.task) r.computing = false;
          progressed = true;
        }
    } else {
      for (const auto& r : running)
        if (auto exit = poll_child(r.pid)) finished.emplace_back(r.task, *exit);
    }
    progressed = progressed || !finished.empty();
    for (const auto& done : finished) {
      const ChildExit& exit = done.second;
      const auto r = std::find_if(running.begin(), running.end(), [&done](const Running& x) { return x.task == done.first; });
      if (r == running.end()) continue;
      RunEvent e = record_finished(work, *plan, r->task, exit, report);
      e.seconds = std::chrono::duration<double>(Clock::now() - r->start).count();
      if (stopping() && exit.signal == SIGINT) report.interrupted = true;
      running.erase(r);
      e.running = computing();
      emit(e);
    }
    if (!progressed && !running.empty()) {
      if (workers)
        workers->wait(10);
      else
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  if (stopping()) report.interrupted = true;
  report.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return report;
}

}  // namespace sm::dataset
