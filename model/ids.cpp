#include "model/ids.hpp"

#include <xxhash.h>

#include <array>
#include <charconv>
#include <cstring>

namespace sm::model {

namespace {
constexpr char kHex[] = "0123456789abcdef";

void put_hex(std::string& out, std::uint64_t value, int digits) {
  for (int i = digits - 1; i >= 0; --i) out.push_back(kHex[(value >> (4 * i)) & 0xF]);
}

std::optional<std::uint64_t> parse_hex(std::string_view text) {
  if (text.empty() || text.size() > 16) return std::nullopt;
  std::uint64_t value = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value, 16);
  if (ec != std::errc{} || end != text.data() + text.size()) return std::nullopt;
  return value;
}
}  // namespace

std::string Uuid::to_string() const {
  std::string s;
  s.reserve(36);
  put_hex(s, hi >> 32, 8);
  s.push_back('-');
  put_hex(s, (hi >> 16) & 0xFFFF, 4);
  s.push_back('-');
  put_hex(s, hi & 0xFFFF, 4);
  s.push_back('-');
  put_hex(s, lo >> 48, 4);
  s.push_back('-');
  put_hex(s, lo & 0xFFFFFFFFFFFFull, 12);
  return s;
}

std::optional<Uuid> Uuid::parse(std::string_view text) {
  if (text.size() != 36 || text[8] != '-' || text[13] != '-' || text[18] != '-' || text[23] != '-')
    return std::nullopt;
  std::string digits;
  for (char c : text)
    if (c != '-') digits.push_back(c);
  if (digits.size() != 32) return std::nullopt;
  auto hi = parse_hex(std::string_view(digits).substr(0, 16));
  auto lo = parse_hex(std::string_view(digits).substr(16, 16));
  if (!hi || !lo) return std::nullopt;
  return Uuid{*hi, *lo};
}

Uuid Uuid::from_random_bits(std::uint64_t hi, std::uint64_t lo) {
  hi = (hi & ~0xF000ull) | 0x4000ull;                            // version 4
  lo = (lo & ~(0xC000ull << 48)) | (0x8000ull << 48);            // variant 10
  return Uuid{hi, lo};
}

std::uint64_t derive_entity_id(const Uuid& change, std::uint32_t ordinal) {
  std::array<unsigned char, 20> bytes{};
  std::memcpy(bytes.data(), &change.hi, 8);
  std::memcpy(bytes.data() + 8, &change.lo, 8);
  std::memcpy(bytes.data() + 16, &ordinal, 4);
  const std::uint64_t id = XXH3_64bits(bytes.data(), bytes.size());
  return id == 0 ? 1 : id;
}

std::string id_to_hex(std::uint64_t id) {
  std::string s;
  put_hex(s, id, 16);
  return s;
}

std::optional<std::uint64_t> id_from_hex(std::string_view text) { return parse_hex(text); }

}  // namespace sm::model
