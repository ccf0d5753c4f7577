#pragma once
// What the app's tests and benchmark need to run a GUI without a screen: an Xvfb server on a
// free display number (started by the test itself, with a timeout), and child processes with
// their own environment, output files, deadlines and SIGKILL.

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace sm::testing {

class VirtualDisplay {
 public:
  // Starts Xvfb on the first free display from :90 up; throws std::runtime_error when it does
  // not come up within `timeout`.
  explicit VirtualDisplay(std::chrono::seconds timeout = std::chrono::seconds(15));
  ~VirtualDisplay();
  VirtualDisplay(const VirtualDisplay&) = delete;
  VirtualDisplay& operator=(const VirtualDisplay&) = delete;
  const std::string& name() const { return name_; }  // ":93"

 private:
  std::string name_;
  pid_t pid_ = -1;
};

struct ChildOutcome {
  bool finished = false;  // false: killed at the deadline
  int exit_code = -1;     // when it exited
  int signal = 0;         // when a signal ended it
  std::string err;        // its stderr
};

class Child {
 public:
  // Starts `program` with `args`; `env` entries are added to (or replace) this process's.
  Child(const std::string& program, const std::vector<std::string>& args, const std::map<std::string, std::string>& env,
        const std::filesystem::path& stderr_file);
  ~Child();  // kills it if still running
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  // Waits up to `timeout`; kills it (SIGKILL) if it has not exited by then.
  ChildOutcome wait(std::chrono::milliseconds timeout);
  void kill_now();  // SIGKILL and reap
  bool running();
  pid_t pid() const { return pid_; }

 private:
  std::string read_err() const;
  pid_t pid_ = -1;
  int status_ = 0;
  bool reaped_ = false;
  std::filesystem::path stderr_file_;
};

// The environment an app under Xvfb needs: the display, Mesa's software renderer, no
// accessibility bus (GTK would wait for it).
std::map<std::string, std::string> gui_environment(const VirtualDisplay& display);

// Polls until `path` exists or `timeout` passes.
bool wait_for_file(const std::filesystem::path& path, std::chrono::milliseconds timeout);

}  // namespace sm::testing
