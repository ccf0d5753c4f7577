#pragma once
// What `regions` lists: one row per region, for any front end to print as text or JSON.

#include <Eigen/Geometry>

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

}  // namespace sm::ops
