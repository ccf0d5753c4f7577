#include "format/array_codec.hpp"

#include <cstring>
#include <memory>

namespace sm::format {

namespace {

void shuffle(const std::byte* in, std::size_t count, std::size_t size, std::byte* out) {
  for (std::size_t k = 0; k < size; ++k) {
    std::byte* lane = out + k * count;
    for (std::size_t i = 0; i < count; ++i) lane[i] = in[i * size + k];
  }
}

void unshuffle(const std::byte* in, std::size_t count, std::size_t size, std::byte* out) {
  if (size == 4) {  // the common case (floats, indices): let the compiler keep it in registers
    const std::byte *l0 = in, *l1 = in + count, *l2 = in + 2 * count, *l3 = in + 3 * count;
    for (std::size_t i = 0; i < count; ++i) {
      out[4 * i] = l0[i];
      out[4 * i + 1] = l1[i];
      out[4 * i + 2] = l2[i];
      out[4 * i + 3] = l3[i];
    }
    return;
  }
  for (std::size_t k = 0; k < size; ++k) {
    const std::byte* lane = in + k * count;
    for (std::size_t i = 0; i < count; ++i) out[i * size + k] = lane[i];
  }
}

std::uint32_t zigzag(std::int32_t v) { return (static_cast<std::uint32_t>(v) << 1) ^ static_cast<std::uint32_t>(v >> 31); }
std::int32_t unzigzag(std::uint32_t v) { return static_cast<std::int32_t>((v >> 1) ^ (~(v & 1) + 1)); }

}  // namespace

void encode_array(const void* data, std::size_t count, std::size_t element_size, ArrayCodec codec, std::span<std::byte> out) {
  const std::size_t bytes = count * element_size;
  SM_ASSERT(out.size() == bytes, "the encoded array's room must fit its elements");
  const auto* in = static_cast<const std::byte*>(data);
  switch (codec) {
    case ArrayCodec::raw:
      if (bytes) std::memcpy(out.data(), in, bytes);
      break;
    case ArrayCodec::shuffled:
      shuffle(in, count, element_size, out.data());
      break;
    case ArrayCodec::delta_shuffled: {
      SM_ASSERT(element_size == 4, "delta coding is for 32-bit values");
      const auto deltas = std::make_unique_for_overwrite<std::uint32_t[]>(count);
      std::uint32_t previous = 0;
      for (std::size_t i = 0; i < count; ++i) {
        std::uint32_t v;
        std::memcpy(&v, in + 4 * i, 4);
        deltas[i] = zigzag(static_cast<std::int32_t>(v - previous));
        previous = v;
      }
      shuffle(reinterpret_cast<const std::byte*>(deltas.get()), count, 4, out.data());
      break;
    }
  }
}

Status decode_array(std::span<const std::byte> bytes, std::uint8_t codec, std::size_t count, std::size_t element_size,
                    void* out, const std::string& what) {
  if (element_size == 0 || count > bytes.size() / element_size || bytes.size() != count * element_size)
    return Error(ErrorCode::corrupt_data, what + " holds " + std::to_string(bytes.size()) + " bytes for " +
                                              std::to_string(count) + " elements of " + std::to_string(element_size));
  auto* dst = static_cast<std::byte*>(out);
  switch (static_cast<ArrayCodec>(codec)) {
    case ArrayCodec::raw:
      if (!bytes.empty()) std::memcpy(dst, bytes.data(), bytes.size());
      return {};
    case ArrayCodec::shuffled:
      unshuffle(bytes.data(), count, element_size, dst);
      return {};
    case ArrayCodec::delta_shuffled: {
      if (element_size != 4) return Error(ErrorCode::corrupt_data, what + " is delta coded but not 32-bit");
      unshuffle(bytes.data(), count, 4, dst);
      std::uint32_t previous = 0;
      for (std::size_t i = 0; i < count; ++i) {
        std::uint32_t v;
        std::memcpy(&v, dst + 4 * i, 4);
        previous += static_cast<std::uint32_t>(unzigzag(v));
        std::memcpy(dst + 4 * i, &previous, 4);
      }
      return {};
    }
  }
  return Error(ErrorCode::corrupt_data, what + " uses unknown array codec " + std::to_string(codec));
}

}  // namespace sm::format
