#pragma once
// The writers' lock of a file (spec/format.md FMT-43, FMT-48): an exclusive, non-blocking flock
// on FILE.lock beside it, which the kernel drops when the process ends, so a crash never leaves
// a stale lock. Documents take it to edit (DocumentStore), merges in progress to continue.

#include <filesystem>

#include "model/error.hpp"

namespace sm::format {

std::filesystem::path lock_path(const std::filesystem::path& file);

class WriterLock {
 public:
  // Takes the lock of `file`; a `conflict` error when another process holds it.
  static Result<WriterLock> take(const std::filesystem::path& file);

  WriterLock(WriterLock&& o) noexcept;
  WriterLock& operator=(WriterLock&& o) noexcept;
  WriterLock(const WriterLock&) = delete;
  WriterLock& operator=(const WriterLock&) = delete;
  ~WriterLock();  // releases the lock; the lock file stays (it holds no data)

  // Hands the lock's descriptor to an owner that closes it (a DocumentStore).
  int release_fd();
  // FMT-48: an open that failed leaves no lock file it made. The file is removed while still
  // held, so a writer that opened it meanwhile finds it locked and gives up as for any other.
  void abandon();
  // The locked file is gone (a finished or dropped merge in progress): its lock file goes too,
  // removed while still held for the same reason.
  void remove_with_file();

 private:
  WriterLock(std::filesystem::path file, int fd, bool created) : file_(std::move(file)), fd_(fd), created_(created) {}
  void close_fd();
  std::filesystem::path file_;
  int fd_ = -1;
  bool created_ = false;  // the lock file did not exist before this lock took it
};

}  // namespace sm::format
