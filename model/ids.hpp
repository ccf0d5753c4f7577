#pragma once
// Identities of document entities. Region, label and frame ids are 64-bit values derived from the
// id of the change that created the entity, so two annotators never mint the same id and an id is
// never reused once its entity is gone (only an undo brings the same entity back).

#include <compare>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace sm::model {

enum class RegionId : std::uint64_t { none = 0 };
enum class LabelId : std::uint64_t { none = 0 };
enum class FrameId : std::uint64_t { none = 0 };

constexpr std::uint64_t raw(RegionId id) { return static_cast<std::uint64_t>(id); }
constexpr std::uint64_t raw(LabelId id) { return static_cast<std::uint64_t>(id); }
constexpr std::uint64_t raw(FrameId id) { return static_cast<std::uint64_t>(id); }

// Index of a supervertex within the current segmentation (dense, 0 … S−1).
using SupervertexIndex = std::uint32_t;
using VertexIndex = std::uint32_t;

// A 128-bit globally unique id (random, RFC 4122 version 4 layout).
struct Uuid {
  std::uint64_t hi = 0;
  std::uint64_t lo = 0;

  bool is_nil() const { return hi == 0 && lo == 0; }
  auto operator<=>(const Uuid&) const = default;
  std::string to_string() const;  // 8-4-4-4-12 lowercase hex
  static std::optional<Uuid> parse(std::string_view text);
  // Shapes 128 random bits into a version 4 UUID.
  static Uuid from_random_bits(std::uint64_t hi, std::uint64_t lo);
};

// Entity id number `ordinal` minted by the change `change`. Never returns 0 (`none`).
std::uint64_t derive_entity_id(const Uuid& change, std::uint32_t ordinal);

// Short printable form of an entity id: 16 hex digits.
std::string id_to_hex(std::uint64_t id);
std::optional<std::uint64_t> id_from_hex(std::string_view text);

}  // namespace sm::model

template <>
struct std::hash<sm::model::Uuid> {
  std::size_t operator()(const sm::model::Uuid& u) const noexcept { return u.hi ^ (u.lo * 0x9E3779B97F4A7C15ull); }
};
