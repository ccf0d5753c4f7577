#pragma once
// Conversion between the document's values and the generated Cap'n Proto types of
// spec/scenemark.capnp. Private to format/: nothing outside sees generated types.

#include <capnp/message.h>

#include <memory>
#include <optional>
#include <unordered_map>
#include <vector>

#include "format/array_codec.hpp"
#include "format/decode_budget.hpp"
#include "ops/change.hpp"
#include "scenemark.capnp.h"

namespace sm::format {

// Distinct segmentations of a document and its history, each stored once (FMT-12).
class SegmentationTable {
 public:
  // The position of `s` in the table, adding it when new; -1 for null.
  std::int32_t index_of(const std::shared_ptr<const model::Segmentation>& s);
  const std::vector<std::shared_ptr<const model::Segmentation>>& items() const { return items_; }

 private:
  std::unordered_map<std::uint64_t, std::int32_t> by_hash_;
  std::vector<std::shared_ptr<const model::Segmentation>> items_;
};

using Segmentations = std::vector<std::shared_ptr<const model::Segmentation>>;


void encode_array_field(schema::Array::Builder out, const void* data, std::size_t count, std::size_t element_size,
                        ArrayCodec codec);

void encode_mesh(schema::Mesh::Builder out, const model::Mesh& mesh);
Result<std::shared_ptr<const model::Mesh>> decode_mesh(schema::Mesh::Reader in);
// The arrays alone, unchecked (a deferred mesh checks them as it loads, FMT-81).
Result<model::MeshData> decode_mesh_data(schema::Mesh::Reader in);
void encode_mesh_summary(schema::MeshSummary::Builder out, const model::MeshSummary& summary);
model::MeshSummary decode_mesh_summary(schema::MeshSummary::Reader in);

void encode_segmentations(schema::Segmentations::Builder out, const Segmentations& items);
// Every segmentation must cover `vertex_count` vertices (FMT-7), the ones no state uses too.
Result<Segmentations> decode_segmentations(schema::Segmentations::Reader in, std::optional<std::size_t> vertex_count,
                                           DecodeBudget& budget);

// A document's state without its mesh.
void encode_state(schema::State::Builder out, const model::Document& doc, SegmentationTable& table);
Result<model::Document> decode_state(schema::State::Reader in, std::shared_ptr<const model::Mesh> mesh,
                                     const Segmentations& segmentations, DecodeBudget& budget);

void encode_change(schema::Change::Builder out, const ops::Change& change, SegmentationTable& table);
Result<ops::Change> decode_change(schema::Change::Reader in, const Segmentations& segmentations, DecodeBudget& budget);

// Reader options for a message of `words` words: the traversal limit follows the real size
// (Cap'n Proto's 64 MiB default fails on large scans), the nesting limit stays small.
capnp::ReaderOptions reader_options(std::size_t words);

}  // namespace sm::format
