#pragma once
// Byte transforms that make bulk arrays compress well before zstd sees them (spec/format.md,
// FMT-11): floats and ids compress far better with their bytes grouped by significance, and
// face indices, which mostly grow slowly, as zigzag deltas.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "model/error.hpp"
#include "model/huge_allocator.hpp"

namespace sm::format {

enum class ArrayCodec : std::uint8_t { raw = 0, shuffled = 1, delta_shuffled = 2 };

// Encodes `count` elements of `element_size` bytes each into `out`, which holds count ×
// element_size bytes (the Cap'n Proto blob itself: no buffer in between). delta_shuffled needs
// element_size 4.
void encode_array(const void* data, std::size_t count, std::size_t element_size, ArrayCodec codec, std::span<std::byte> out);

// Decodes into `out` (count × element_size bytes); the error names `what` when the sizes
// disagree or the codec is unknown.
Status decode_array(std::span<const std::byte> bytes, std::uint8_t codec, std::size_t count, std::size_t element_size,
                    void* out, const std::string& what);

}  // namespace sm::format
