#pragma once
// ScanNet's annotation files as they are on disk, read and written without interpreting them
// (that is scannet_interop's job): `*.segs.json` (vertex → segment id) and `*.aggregation.json`
// (segment groups with a free-text label). spec/interop.md, IO-1 … IO-29.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "model/error.hpp"
#include "model/huge_allocator.hpp"

namespace sm::format {

struct ScannetSegs {
  std::string params_json;                 // `params` as compact JSON, kept opaque ("" when absent)
  std::string scene_id;                    // as written
  model::HugeVector<std::int64_t> seg_indices;  // one segment id per vertex
  std::vector<std::string> warnings;       // "<file>: <entry>: …"
};

struct ScannetSegGroup {
  std::int64_t id = 0;
  std::optional<std::int64_t> object_id;
  std::string label;
  std::vector<std::int64_t> segments;
};

struct ScannetAggregation {
  std::string scene_id, app_id, segments_file;
  std::vector<ScannetSegGroup> groups;
  std::vector<std::string> warnings;
};

// A file that is not JSON, lacks segIndices, or holds a value of the wrong type is a
// corrupt_data error whose context names the file and the byte or the entry
// ("segGroups[3].segments[2]"). Values that are usable but unusual (params or segment ids as
// strings, repeated keys) are accepted and reported in `warnings`.
Result<ScannetSegs> read_scannet_segs(const std::filesystem::path& path);
Result<ScannetAggregation> read_scannet_aggregation(const std::filesystem::path& path);
// The same from text in memory; `source` names it in errors and warnings (the fuzzers' entry).
Result<ScannetSegs> parse_scannet_segs(std::string_view text, const std::filesystem::path& source);
Result<ScannetAggregation> parse_scannet_aggregation(std::string_view text, const std::filesystem::path& source);

// Writers, atomic. `params_json` empty writes `{}`.
Status write_scannet_segs(const std::filesystem::path& path, const std::string& params_json, const std::string& scene_id,
                          std::span<const std::int64_t> seg_indices);
Status write_scannet_aggregation(const std::filesystem::path& path, const ScannetAggregation& aggregation);

}  // namespace sm::format
