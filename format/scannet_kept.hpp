#pragma once
// What a ScanNet import keeps so that exporting the document again writes the numbers and colours
// the scan came with (spec/interop.md, IO-8, IO-27): each segGroup's `id` and `objectId` — an
// existing dataset's instance PNGs hold objectId + 1 — and the colour labels.ply gave each label
// value. A group is known again by its set of vertices, so a group whose vertices are unchanged
// keeps its numbers whatever else was edited, re-segmented or relabelled; only new groups get new
// numbers, after the largest kept one.

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "model/document.hpp"

namespace sm::format {

inline constexpr const char* kScannetObjectsKey = "scannet.objects";
inline constexpr const char* kScannetLabelsPlyPaletteKey = "scannet.labels_ply_palette";

// An order-independent hash of a set of vertex indices (each mixed, then summed): sums over the
// supervertices of a region give the region's.
std::uint64_t vertex_hash(std::uint32_t vertex);

struct KeptObject {
  std::uint64_t vertices = 0;  // vertex_hash summed over the group's vertices
  std::int64_t group_id = 0, object_id = 0;
};
// "<hash hex>:<id>:<objectId> …", the metadata value.
std::string encode_kept_objects(std::span<const KeptObject> objects);
std::vector<KeptObject> decode_kept_objects(const std::string& text);

// The numbers of an export's objects: labelled regions with supervertices.
struct ExportObject {
  std::int64_t group_id = 0, object_id = 0;
};
// Regions whose vertices are a kept group's get its numbers (each kept group once); the others,
// in the order of their smallest vertex, count on from the largest kept id and objectId (from 0
// when nothing is kept, IO-22).
std::map<model::RegionId, ExportObject> export_objects(const model::Document& doc);
// objectId alone, as the 2D instance images need it.
std::map<model::RegionId, std::int64_t> export_object_ids(const model::Document& doc);

// labels.ply's colour per label value: "<value>:<rrggbb> …". Values drawn in more than one colour
// are left out.
std::string encode_palette(std::span<const std::uint32_t> labels, std::span<const model::Rgb8> colors);
std::map<std::uint32_t, model::Rgb8> decode_palette(const std::string& text);

}  // namespace sm::format
