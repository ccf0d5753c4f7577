#pragma once
// A small writer of hostile .smk files (spec/format.md FMT-5 … FMT-7): the container's header
// and table written by hand around chosen bytes, and Cap'n Proto messages written word by word,
// so a test can make what our writer never would (repeated or overlapping sections, frames that
// claim more than they hold, lists of millions of empty structs) without committing binaries.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace sm::testing {

// One table entry; `offset` counts from the first byte after the table.
struct CraftedEntry {
  std::uint32_t kind = 0;
  std::uint64_t offset = 0, stored_size = 0, raw_size = 0;
};

// A section of a file our writer made: its kind, stored bytes (one zstd frame) and raw size.
struct StoredSection {
  std::uint32_t kind = 0;
  std::vector<std::byte> stored;
  std::uint64_t raw_size = 0;
};

// The sections of a file image (read with the library's own table reader).
std::vector<StoredSection> stored_sections(std::span<const std::byte> image);

// A container around `body`: header, the given table (checksums computed), then `body`.
std::vector<std::byte> crafted_file(const std::vector<CraftedEntry>& entries, std::span<const std::byte> body);
// The sections laid out one after another, each entry naming its own bytes.
std::vector<std::byte> crafted_file(const std::vector<StoredSection>& sections);

// One zstd frame of `raw`, with its content size.
std::vector<std::byte> zstd_frame(std::span<const std::byte> raw);
// `frame` with its header's content size field set to `claimed` (the frame must record a 4- or
// 8-byte size): a frame that claims more than it holds.
std::vector<std::byte> with_claimed_size(std::vector<std::byte> frame, std::uint64_t claimed);

// A single-segment Cap'n Proto message (flat-array form) of `words`, padded with `padding`
// zero words (which zstd stores in a few bytes) so the traversal limit admits large lists.
std::vector<std::byte> capnp_message(std::vector<std::uint64_t> words, std::size_t padding = 0);
// Pointer words.
std::uint64_t struct_pointer(std::int32_t offset, std::uint16_t data_words, std::uint16_t pointers);
std::uint64_t list_pointer(std::int32_t offset, std::uint8_t element_size, std::uint32_t count);
// The tag word of an inline-composite list: `count` elements of the given struct size.
std::uint64_t composite_tag(std::uint32_t count, std::uint16_t data_words, std::uint16_t pointers);

// A root struct of `pointers` pointer fields whose field `field` is a list of `count` empty
// (zero-sized) structs: History.changes (field 1 of 2), Segmentations.items (field 0 of 1).
std::vector<std::byte> empty_struct_list_message(std::uint16_t pointers, std::uint16_t field, std::uint32_t count);

}  // namespace sm::testing
