#include "tests/support/crafted_documents.hpp"

#include <xxhash.h>
#include <zstd.h>

#include <cstring>
#include <stdexcept>

#include "format/container.hpp"

namespace sm::testing {

namespace {

constexpr std::byte kMagic[8] = {std::byte{0x89}, std::byte{'S'},  std::byte{'M'},  std::byte{'K'},
                                 std::byte{'\r'}, std::byte{'\n'}, std::byte{0x1a}, std::byte{'\n'}};

template <typename T>
void put(std::vector<std::byte>& out, std::size_t at, T value) {
  std::memcpy(out.data() + at, &value, sizeof value);
}

}  // namespace

std::vector<StoredSection> stored_sections(std::span<const std::byte> image) {
  auto table = format::read_section_table(image);
  if (!table) throw std::runtime_error(table.error().what());
  std::vector<StoredSection> out;
  for (const auto& e : table->entries) {
    const auto stored = image.subspan(e.offset, e.stored_size);
    out.push_back({e.kind, {stored.begin(), stored.end()}, e.raw_size});
  }
  return out;
}

std::vector<std::byte> crafted_file(const std::vector<CraftedEntry>& entries, std::span<const std::byte> body) {
  const std::size_t table_end = 40 + 48 * entries.size();
  std::vector<std::byte> out(table_end);
  out.insert(out.end(), body.begin(), body.end());
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const auto& e = entries[i];
    const std::size_t at = 40 + 48 * i;
    const std::uint64_t offset = table_end + e.offset;
    put<std::uint32_t>(out, at, e.kind);
    put<std::uint32_t>(out, at + 4, 1);
    put<std::uint64_t>(out, at + 8, offset);
    put<std::uint64_t>(out, at + 16, e.stored_size);
    put<std::uint64_t>(out, at + 24, e.raw_size);
    const bool inside = offset + e.stored_size <= out.size();
    put<std::uint64_t>(out, at + 32, inside ? XXH3_64bits(out.data() + offset, e.stored_size) : 0);
    put<std::uint64_t>(out, at + 40, 0);
  }
  std::memcpy(out.data(), kMagic, 8);
  put<std::uint32_t>(out, 8, format::kFormatVersion);
  put<std::uint32_t>(out, 12, 0);
  put<std::uint32_t>(out, 16, static_cast<std::uint32_t>(entries.size()));
  put<std::uint32_t>(out, 20, 0);
  put<std::uint64_t>(out, 24, XXH3_64bits(out.data() + 40, table_end - 40));
  put<std::uint64_t>(out, 32, XXH3_64bits(out.data(), 32));
  return out;
}

std::vector<std::byte> crafted_file(const std::vector<StoredSection>& sections) {
  std::vector<CraftedEntry> entries;
  std::vector<std::byte> body;
  for (const auto& s : sections) {
    entries.push_back({s.kind, body.size(), s.stored.size(), s.raw_size});
    body.insert(body.end(), s.stored.begin(), s.stored.end());
  }
  return crafted_file(entries, body);
}

std::vector<std::byte> zstd_frame(std::span<const std::byte> raw) {
  std::vector<std::byte> out(ZSTD_compressBound(raw.size()));
  const std::size_t n = ZSTD_compress(out.data(), out.size(), raw.data(), raw.size(), 3);
  if (ZSTD_isError(n)) throw std::runtime_error("zstd cannot compress");
  out.resize(n);
  return out;
}

std::vector<std::byte> with_claimed_size(std::vector<std::byte> frame, std::uint64_t claimed) {
  // Frame header (RFC 8878 §3.1.1.1): magic, descriptor, [window descriptor], [dictionary id],
  // content size.
  const auto descriptor = static_cast<std::uint8_t>(frame.at(4));
  const unsigned size_flag = descriptor >> 6, single_segment = (descriptor >> 5) & 1, dict_flag = descriptor & 3;
  const std::size_t at = 5 + (single_segment ? 0 : 1) + (dict_flag == 0 ? 0 : dict_flag == 3 ? 4 : dict_flag);
  if (size_flag == 2) {
    if (claimed > 0xffffffffu) throw std::runtime_error("a 4-byte content size cannot claim that much");
    put<std::uint32_t>(frame, at, static_cast<std::uint32_t>(claimed));
  } else if (size_flag == 3) {
    put<std::uint64_t>(frame, at, claimed);
  } else {
    throw std::runtime_error("the frame records its size in fewer than 4 bytes");
  }
  return frame;
}

std::vector<std::byte> capnp_message(std::vector<std::uint64_t> words, std::size_t padding) {
  words.resize(words.size() + padding, 0);
  std::vector<std::byte> out(8 + words.size() * 8);
  put<std::uint32_t>(out, 0, 0);  // one segment
  put<std::uint32_t>(out, 4, static_cast<std::uint32_t>(words.size()));
  std::memcpy(out.data() + 8, words.data(), words.size() * 8);
  return out;
}

std::uint64_t struct_pointer(std::int32_t offset, std::uint16_t data_words, std::uint16_t pointers) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(offset) << 2)) | (std::uint64_t{data_words} << 32) |
         (std::uint64_t{pointers} << 48);
}

std::uint64_t list_pointer(std::int32_t offset, std::uint8_t element_size, std::uint32_t count) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(offset) << 2) | 1) |
         (std::uint64_t{element_size} << 32) | (std::uint64_t{count} << 35);
}

std::uint64_t composite_tag(std::uint32_t count, std::uint16_t data_words, std::uint16_t pointers) {
  return (std::uint64_t{count} << 2) | (std::uint64_t{data_words} << 32) | (std::uint64_t{pointers} << 48);
}

std::vector<std::byte> empty_struct_list_message(std::uint16_t pointers, std::uint16_t field, std::uint32_t count) {
  // word 0: root → the struct at word 1; its pointers at words 1 …; the list's tag right after.
  std::vector<std::uint64_t> words{struct_pointer(0, 0, pointers)};
  for (std::uint16_t p = 0; p < pointers; ++p) words.push_back(0);
  const std::size_t tag_at = words.size();
  words[1 + field] = list_pointer(static_cast<std::int32_t>(tag_at - (2 + field)), 7, 0);
  words.push_back(composite_tag(count, 0, 0));
  // Cap'n Proto charges each zero-sized element one word of the traversal limit (4 × words),
  // so the message is padded to count / 4 words; a few KB of noise in the padding keeps the
  // frame's ratio inside FMT-4's 16,384, as a careful attacker would (the 2.4 KB file).
  const std::size_t padding = count / 4 + 1024;
  std::uint64_t x = 0x9e3779b97f4a7c15ull;
  for (std::size_t i = 0; i < padding / 2048 + 512; ++i) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    words.push_back(x);
  }
  return capnp_message(std::move(words), padding);
}

}  // namespace sm::testing
