#include "tests/support/random_edits.hpp"

#include <algorithm>
#include <vector>

#include "tests/support/scenes.hpp"

namespace sm::testing {

using model::RegionId;

model::RegionId RandomEditor::random_region(const model::Document& doc) {
  auto ids = doc.region_ids_sorted();
  return ids.empty() ? RegionId::none : ids[pick(ids.size())];
}

std::string RandomEditor::edit(ops::ChangeBuilder& b) {
  const model::Document& doc = b.document();
  auto must = [](const Status& s) { SM_ASSERT(s.ok(), s.ok() ? "" : s.error().what()); };
  const std::size_t kind = pick(16);
  switch (kind) {
    case 0: {  // ReplaceSegmentation, rarely: a different block size
      if (!coin(0.1)) break;
      auto seg = block_segmentation(width_, height_, 2 + static_cast<std::uint32_t>(pick(4)));
      const std::size_t groups = 1 + pick(seg->supervertex_count());
      std::vector<std::uint32_t> region_of(seg->supervertex_count());
      for (auto& r : region_of) r = static_cast<std::uint32_t>(pick(groups));
      std::vector<model::RegionAnnotation> annotations(groups);
      must(b.replace_segmentation(seg, region_of, annotations));
      return "Resegment";
    }
    case 1: {  // merge
      if (doc.region_count() < 2) break;
      RegionId target = random_region(doc);
      std::vector<RegionId> sources;
      for (std::size_t i = 0, n = 1 + pick(4); i < n; ++i) sources.push_back(random_region(doc));
      must(b.merge_regions(target, sources));
      return "Merge regions";
    }
    case 2: {  // extract
      if (doc.supervertex_count() == 0) break;
      std::vector<model::SupervertexIndex> svs;
      for (std::size_t i = 0, n = 1 + pick(5); i < n; ++i)
        svs.push_back(static_cast<model::SupervertexIndex>(pick(doc.supervertex_count())));
      std::sort(svs.begin(), svs.end());
      svs.erase(std::unique(svs.begin(), svs.end()), svs.end());
      must(b.extract(svs).has_value() ? Status{} : Status(Error(ErrorCode::precondition, "extract")));
      return "Extract supervertices";
    }
    case 3: {  // create (and sometimes delete) an empty region
      auto id = b.create_region({model::LabelId::none, "empty " + std::to_string(counter_++)});
      must(id ? Status{} : Status(id.error()));
      if (coin(0.3)) must(b.delete_region(*id));
      return "Create region";
    }
    case 4:
    case 5: {  // label a region
      if (doc.region_count() == 0) break;
      std::vector<model::LabelId> labels{model::LabelId::none};
      for (const auto& [id, l] : doc.labels()) labels.push_back(id);
      must(b.set_region_label(random_region(doc), labels[pick(labels.size())]));
      return "Label region";
    }
    case 6: {  // note
      if (doc.region_count() == 0) break;
      must(b.set_region_note(random_region(doc), coin() ? "" : "note " + std::to_string(counter_++)));
      return "Note region";
    }
    case 7: {  // create label, sometimes delete an unused one
      auto id = b.create_label("label " + std::to_string(counter_++),
                               {static_cast<std::uint8_t>(pick(256)), static_cast<std::uint8_t>(pick(256)), 7},
                               coin() ? std::optional<int>(1 + static_cast<int>(pick(40))) : std::nullopt);
      must(id ? Status{} : Status(id.error()));
      if (coin(0.3)) must(b.delete_label(*id));
      return "Create label";
    }
    case 8: {  // rename / recolour / classes of a label
      if (doc.labels().empty()) break;
      auto it = doc.labels().begin();
      std::advance(it, static_cast<std::ptrdiff_t>(pick(doc.labels().size())));
      const model::LabelId id = it->first;
      switch (pick(3)) {
        case 0: must(b.rename_label(id, "renamed " + std::to_string(counter_++))); break;
        case 1: must(b.recolor_label(id, {static_cast<std::uint8_t>(pick(256)), 1, 2})); break;
        default: must(b.set_label_classes(id, static_cast<int>(pick(41)), static_cast<int>(pick(600)))); break;
      }
      return "Edit label";
    }
    case 9: {  // add a frame
      model::Frame f = test_frame();
      f.timestamp = static_cast<double>(counter_++);
      f.camera_to_world(0, 3) = 0.001 * static_cast<double>(pick(1000));
      auto id = b.add_frame(f, pick(doc.frames().size() + 1));
      must(id ? Status{} : Status(id.error()));
      return "Add frame";
    }
    case 10: {  // remove a frame
      if (doc.frames().empty()) break;
      must(b.remove_frame(doc.frames()[pick(doc.frames().size())].id));
      return "Remove frame";
    }
    case 11: {  // set or clear a mask
      if (doc.frames().empty()) break;
      const auto& f = doc.frames()[pick(doc.frames().size())];
      if (doc.mask(f.id) && coin(0.3)) {
        must(b.set_mask(f.id, std::nullopt));
      } else {
        must(b.set_mask(f.id, model::Mask::filled(f.intrinsics.width, f.intrinsics.height, random_region(doc))));
      }
      return "Set mask";
    }
    case 12:
    case 13: {  // paint a mask
      std::vector<model::FrameId> masked;
      for (const auto& [id, m] : doc.masks()) masked.push_back(id);
      if (masked.empty()) break;
      const model::FrameId frame = masked[pick(masked.size())];
      const model::Mask& m = *doc.mask(frame);
      std::vector<ops::ChangeBuilder::Pixel> stroke;
      const RegionId value = random_region(doc);
      for (std::size_t i = 0, n = 1 + pick(40); i < n; ++i)
        stroke.push_back({static_cast<std::uint32_t>(pick(m.width())), static_cast<std::uint32_t>(pick(m.height())), value});
      must(b.paint_mask(frame, stroke));
      return "Paint";
    }
    case 14: {  // metadata
      const std::string key = "key" + std::to_string(pick(4));
      must(b.set_metadata(key, coin(0.2) ? std::nullopt : std::optional<std::string>("v" + std::to_string(counter_++))));
      return "Set metadata";
    }
    default: {  // move supervertices to a random region
      if (doc.supervertex_count() == 0 || doc.region_count() == 0) break;
      std::vector<model::SupervertexIndex> svs;
      for (std::size_t i = 0, n = 1 + pick(8); i < n; ++i)
        svs.push_back(static_cast<model::SupervertexIndex>(pick(doc.supervertex_count())));
      std::sort(svs.begin(), svs.end());
      svs.erase(std::unique(svs.begin(), svs.end()), svs.end());
      must(b.assign(svs, random_region(doc)));
      return "Assign supervertices";
    }
  }
  must(b.set_metadata("counter", std::to_string(counter_++)));
  return "Count";
}

}  // namespace sm::testing
