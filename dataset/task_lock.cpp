#include "dataset/task_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace sm::dataset {

Result<TaskLock> TaskLock::take(const std::filesystem::path& file, const std::string& what) {
  const int fd = ::open(file.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
  if (fd < 0) return Error(ErrorCode::io, std::string("cannot open the lock: ") + std::strerror(errno), file.string());
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return Error(ErrorCode::conflict, what + " is running in another process", file.string());
  }
  return TaskLock(fd);
}

TaskLock::TaskLock(TaskLock&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

TaskLock::~TaskLock() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace sm::dataset
