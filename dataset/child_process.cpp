#include "dataset/child_process.hpp"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/select.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <algorithm>
#include <tuple>

namespace sm::dataset {

namespace {

std::vector<char*> argv_of(const std::string& program, const std::vector<std::string>& args) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(program.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  return argv;
}

ChildExit exit_of(int status, const rusage& usage) {
  ChildExit e;
  if (WIFEXITED(status)) e.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) e.signal = WTERMSIG(status);
  e.peak_rss_kib = static_cast<std::uint64_t>(usage.ru_maxrss);
  return e;
}

}  // namespace

std::string ChildExit::describe() const {
  if (signal) return "killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
  return "exit " + std::to_string(exit_code);
}

std::uint64_t peak_rss_kib() {
  unsigned long long kib = 0;
  if (std::FILE* status = std::fopen("/proc/self/status", "r")) {
    char line[256];
    while (std::fgets(line, sizeof line, status))
      if (std::sscanf(line, "VmHWM: %llu kB", &kib) == 1) break;
    std::fclose(status);
  }
  if (kib > 0) return kib;
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<std::uint64_t>(usage.ru_maxrss);  // KiB on Linux
}

void reset_peak_rss() {
  const int fd = ::open("/proc/self/clear_refs", O_WRONLY | O_CLOEXEC);
  if (fd < 0) return;
  [[maybe_unused]] auto n = ::write(fd, "5", 1);  // resets VmHWM to the current resident set
  ::close(fd);
}

bool single_threaded() {
  std::FILE* status = std::fopen("/proc/self/status", "r");
  if (!status) return false;
  char line[256];
  int threads = 0;
  while (std::fgets(line, sizeof line, status))
    if (std::sscanf(line, "Threads: %d", &threads) == 1) break;
  std::fclose(status);
  return threads == 1;
}

std::vector<int> allowed_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> cpus;
  if (::sched_getaffinity(0, sizeof set, &set) != 0) return cpus;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &set)) cpus.push_back(c);
  return cpus;
}

ChildLimits::ChildLimits(std::uint64_t memory_limit_bytes, const std::vector<int>& cpus)
    : memory_limit_(memory_limit_bytes), pinned_(!cpus.empty()) {
  CPU_ZERO(&cpus_);
  for (const int c : cpus)
    if (c >= 0 && c < CPU_SETSIZE) CPU_SET(c, &cpus_);
}

void ChildLimits::apply() const {
  const int null = ::open("/dev/null", O_RDONLY);
  if (null >= 0) ::dup2(null, STDIN_FILENO);
  if (memory_limit_) {
    const rlimit limit{static_cast<rlim_t>(memory_limit_), static_cast<rlim_t>(memory_limit_)};
    ::setrlimit(RLIMIT_AS, &limit);
  }
  if (pinned_) ::sched_setaffinity(0, sizeof cpus_, &cpus_);
}

Result<pid_t> spawn_child(const ChildSpec& spec) {
  // Everything the child needs is prepared here: between fork and exec only async-signal-safe
  // calls are allowed.
  const int log = ::open(spec.log.c_str(), O_CREAT | O_WRONLY | O_TRUNC | O_CLOEXEC, 0644);
  if (log < 0) return Error(ErrorCode::io, std::string("cannot open the log: ") + std::strerror(errno), spec.log.string());
  auto argv = argv_of(spec.program, spec.args);
  const ChildLimits limits(spec.memory_limit_bytes, spec.cpus);
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int error = errno;
    ::close(log);
    return Error(ErrorCode::io, std::string("cannot start a task process: ") + std::strerror(error), spec.program);
  }
  if (pid == 0) {
    ::dup2(log, STDOUT_FILENO);
    ::dup2(log, STDERR_FILENO);
    limits.apply();
    ::execv(spec.program.c_str(), argv.data());
    static const char message[] = "scenemark: error: cannot run the task program\n";
    [[maybe_unused]] auto n = ::write(STDERR_FILENO, message, sizeof message - 1);
    ::_exit(127);
  }
  ::close(log);
  return pid;
}

std::optional<ChildExit> poll_child(pid_t pid) {
  int status = 0;
  rusage usage{};
  const pid_t done = ::wait4(pid, &status, WNOHANG, &usage);
  if (done == pid) return exit_of(status, usage);
  if (done < 0 && errno == ECHILD) return ChildExit{-1, 0, 0};  // already reaped: nothing more to learn
  return std::nullopt;
}

ChildExit wait_child(pid_t pid) {
  int status = 0;
  rusage usage{};
  pid_t done;
  do done = ::wait4(pid, &status, 0, &usage);
  while (done < 0 && errno == EINTR);
  return done == pid ? exit_of(status, usage) : ChildExit{-1, 0, 0};
}

Result<std::string> run_and_capture(const std::string& program, const std::vector<std::string>& args) {
  int out[2], err[2];
  if (::pipe2(out, O_CLOEXEC) != 0) return Error(ErrorCode::io, std::string("pipe: ") + std::strerror(errno), program);
  if (::pipe2(err, O_CLOEXEC) != 0) {
    ::close(out[0]);
    ::close(out[1]);
    return Error(ErrorCode::io, std::string("pipe: ") + std::strerror(errno), program);
  }
  auto argv = argv_of(program, args);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(out[1], STDOUT_FILENO);
    ::dup2(err[1], STDERR_FILENO);
    ::execvp(program.c_str(), argv.data());
    ::_exit(127);
  }
  ::close(out[1]);
  ::close(err[1]);
  if (pid < 0) {
    ::close(out[0]);
    ::close(err[0]);
    return Error(ErrorCode::io, std::string("cannot start: ") + std::strerror(errno), program);
  }
  // Both pipes are read in one select loop: reading one to its end first could deadlock with a
  // child that fills the other.
  std::string stdout_text, stderr_text;
  char buffer[4096];
  bool out_open = true, err_open = true;
  while (out_open || err_open) {
    fd_set read_set;
    FD_ZERO(&read_set);
    if (out_open) FD_SET(out[0], &read_set);
    if (err_open) FD_SET(err[0], &read_set);
    if (::select(std::max(out[0], err[0]) + 1, &read_set, nullptr, nullptr, nullptr) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (auto [fd, open, text] : {std::tuple{out[0], &out_open, &stdout_text}, std::tuple{err[0], &err_open, &stderr_text}}) {
      if (!*open || !FD_ISSET(fd, &read_set)) continue;
      const ssize_t n = ::read(fd, buffer, sizeof buffer);
      if (n > 0)
        text->append(buffer, static_cast<std::size_t>(n));
      else if (n == 0 || errno != EINTR)
        *open = false;
    }
  }
  ::close(out[0]);
  ::close(err[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return stdout_text;
  std::string command = program;
  for (const auto& a : args) command += " " + a;
  const std::string how = WIFEXITED(status) ? (WEXITSTATUS(status) == 127 ? "could not be run (is it installed?)"
                                                                           : "exited " + std::to_string(WEXITSTATUS(status)))
                                            : "was killed by signal " + std::to_string(WTERMSIG(status));
  while (!stderr_text.empty() && stderr_text.back() == '\n') stderr_text.pop_back();
  return Error(ErrorCode::io, command + " " + how + (stderr_text.empty() ? "" : ": " + stderr_text));
}

}  // namespace sm::dataset
