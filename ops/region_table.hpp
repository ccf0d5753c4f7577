#pragma once
// What `regions` lists: one row per region, for any front end to print as text or JSON.

#include <Eigen/Geometry>

#include <span>
#include <string>
#include <vector>

#include "model/document.hpp"

namespace sm::ops {

using model::RegionId;

struct RegionRow {
  RegionId id = RegionId::none;
  std::size_t supervertices = 0;
  std::uint64_t vertices = 0;
  std::string label;  // name; empty when unlabelled
  std::string note;
  Eigen::AlignedBox3f bounds;  // of its vertices
  std::vector<model::SupervertexIndex> members;  // ascending; filled on request
};

// Ascending by id. One pass over the vertices for the bounding boxes.
std::vector<RegionRow> region_rows(const model::Document& doc, bool with_members = false);

// A region named the way git names commits (spec/cli.md CLI-44): its 16 hex digits as `regions`
// prints them (returned as they are: whether it exists is the caller's to say), or a prefix of
// at least kMinimumIdPrefix digits that exactly one of `sorted_ids` starts with. An ambiguous
// prefix is an error listing the matches; a prefix is never zero-padded into another id.
inline constexpr std::size_t kMinimumIdPrefix = 4;
Result<RegionId> find_region_id(std::span<const RegionId> sorted_ids, const std::string& text);

}  // namespace sm::ops
