// FMT-42: a process killed at any moment loses no change whose call returned, and never
// leaves an unreadable document.
#include <doctest/doctest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "format/document_store.hpp"
#include "tests/support/result_text.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;

namespace {

// Starts the worker with its stdout on a pipe; returns pid and the pipe's read end.
std::pair<pid_t, int> start_worker(const std::string& doc, std::uint64_t seed) {
  int fds[2];
  REQUIRE(::pipe(fds) == 0);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::dup2(fds[1], 1);
    ::close(fds[0]);
    ::close(fds[1]);
    const std::string s = std::to_string(seed);
    ::execl(SM_CRASH_WORKER, SM_CRASH_WORKER, doc.c_str(), s.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(fds[1]);
  return {pid, fds[0]};
}

// Blocks until the worker has returned its first change (or 20 s pass), so every kill lands
// inside the edit-and-save cycles rather than during start-up.
std::string read_first_line(int fd) {
  std::string out;
  pollfd p{fd, POLLIN, 0};
  while (out.find('\n') == std::string::npos && ::poll(&p, 1, 20000) > 0) {
    char buf[256];
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  return out;
}

std::string read_all(int fd, std::string out) {
  char buf[4096];
  for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;) out.append(buf, static_cast<std::size_t>(n));
  ::close(fd);
  return out;
}

}  // namespace

TEST_CASE("FMT-42: 200 kills at random moments of edit-and-save cycles lose no returned change") {
  testing::TempDir dir;
  const std::string doc = (dir.path() / "crash.smk").string();
  REQUIRE(format::DocumentStore::create(doc, testing::segmented_grid(16, 16, 4, 2, 2, 5)).has_value());
  std::mt19937_64 rng(42);
  std::set<std::string> returned;
  int torn = 0;
  for (int cycle = 0; cycle < 200; ++cycle) {
    auto [pid, out] = start_worker(doc, rng());
    std::string first = read_first_line(out);
    std::this_thread::sleep_for(std::chrono::microseconds(rng() % 30000));
    ::kill(pid, SIGKILL);
    const std::string printed = read_all(out, std::move(first));
    int status = 0;
    ::waitpid(pid, &status, 0);
    REQUIRE_MESSAGE(WIFSIGNALED(status), "the worker stopped by itself: it failed");
    // Only whole lines were returned calls; a line cut by the kill is not.
    std::istringstream lines(printed);
    for (std::string line; std::getline(lines, line);)
      if (lines.good() || printed.back() == '\n') returned.insert(line);

    auto store = format::DocumentStore::open(doc, format::OpenMode::read);
    REQUIRE_MESSAGE(store.has_value(), "cycle " << cycle << ": " << testing::error_text(store));
    if (store->journal_report().torn_at) ++torn;
    std::set<std::string> present;
    for (const auto& c : store->history().changes()) present.insert(c.id.to_string());
    for (const auto& id : returned) {
      CAPTURE(cycle);
      REQUIRE_MESSAGE(present.contains(id), "change " << id << " was returned but is lost");
    }
  }
  MESSAGE(returned.size() << " returned changes survived 200 kills (" << torn << " torn journal tails seen)");
  CHECK(returned.size() > 200);
  auto final_store = format::DocumentStore::open(doc, format::OpenMode::read);
  REQUIRE(final_store);
  auto replayed = final_store->history().replay();
  REQUIRE(replayed);
  CHECK(replayed->content_hash() == final_store->history().current().content_hash());
}
