#pragma once
// File names of a ScanNet scan folder, shared by the ScanNet importer and exporter (format/ only).

#include <cstdint>
#include <filesystem>
#include <string>

namespace sm::format::scannet_names {

inline constexpr const char* kMeshSuffix = "_vh_clean_2.ply";
inline constexpr const char* kSegsSuffix = "_vh_clean_2.0.010000.segs.json";
inline constexpr const char* kAggregationSuffix = ".aggregation.json";
inline constexpr const char* kLabelsSuffix = "_vh_clean_2.labels.ply";
inline constexpr std::uint32_t kNone = 0xFFFFFFFFu;

inline std::string file_name(const std::filesystem::path& p) { return p.filename().string(); }

}  // namespace sm::format::scannet_names
