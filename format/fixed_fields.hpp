#pragma once
// Fixed-width fields of the container and journal headers, at byte offsets, in the machine's
// (little-endian, FMT-1) byte order; unaligned access is fine through memcpy.

#include <cstddef>
#include <cstring>
#include <span>
#include <vector>

namespace sm::format {

template <typename T>
void put_field(std::vector<std::byte>& out, std::size_t at, T value) {
  std::memcpy(out.data() + at, &value, sizeof value);
}

template <typename T>
T get_field(std::span<const std::byte> in, std::size_t at) {
  T value;
  std::memcpy(&value, in.data() + at, sizeof value);
  return value;
}

}  // namespace sm::format
