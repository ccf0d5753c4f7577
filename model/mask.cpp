#include "model/mask.hpp"

#include <xxhash.h>

#include <algorithm>
#include <string>

namespace sm::model {

std::shared_ptr<const MaskTile> MaskTile::uniform(RegionId value) {
  const std::uint64_t v = raw(value);
  return std::make_shared<MaskTile>(value, std::vector<RegionId>{}, XXH3_64bits_withSeed(&v, sizeof v, 1));
}

std::shared_ptr<const MaskTile> MaskTile::dense(std::vector<RegionId> pixels) {
  SM_ASSERT(pixels.size() == kPixels, "a dense tile has " + std::to_string(kPixels) + " pixels");
  if (std::all_of(pixels.begin(), pixels.end(), [&](RegionId r) { return r == pixels[0]; })) return uniform(pixels[0]);
  const std::uint64_t hash = XXH3_64bits_withSeed(pixels.data(), pixels.size() * sizeof(RegionId), 2);
  return std::make_shared<MaskTile>(RegionId::none, std::move(pixels), hash);
}

Mask Mask::filled(std::uint32_t width, std::uint32_t height, RegionId fill) {
  Mask m(width, height, {});
  m.tiles_.assign(std::size_t{m.tiles_x()} * m.tiles_y(), MaskTile::uniform(fill));
  if (fill != RegionId::none && (width % MaskTile::kSide || height % MaskTile::kSide)) {
    // Edge tiles keep their out-of-image pixels void, so a mask has one canonical form.
    auto pixels = std::vector<RegionId>(std::size_t{width} * height, fill);
    return *from_pixels(width, height, pixels);
  }
  return m;
}

Result<Mask> Mask::from_pixels(std::uint32_t width, std::uint32_t height, std::span<const RegionId> pixels) {
  if (pixels.size() != std::size_t{width} * height)
    return Error(ErrorCode::invalid_argument, "mask of " + std::to_string(width) + "×" + std::to_string(height) +
                                                  " given " + std::to_string(pixels.size()) + " pixels");
  Mask m(width, height, {});
  const std::uint32_t tx = m.tiles_x(), ty = m.tiles_y();
  m.tiles_.reserve(std::size_t{tx} * ty);
  std::vector<RegionId> block(MaskTile::kPixels);
  for (std::uint32_t by = 0; by < ty; ++by)
    for (std::uint32_t bx = 0; bx < tx; ++bx) {
      for (std::uint32_t y = 0; y < MaskTile::kSide; ++y)
        for (std::uint32_t x = 0; x < MaskTile::kSide; ++x) {
          const std::uint32_t px = bx * MaskTile::kSide + x, py = by * MaskTile::kSide + y;
          block[y * MaskTile::kSide + x] =
              (px < width && py < height) ? pixels[std::size_t{py} * width + px] : RegionId::none;
        }
      m.tiles_.push_back(MaskTile::dense(block));
    }
  return m;
}

Result<Mask> Mask::from_tiles(std::uint32_t width, std::uint32_t height, std::vector<TilePtr> tiles) {
  Mask m(width, height, {});
  const std::size_t expected = std::size_t{m.tiles_x()} * m.tiles_y();
  if (tiles.size() != expected)
    return Error(ErrorCode::invalid_argument, "mask of " + std::to_string(width) + "×" + std::to_string(height) +
                                                  " needs " + std::to_string(expected) + " tiles, given " +
                                                  std::to_string(tiles.size()));
  for (std::size_t i = 0; i < tiles.size(); ++i)
    if (!tiles[i]) return Error(ErrorCode::invalid_argument, "mask tile " + std::to_string(i) + " is missing");
  m.tiles_ = std::move(tiles);
  return m;
}

std::vector<RegionId> Mask::to_pixels() const {
  std::vector<RegionId> out(std::size_t{width_} * height_);
  for (std::uint32_t y = 0; y < height_; ++y)
    for (std::uint32_t x = 0; x < width_; ++x) out[std::size_t{y} * width_ + x] = at(x, y);
  return out;
}

Mask Mask::with_tile(std::size_t index, TilePtr tile) const {
  Mask copy = *this;
  copy.tiles_[index] = std::move(tile);
  return copy;
}

std::uint64_t Mask::content_hash() const {
  std::vector<std::uint64_t> words;
  words.reserve(tiles_.size() + 1);
  words.push_back((std::uint64_t{width_} << 32) | height_);
  for (const auto& t : tiles_) words.push_back(t->content_hash());
  return XXH3_64bits(words.data(), words.size() * sizeof(std::uint64_t));
}

std::size_t Mask::memory_bytes() const {
  std::size_t bytes = sizeof(*this) + tiles_.size() * sizeof(TilePtr);
  for (const auto& t : tiles_) bytes += t->memory_bytes();
  return bytes;
}

bool Mask::operator==(const Mask& other) const {
  if (width_ != other.width_ || height_ != other.height_) return false;
  for (std::size_t i = 0; i < tiles_.size(); ++i) {
    const auto& a = *tiles_[i];
    const auto& b = *other.tiles_[i];
    if (&a == &b) continue;
    if (a.is_uniform() != b.is_uniform()) return false;
    if (a.is_uniform() ? a.uniform_value() != b.uniform_value()
                       : !std::equal(a.pixels().begin(), a.pixels().end(), b.pixels().begin()))
      return false;
  }
  return true;
}

}  // namespace sm::model
