// The local runner's long-lived task processes (DS-16), driven directly: each task in two
// halves, the commit on the worker's second thread while its main thread computes the next.
#include <doctest/doctest.h>

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "dataset/task_workers.hpp"
#include "format/atomic_file.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;
namespace fs = std::filesystem;

namespace {

// Polls the worker until `count` events have come or `patience` has passed.
std::vector<dataset::WorkerEvent> next_events(dataset::TaskWorkers& workers, std::size_t count,
                                              std::chrono::milliseconds patience = std::chrono::seconds(10)) {
  std::vector<dataset::WorkerEvent> events;
  const auto until = std::chrono::steady_clock::now() + patience;
  while (events.size() < count && std::chrono::steady_clock::now() < until) {
    for (auto& e : workers.poll(0)) events.push_back(e);
    if (events.size() < count) workers.wait(100);
  }
  return events;
}

}  // namespace

TEST_CASE("DS-16 a worker commits one task while it computes the next, and one that dies fails both tasks it held") {
  testing::TempDir temp;
  // The commits of tasks 0 and 3 wait for a byte on `gate`: a commit held up by a slow disk.
  int gate[2];
  REQUIRE(::pipe(gate) == 0);
  const dataset::TaskCompute compute = [gate_in = gate[0]](std::size_t task) -> dataset::TaskCommit {
    return [task, gate_in](int log) {
      char byte = 0;
      if (task == 0 || task == 3) (void)!::read(gate_in, &byte, 1);
      ::dprintf(log, "task %zu committed\n", task);
      return task == 2 ? 4 : 0;
    };
  };
  dataset::TaskWorkers workers(compute, 0, {{}});
  const auto log = [&](std::size_t task) { return temp.path() / ("task" + std::to_string(task) + ".log"); };

  auto worker = workers.start(0, 0, log(0));
  REQUIRE_MESSAGE(worker, worker.error().what());
  auto events = next_events(workers, 1);
  REQUIRE(events.size() == 1);
  CHECK(events[0].task == 0);
  CHECK_FALSE(events[0].finished);  // computed: the slot takes its next task
  REQUIRE(workers.start(0, 1, log(1)));
  // Task 1 is computed while task 0's commit still waits; the worker reports it only once task
  // 0 has landed (one commit behind at most), so nothing more comes until the gate opens.
  CHECK(next_events(workers, 1, std::chrono::milliseconds(300)).empty());
  REQUIRE(::write(gate[1], "x", 1) == 1);
  events = next_events(workers, 3);
  REQUIRE(events.size() == 3);
  CHECK((events[0].task == 0 && events[0].finished && events[0].exit.exit_code == 0));
  CHECK((events[1].task == 1 && !events[1].finished));
  CHECK((events[2].task == 1 && events[2].finished));
  REQUIRE(workers.start(0, 2, log(2)));
  events = next_events(workers, 2);
  REQUIRE(events.size() == 2);
  CHECK((events[1].task == 2 && events[1].finished && events[1].exit.exit_code == 4));
  // Each commit reported into its own task's log, though the next task had the worker's output.
  CHECK(*format::read_file(log(0)) == "task 0 committed\n");
  CHECK(*format::read_file(log(1)) == "task 1 committed\n");
  CHECK(*format::read_file(log(2)) == "task 2 committed\n");

  // Killed with task 3 committing and task 4 computed behind it: both finish, killed.
  REQUIRE(workers.start(0, 3, log(3)));
  events = next_events(workers, 1);
  REQUIRE(events.size() == 1);
  REQUIRE(workers.start(0, 4, log(4)));
  ::kill(*worker, SIGKILL);
  events = next_events(workers, 2);
  REQUIRE(events.size() == 2);
  for (const auto& e : events) {
    CHECK(e.finished);
    CHECK(e.exit.signal == SIGKILL);
  }
  CHECK(((events[0].task == 3 && events[1].task == 4) || (events[0].task == 4 && events[1].task == 3)));
  // The slot's next task gets a new worker.
  auto next = workers.start(0, 5, log(5));
  REQUIRE_MESSAGE(next, next.error().what());
  CHECK(*next != *worker);
  events = next_events(workers, 2);
  REQUIRE(events.size() == 2);
  CHECK((events[1].task == 5 && events[1].finished && events[1].exit.exit_code == 0));
  ::close(gate[0]);
  ::close(gate[1]);
}
