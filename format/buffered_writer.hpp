#pragma once
// A file written in one pass, row by row, through a small buffer: the binary PLY writers build
// 4–50 MB files this way without holding them whole. The buffer (256 KiB, never zeroed) stays in
// the CPU's cache while the kernel copies it out. Errors are sticky: the first failed write is
// what finish() returns, and rows after it go nowhere, so the rows' loops need no checks.

#include <cstddef>
#include <memory>
#include <span>
#include <string>

#include "model/error.hpp"

namespace sm::format {

class BufferedWriter {
 public:
  static constexpr std::size_t kCapacity = std::size_t{256} << 10;

  // `what` names the file in errors.
  BufferedWriter(int fd, std::string what);

  // Room for the next `bytes` (at most kCapacity), to be filled now; what the buffer held is
  // written out first when the room is lacking.
  std::byte* next(std::size_t bytes) {
    if (kCapacity - used_ < bytes) drain();
    std::byte* row = buffer_.get() + used_;
    used_ += bytes;
    return row;
  }
  void append(std::span<const std::byte> bytes);
  // Writes what is left; the first failure of any write.
  Status finish();

 private:
  void drain();
  int fd_;
  std::string what_;
  std::unique_ptr<std::byte[]> buffer_;
  std::size_t used_ = 0;
  Status status_;
};

}  // namespace sm::format
