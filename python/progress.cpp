#include "python/progress.hpp"

namespace py = pybind11;

namespace sm::python {

void ProgressCallback::operator()(const char* stage, std::size_t done, std::size_t total) {
  if (callback_.is_none() || failed_) return;
  std::lock_guard lock(mutex_);
  py::gil_scoped_acquire gil;
  try {
    callback_(stage, done, total);
  } catch (py::error_already_set& e) {
    error_.emplace(std::move(e));
    failed_ = true;
  }
}

void ProgressCallback::rethrow() {
  if (error_) {
    py::error_already_set e = std::move(*error_);
    error_.reset();
    throw e;
  }
}

}  // namespace sm::python
