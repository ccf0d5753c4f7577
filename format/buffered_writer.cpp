#include "format/buffered_writer.hpp"

#include <algorithm>
#include <cstring>

#include "format/atomic_file.hpp"

namespace sm::format {

BufferedWriter::BufferedWriter(int fd, std::string what)
    : fd_(fd), what_(std::move(what)), buffer_(std::make_unique_for_overwrite<std::byte[]>(kCapacity)) {}

void BufferedWriter::append(std::span<const std::byte> bytes) {
  while (!bytes.empty()) {
    const std::size_t n = std::min(bytes.size(), kCapacity);
    std::memcpy(next(n), bytes.data(), n);
    bytes = bytes.subspan(n);
  }
}

void BufferedWriter::drain() {
  if (status_ && used_ > 0) status_ = write_all(fd_, std::span(buffer_.get(), used_), what_);
  used_ = 0;
}

Status BufferedWriter::finish() {
  drain();
  return status_;
}

}  // namespace sm::format
