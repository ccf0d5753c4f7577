#pragma once
// Long work off the UI thread (issue 9 item 6) with a progress count and a cancel flag the UI
// polls: the object search, guided merge and frame projection panels each run one. The work gets
// its own copy of whatever it reads (a model::Document copy shares the mesh), never the session,
// so the UI stays free to draw; the result comes back through `done`, which the owner hops to the
// UI thread with CallAfter — only the UI thread touches the store.

#include <atomic>
#include <cstddef>
#include <functional>
#include <thread>

namespace sm::app {

class BackgroundJob {
 public:
  struct Control {
    std::atomic<std::size_t> done{0}, total{0};
    std::atomic<bool> cancel{false};
    void progress(std::size_t d, std::size_t t) {
      total.store(t, std::memory_order_relaxed);
      done.store(d, std::memory_order_relaxed);
    }
  };
  // Runs `work(control)` on a worker thread at once.
  explicit BackgroundJob(std::function<void(Control&)> work);
  ~BackgroundJob();  // asks the work to stop, then waits for it
  BackgroundJob(const BackgroundJob&) = delete;
  BackgroundJob& operator=(const BackgroundJob&) = delete;

  void cancel() { control_.cancel.store(true); }
  bool cancelled() const { return control_.cancel.load(); }
  // Progress as a fraction 0 … 1 (0 while the total is unknown).
  double fraction() const;
  const Control& control() const { return control_; }

 private:
  Control control_;
  std::thread worker_;
};

}  // namespace sm::app
