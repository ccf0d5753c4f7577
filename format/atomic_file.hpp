#pragma once
// Writing a file so that readers see either the old content or the new, never a mix:
// write a temporary file beside the target, fsync it, rename it over the target, fsync the
// directory (FMT-20).

#include <filesystem>
#include <functional>
#include <span>
#include <string>

#include "model/error.hpp"

namespace sm::format {

// Calls `write` with a file descriptor open on a temporary file beside `target`; on success
// the temporary replaces `target` atomically. On any failure `target` is untouched and the
// temporary is removed.
Status write_atomically(const std::filesystem::path& target, const std::function<Status(int fd)>& write);

// While one is alive on this thread, write_atomically leaves the flushing to whoever made it:
// the files of a staged folder (format/staged_folder) are made durable by one syncfs before the
// folder is renamed into place, instead of two fsyncs a file (a dataset task writes dozens, and
// two tasks' fsyncs queue behind each other in the filesystem's journal).
class DeferredFlush {
 public:
  DeferredFlush();
  ~DeferredFlush();
  DeferredFlush(const DeferredFlush&) = delete;
  DeferredFlush& operator=(const DeferredFlush&) = delete;
  static bool active();

 private:
  bool outer_;
};

// Flushes the whole filesystem `path` lies on (syncfs): what a DeferredFlush left unflushed.
Status flush_filesystem(const std::filesystem::path& path);

// Writes all of `bytes` to `fd`, retrying short writes; the error names `what`.
Status write_all(int fd, std::span<const std::byte> bytes, const std::string& what);

// Reads the whole file (bounded by `max_bytes`); the error names the path.
Result<std::string> read_file(const std::filesystem::path& path, std::size_t max_bytes = std::size_t{1} << 34);

}  // namespace sm::format
