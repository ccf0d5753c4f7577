#include "app/background_job.hpp"

namespace sm::app {

BackgroundJob::BackgroundJob(std::function<void(Control&)> work) {
  worker_ = std::thread([this, work = std::move(work)] { work(control_); });
}

BackgroundJob::~BackgroundJob() {
  cancel();
  if (worker_.joinable()) worker_.join();
}

double BackgroundJob::fraction() const {
  const std::size_t total = control_.total.load(std::memory_order_relaxed);
  if (total == 0) return 0;
  return static_cast<double>(control_.done.load(std::memory_order_relaxed)) / static_cast<double>(total);
}

}  // namespace sm::app
