#pragma once
// The list budget of one file (spec/format.md FMT-7): a few bytes of zstd can claim millions of
// empty structs (changes, ops, regions, labels, frames, masks, tiles, metadata entries,
// segmentations, …), each far larger once decoded than in the file, so the element count a file
// may decode to is tied to its size.

#include <cstdint>

#include "model/error.hpp"

namespace sm::format {

class DecodeBudget {
 public:
  static constexpr std::uint64_t kFloor = std::uint64_t{1} << 16;
  static constexpr std::uint64_t kPerFileByte = 16;
  explicit DecodeBudget(std::uint64_t file_bytes) : left_(kFloor + kPerFileByte * file_bytes), file_bytes_(file_bytes) {}
  // Charges `elements` for the list named `what`; an error once the budget is spent.
  Status take(std::uint64_t elements, const char* what);

 private:
  std::uint64_t left_;
  std::uint64_t file_bytes_;
};

}  // namespace sm::format
