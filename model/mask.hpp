#pragma once
// A 2D instance mask of one frame: each pixel names a region (RegionId::none = void).
// Stored as 32×32 tiles, each uniform or dense, immutable and shared, so painting a stroke
// changes (and the history holds) only the tiles it touched.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "model/error.hpp"
#include "model/ids.hpp"

namespace sm::model {

class MaskTile {
 public:
  static constexpr std::uint32_t kSide = 32;
  static constexpr std::uint32_t kPixels = kSide * kSide;

  static std::shared_ptr<const MaskTile> uniform(RegionId value);
  // `pixels` has kPixels entries, row-major; collapses to a uniform tile when all are equal.
  static std::shared_ptr<const MaskTile> dense(std::vector<RegionId> pixels);

  bool is_uniform() const { return pixels_.empty(); }
  RegionId uniform_value() const { return uniform_; }
  RegionId at(std::uint32_t x, std::uint32_t y) const { return pixels_.empty() ? uniform_ : pixels_[y * kSide + x]; }
  std::span<const RegionId> pixels() const { return pixels_; }
  std::uint64_t content_hash() const { return hash_; }
  std::size_t memory_bytes() const { return sizeof(*this) + pixels_.size() * sizeof(RegionId); }

  MaskTile(RegionId uniform, std::vector<RegionId> pixels, std::uint64_t hash)
      : uniform_(uniform), pixels_(std::move(pixels)), hash_(hash) {}

 private:
  RegionId uniform_ = RegionId::none;
  std::vector<RegionId> pixels_;  // empty when uniform
  std::uint64_t hash_ = 0;
};

class Mask {
 public:
  using TilePtr = std::shared_ptr<const MaskTile>;

  // A mask of the given size with every pixel `fill`.
  static Mask filled(std::uint32_t width, std::uint32_t height, RegionId fill = RegionId::none);
  // From row-major pixels (width × height entries).
  static Result<Mask> from_pixels(std::uint32_t width, std::uint32_t height, std::span<const RegionId> pixels);
  // From tiles in row-major tile order; checks the tile count.
  static Result<Mask> from_tiles(std::uint32_t width, std::uint32_t height, std::vector<TilePtr> tiles);

  std::uint32_t width() const { return width_; }
  std::uint32_t height() const { return height_; }
  std::uint32_t tiles_x() const { return (width_ + MaskTile::kSide - 1) / MaskTile::kSide; }
  std::uint32_t tiles_y() const { return (height_ + MaskTile::kSide - 1) / MaskTile::kSide; }
  std::size_t tile_count() const { return tiles_.size(); }
  const TilePtr& tile(std::size_t index) const { return tiles_[index]; }
  const std::vector<TilePtr>& tiles() const { return tiles_; }
  RegionId at(std::uint32_t x, std::uint32_t y) const {
    return tiles_[(y / MaskTile::kSide) * tiles_x() + x / MaskTile::kSide]->at(x % MaskTile::kSide, y % MaskTile::kSide);
  }
  std::vector<RegionId> to_pixels() const;

  // A copy with one tile replaced (tiles are shared, so this costs one pointer array).
  Mask with_tile(std::size_t index, TilePtr tile) const;

  std::uint64_t content_hash() const;
  std::size_t memory_bytes() const;
  bool operator==(const Mask& other) const;

 private:
  friend class DocumentEditor;
  Mask(std::uint32_t w, std::uint32_t h, std::vector<TilePtr> tiles) : width_(w), height_(h), tiles_(std::move(tiles)) {}
  std::uint32_t width_ = 0, height_ = 0;
  std::vector<TilePtr> tiles_;  // tiles_y × tiles_x; pixels beyond the image edge are none
};

}  // namespace sm::model
