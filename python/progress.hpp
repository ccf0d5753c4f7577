#pragma once
// The optional progress callback of the long functions: progress(stage, done, total), called with
// the GIL taken from whichever thread does the work, while the caller's thread runs without it.
// An exception the callback raises stops the work where it can stop (`cancel`) and is raised again
// to the caller.

#include <pybind11/pybind11.h>

#include <atomic>
#include <cstddef>
#include <mutex>
#include <optional>

namespace sm::python {

class ProgressCallback {
 public:
  explicit ProgressCallback(pybind11::object callback) : callback_(std::move(callback)) {}
  ProgressCallback(const ProgressCallback&) = delete;
  ProgressCallback& operator=(const ProgressCallback&) = delete;

  // Callable with or without the GIL held.
  void operator()(const char* stage, std::size_t done, std::size_t total);
  // Raised by the callback: the work should stop.
  const std::atomic<bool>& cancel() const { return failed_; }
  // Raises what the callback raised, if it did (the GIL held).
  void rethrow();

 private:
  pybind11::object callback_;
  std::mutex mutex_;  // one call at a time
  std::atomic<bool> failed_{false};
  std::optional<pybind11::error_already_set> error_;
};

}  // namespace sm::python
