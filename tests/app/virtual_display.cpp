#include "tests/app/virtual_display.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace sm::testing {

namespace {
using Clock = std::chrono::steady_clock;

pid_t spawn(const std::string& program, const std::vector<std::string>& args, const std::vector<std::string>& env,
            const std::filesystem::path& stderr_file) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, stderr_file.empty() ? "/dev/null" : stderr_file.c_str(),
                                   O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::vector<char*> argv{const_cast<char*>(program.c_str())};
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::vector<char*> envp;
  for (const auto& e : env) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, program.c_str(), &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + program);
  return pid;
}

std::vector<std::string> merged_environment(const std::map<std::string, std::string>& extra) {
  std::map<std::string, std::string> all;
  for (char** e = environ; *e; ++e) {
    const std::string entry = *e;
    const auto eq = entry.find('=');
    if (eq != std::string::npos) all[entry.substr(0, eq)] = entry.substr(eq + 1);
  }
  for (const auto& [k, v] : extra) all[k] = v;
  std::vector<std::string> out;
  for (const auto& [k, v] : all) out.push_back(k + "=" + v);
  return out;
}
}  // namespace

VirtualDisplay::VirtualDisplay(std::chrono::seconds timeout) {
  for (int n = 90; n < 190; ++n) {
    const std::string lock = "/tmp/.X" + std::to_string(n) + "-lock";
    const std::string socket = "/tmp/.X11-unix/X" + std::to_string(n);
    if (std::filesystem::exists(lock) || std::filesystem::exists(socket)) continue;
    name_ = ":" + std::to_string(n);
    pid_ = spawn("Xvfb", {name_, "-screen", "0", "1600x1000x24", "-nolisten", "tcp", "-noreset"},
                 merged_environment({}), {});
    const auto deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
      if (std::filesystem::exists(socket)) return;
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) break;  // lost a race for the number: next
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    if (::kill(pid_, 0) == 0 && std::filesystem::exists(socket)) return;
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
  throw std::runtime_error("Xvfb did not start on any display :90 … :189");
}

VirtualDisplay::~VirtualDisplay() {
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    ::waitpid(pid_, nullptr, 0);
  }
}

Child::Child(const std::string& program, const std::vector<std::string>& args,
             const std::map<std::string, std::string>& env, const std::filesystem::path& stderr_file)
    : stderr_file_(stderr_file) {
  pid_ = spawn(program, args, merged_environment(env), stderr_file);
}

Child::~Child() {
  if (!reaped_) kill_now();
}

bool Child::running() {
  if (reaped_) return false;
  if (::waitpid(pid_, &status_, WNOHANG) == pid_) reaped_ = true;
  return !reaped_;
}

void Child::kill_now() {
  if (reaped_) return;
  ::kill(pid_, SIGKILL);
  ::waitpid(pid_, &status_, 0);
  reaped_ = true;
}

std::string Child::read_err() const {
  std::ifstream in(stderr_file_);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

ChildOutcome Child::wait(std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  ChildOutcome out;
  while (running() && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  out.finished = !running() || reaped_;
  if (running()) {
    kill_now();
    out.finished = false;
  }
  if (WIFEXITED(status_)) out.exit_code = WEXITSTATUS(status_);
  if (WIFSIGNALED(status_)) out.signal = WTERMSIG(status_);
  out.err = read_err();
  return out;
}

std::map<std::string, std::string> gui_environment(const VirtualDisplay& display) {
  return {{"DISPLAY", display.name()},
          {"LIBGL_ALWAYS_SOFTWARE", "1"},
          {"GDK_BACKEND", "x11"},
          {"NO_AT_BRIDGE", "1"},
          {"GTK_A11Y", "none"},
          {"WAYLAND_DISPLAY", ""},
          {"SCENEMARK_AUTHOR", "app-tester"}};
}

bool wait_for_file(const std::filesystem::path& path, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    if (std::filesystem::exists(path)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return std::filesystem::exists(path);
}

}  // namespace sm::testing
