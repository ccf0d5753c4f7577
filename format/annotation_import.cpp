#include "format/annotation_import.hpp"

#include <charconv>

#include "ops/label_set.hpp"

namespace sm::format {

namespace {

std::string encode_ids(std::uint64_t segmentation_hash, const std::vector<std::int64_t>& ids) {
  std::string text = model::id_to_hex(segmentation_hash);
  text.reserve(text.size() + ids.size() * 8);
  char buf[24];
  for (const std::int64_t id : ids) {
    text += ' ';
    text.append(buf, std::to_chars(buf, buf + sizeof buf, id).ptr);
  }
  return text;
}

}  // namespace

model::Rgb8 import_color(const std::string& name, std::optional<int> nyu40_id) {
  // REF-53: a label without a class gets its name's colour, never the grey of unlabelled surface.
  if (nyu40_id && *nyu40_id == 0) nyu40_id.reset();
  return ops::default_label_color(name, nyu40_id);
}

Status record_annotation(ops::ChangeBuilder& b, ImportedAnnotation annotation) {
  auto segmentation = model::Segmentation::create(std::move(annotation.supervertex_of_vertex));
  if (!segmentation) return segmentation.error().within("imported segmentation");
  const std::size_t supervertices = (*segmentation)->supervertex_count();

  std::vector<model::LabelId> label_ids;
  for (auto& label : annotation.labels) {
    auto id = b.create_label(label.name, import_color(label.name, label.nyu40_id), label.nyu40_id, label.scannet_id);
    if (!id) return id.error().within("label '" + label.name + "'");
    label_ids.push_back(*id);
  }
  constexpr std::uint32_t kUnassigned = 0xFFFFFFFFu;
  std::vector<std::uint32_t> region_of(supervertices, kUnassigned);
  std::vector<model::RegionAnnotation> regions;
  regions.reserve(annotation.regions.size());
  for (std::size_t r = 0; r < annotation.regions.size(); ++r) {
    const auto& region = annotation.regions[r];
    for (const auto s : region.supervertices) {
      // The importers guarantee a partition; anything else is a bug in them.
      SM_ASSERT(s < supervertices && region_of[s] == kUnassigned, "supervertex " + std::to_string(s) + " in two regions");
      region_of[s] = static_cast<std::uint32_t>(r);
    }
    regions.push_back({region.label ? label_ids.at(*region.label) : model::LabelId::none, ""});
  }
  for (std::size_t s = 0; s < supervertices; ++s)
    SM_ASSERT(region_of[s] != kUnassigned, "supervertex " + std::to_string(s) + " in no region");
  SM_TRY(b.replace_segmentation(*segmentation, region_of, regions));
  std::vector<model::FrameId> frame_ids;
  for (auto& frame : annotation.frames) {
    auto id = b.add_frame(std::move(frame));
    if (!id) return id.error().within("frame " + std::to_string(frame_ids.size()));
    frame_ids.push_back(*id);
  }
  if (!annotation.masks.empty()) {
    // The regions' fresh ids, found through a member supervertex.
    std::vector<model::RegionId> region_ids;
    for (const auto& region : annotation.regions) region_ids.push_back(b.document().region_of(region.supervertices.front()));
    for (const auto& mask : annotation.masks) {
      const model::Frame& frame = *b.document().frame(frame_ids.at(mask.frame));
      std::vector<model::RegionId> pixels(mask.region.size(), model::RegionId::none);
      for (std::size_t p = 0; p < pixels.size(); ++p)
        if (mask.region[p] != ImportedMask::kVoid) pixels[p] = region_ids.at(mask.region[p]);
      auto m = model::Mask::from_pixels(frame.intrinsics.width, frame.intrinsics.height, pixels);
      if (!m) return m.error().within("mask of frame " + std::to_string(mask.frame));
      SM_TRY(b.set_mask(frame.id, std::move(*m)));
    }
  }
  for (auto& [key, value] : annotation.metadata) SM_TRY(b.set_metadata(key, std::move(value)));
  if (!annotation.source_ids_key.empty()) {
    SM_ASSERT(annotation.source_ids.size() == supervertices, "one source id per supervertex");
    SM_TRY(b.set_metadata(annotation.source_ids_key, encode_ids((*segmentation)->content_hash(), annotation.source_ids)));
  }
  return {};
}

std::optional<std::vector<std::int64_t>> kept_source_ids(const model::Document& doc, const std::string& key) {
  const auto it = doc.metadata().find(key);
  if (it == doc.metadata().end() || !doc.is_segmented()) return std::nullopt;
  const std::string& text = it->second;
  const std::size_t space = text.find(' ');
  const auto hash = model::id_from_hex(std::string_view(text).substr(0, space));
  if (!hash || *hash != doc.segmentation()->content_hash()) return std::nullopt;
  std::vector<std::int64_t> ids;
  ids.reserve(doc.supervertex_count());
  const char* p = text.data() + (space == std::string::npos ? text.size() : space);
  const char* end = text.data() + text.size();
  while (p < end) {
    ++p;  // the space
    std::int64_t id = 0;
    const auto [next, ec] = std::from_chars(p, end, id);
    if (ec != std::errc()) return std::nullopt;
    ids.push_back(id);
    p = next;
  }
  if (ids.size() != doc.supervertex_count()) return std::nullopt;
  return ids;
}

}  // namespace sm::format
