#include "format/mask_export.hpp"

#include <algorithm>

#include "format/image_io.hpp"
#include "format/label_png.hpp"
#include "format/staged_folder.hpp"
#include "ops/scannet_categories.hpp"

namespace sm::format {

LabelClasses label_classes(const model::Label& label, const LabelTable* table) {
  LabelClasses c{label.nyu40_id, label.scannet_id};
  if (c.nyu40 && c.scannet) return c;
  if (table)
    if (const auto* row = table->find(label.name)) {
      if (!c.nyu40) c.nyu40 = row->nyu40_id;
      if (!c.scannet) c.scannet = row->scannet_id;
    }
  if (const auto builtin = ops::scannet_category(label.name)) {
    if (!c.nyu40) c.nyu40 = builtin->nyu40_id;
    if (!c.scannet) c.scannet = builtin->scannet_id;
  }
  return c;
}

Result<std::size_t> write_scannet_masks(const std::filesystem::path& out, const model::Document& doc,
                                        const std::map<model::RegionId, std::int64_t>& object_of,
                                        const LabelTable* table, WarningList& warnings) {
  if (doc.masks().empty()) return std::size_t{0};
  std::filesystem::create_directories(out / "label");
  std::filesystem::create_directories(out / "instance");
  std::map<model::LabelId, int> scannet_of;
  for (const auto& [id, label] : doc.labels()) scannet_of[id] = std::min(label_classes(label, table).scannet.value_or(0), 0xFFFF);
  std::size_t frames = 0;
  for (const auto& [frame, mask] : doc.masks()) {
    const std::size_t position = *doc.frame_position(frame);
    const auto pixels = mask.to_pixels();
    std::vector<std::uint16_t> label(pixels.size(), 0);
    std::vector<std::uint8_t> instance(pixels.size(), 0);
    for (std::size_t p = 0; p < pixels.size(); ++p) {
      const auto object = object_of.find(pixels[p]);
      if (object == object_of.end()) continue;  // void, stale, or an unlabelled region
      label[p] = static_cast<std::uint16_t>(scannet_of[doc.region(pixels[p])->annotation.label]);
      if (object->second < 254) instance[p] = static_cast<std::uint8_t>(object->second + 1);
      else warnings.add("instance beyond 254", "frame " + std::to_string(position) + ": segGroup " + std::to_string(object->second) +
                                                   " is beyond the 254 objects an 8-bit instance PNG holds; written as 0");
    }
    const std::string name = std::to_string(position) + ".png";
    SM_TRY(write_png16(out / "label" / name, static_cast<int>(mask.width()), static_cast<int>(mask.height()), label));
    SM_TRY(write_png8(out / "instance" / name, static_cast<int>(mask.width()), static_cast<int>(mask.height()), instance));
    ++frames;
  }
  return frames;
}

Result<std::size_t> write_scenenn_masks(const std::filesystem::path& out, const model::Document& doc,
                                        const std::map<model::RegionId, std::int64_t>& object_of) {
  if (doc.masks().empty()) return std::size_t{0};
  std::filesystem::create_directories(out / "label");
  std::size_t frames = 0;
  for (const auto& [frame, mask] : doc.masks()) {
    const auto pixels = mask.to_pixels();
    LabelImage image{static_cast<int>(mask.width()), static_cast<int>(mask.height()), std::vector<std::uint32_t>(pixels.size(), 0)};
    for (std::size_t p = 0; p < pixels.size(); ++p)
      if (const auto object = object_of.find(pixels[p]); object != object_of.end())
        image.pixels[p] = static_cast<std::uint32_t>(object->second + 1);
    SM_TRY(write_packed_label_png(out / "label" / (std::to_string(*doc.frame_position(frame)) + ".png"), image));
    ++frames;
  }
  return frames;
}

Result<MaskExportReport> write_mask_folder(const std::filesystem::path& dir, const model::Document& doc,
                                           const MaskExportOptions& options) {
  if (doc.masks().empty()) return Error(ErrorCode::precondition, "the document has no masks to export (run project first)");
  MaskExportReport report;
  WarningList warnings;
  const auto object_of = export_object_ids(doc);
  report.objects = object_of.size();
  if (object_of.empty()) warnings.add("no labels", "no region is labelled: every instance and label pixel is written as 0");
  Status written = write_folder_atomically(dir, options.overwrite, [&](const std::filesystem::path& out) -> Status {
    auto frames = options.packing == MaskPacking::scannet ? write_scannet_masks(out, doc, object_of, options.table, warnings)
                                                          : write_scenenn_masks(out, doc, object_of);
    if (!frames) return frames.error();
    report.frames = *frames;
    return {};
  });
  if (!written) return written.error();
  report.warnings = warnings.take();
  return report;
}

}  // namespace sm::format
