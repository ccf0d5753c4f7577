#include "format/writer_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace sm::format {

std::filesystem::path lock_path(const std::filesystem::path& file) { return file.string() + ".lock"; }

Result<WriterLock> WriterLock::take(const std::filesystem::path& file) {
  const auto path = lock_path(file);
  int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  const bool created = fd >= 0;
  if (fd < 0 && errno == EEXIST) fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return Error(ErrorCode::io, "cannot open lock " + path.string() + ": " + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return Error(ErrorCode::conflict, file.string() + " is being edited by another process");
  }
  return WriterLock(file, fd, created);
}

WriterLock::WriterLock(WriterLock&& o) noexcept
    : file_(std::move(o.file_)), fd_(std::exchange(o.fd_, -1)), created_(o.created_) {}

WriterLock& WriterLock::operator=(WriterLock&& o) noexcept {
  if (this != &o) {
    close_fd();
    file_ = std::move(o.file_);
    fd_ = std::exchange(o.fd_, -1);
    created_ = o.created_;
  }
  return *this;
}

WriterLock::~WriterLock() { close_fd(); }

void WriterLock::close_fd() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

int WriterLock::release_fd() { return std::exchange(fd_, -1); }

void WriterLock::abandon() {
  if (fd_ >= 0 && created_) ::unlink(lock_path(file_).c_str());
  close_fd();
}

void WriterLock::remove_with_file() {
  if (fd_ >= 0) ::unlink(lock_path(file_).c_str());
  close_fd();
}

}  // namespace sm::format
