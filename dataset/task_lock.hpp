#pragma once
// An exclusive lock on one task for the life of the object: two attempts at one task (a requeued
// Slurm job beside a local run) must not write its folder at once (DS-12). It is an flock on
// WORK/locks/<task>.lock, so the kernel releases it when its process dies, however it dies.

#include <filesystem>
#include <string>

#include "model/error.hpp"

namespace sm::dataset {

class TaskLock {
 public:
  // A conflict error naming `what` when another process holds it.
  static Result<TaskLock> take(const std::filesystem::path& file, const std::string& what);
  TaskLock(TaskLock&& other) noexcept;
  TaskLock& operator=(TaskLock&&) = delete;
  ~TaskLock();

 private:
  explicit TaskLock(int fd) : fd_(fd) {}
  int fd_;
};

}  // namespace sm::dataset
