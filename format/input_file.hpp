#pragma once
// Opening a file the tool reads as input (a mesh, segs.json, a pose, an XML, an image, an op log,
// a trajectory, a document): every reader goes through here, so that a FIFO, a device or a
// directory named as an input is refused with an error naming it instead of blocking forever on
// open() or read() (spec/format.md, FMT-70).

#include <filesystem>
#include <istream>
#include <memory>
#include <string>

#include "model/error.hpp"

namespace sm::format {

// A read-only descriptor on a regular file, closed when the InputFile goes.
class InputFile {
 public:
  // Opens without blocking (O_NONBLOCK: a FIFO with no writer would block open itself), checks
  // with fstat that the file is regular, then turns blocking reads back on. The error is `io`
  // naming the path and what it is ("a FIFO", "a directory", "a character device", …).
  static Result<InputFile> open(const std::filesystem::path& path);

  InputFile(InputFile&& other) noexcept;
  InputFile& operator=(InputFile&& other) noexcept;
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  ~InputFile();

  int fd() const { return fd_; }
  std::size_t size() const { return size_; }  // as fstat saw it when opened
  const std::filesystem::path& path() const { return path_; }

  // Reads the whole file into `out` (resized to fit), which must hold at least size() bytes; a
  // file that shrinks meanwhile is an error.
  Status read_into(char* out, std::size_t bytes) const;

 private:
  InputFile(int fd, std::size_t size, std::filesystem::path path) : fd_(fd), size_(size), path_(std::move(path)) {}
  int fd_ = -1;
  std::size_t size_ = 0;
  std::filesystem::path path_;
};

// An std::istream over an InputFile, for readers built on streams (OpenMesh, the op log).
class InputStream : public std::istream {
 public:
  static Result<std::unique_ptr<InputStream>> open(const std::filesystem::path& path);
  ~InputStream() override;

 private:
  struct Buffer;
  explicit InputStream(std::unique_ptr<Buffer> buffer);
  std::unique_ptr<Buffer> buffer_;
};

// What a file of mode `st_mode` is, for messages: "a FIFO", "a directory", …
std::string describe_file_type(unsigned st_mode);

}  // namespace sm::format
