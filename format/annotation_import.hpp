#pragma once
// What the ScanNet and SceneNN importers hand over once they have read and checked their files:
// a labelled segmentation in plain terms, recorded into a document as one change through the
// ChangeBuilder (spec/interop.md, IO-2). Also the rule that lets an exporter write back the
// supervertex ids a file came with (IO-3).

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "model/document.hpp"
#include "ops/change_builder.hpp"

namespace sm::format {

struct ImportedLabel {
  std::string name;  // unique among the labels
  std::optional<int> nyu40_id, scannet_id;
};

struct ImportedRegion {
  std::optional<std::size_t> label;  // index into labels; none = unlabelled
  std::vector<model::SupervertexIndex> supervertices;  // non-empty, each in exactly one region
};

// A 2D instance mask of one imported frame, in terms of the imported regions.
struct ImportedMask {
  static constexpr std::uint32_t kVoid = 0xFFFFFFFFu;
  std::size_t frame = 0;  // index into frames
  std::vector<std::uint32_t> region;  // per pixel, row-major: index into regions, or kVoid
};

struct ImportedAnnotation {
  model::HugeVector<model::SupervertexIndex> supervertex_of_vertex;  // dense supervertex indices
  std::vector<ImportedLabel> labels;
  std::vector<ImportedRegion> regions;
  std::vector<model::Frame> frames;  // ids are assigned on recording
  std::vector<ImportedMask> masks;   // each the size of its frame
  std::vector<std::pair<std::string, std::string>> metadata;
  // The id each supervertex had in the source file, kept under this metadata key (IO-3).
  std::string source_ids_key;
  std::vector<std::int64_t> source_ids;
};

// Adds the labels (coloured with ScanNet's NYU40 palette, grey without a class), the
// segmentation and regions (one ReplaceSegmentation), the frames and their masks, and the
// metadata to `b`.
Status record_annotation(ops::ChangeBuilder& b, ImportedAnnotation annotation);

// The source ids kept under `key`, if they still describe the document's segmentation: the key
// records the segmentation's content hash, so ids of a segmentation that was replaced since are
// never written out as if they belonged to the new one.
std::optional<std::vector<std::int64_t>> kept_source_ids(const model::Document& doc, const std::string& key);

// The colour a label gets on import: the NYU40 palette colour of its class, else mid grey.
model::Rgb8 import_color(const std::string& name, std::optional<int> nyu40_id);

}  // namespace sm::format
