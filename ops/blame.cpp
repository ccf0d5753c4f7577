#include "ops/blame.hpp"

#include <map>
#include <variant>

namespace sm::ops {

namespace {

struct Touch {
  const Change* change = nullptr;
  std::size_t index = 0;
  bool via_merge = false;
};

// The regions and labels one op changes.
template <typename Visit>
void touched(const Op& op, Visit&& visit) {
  std::visit(
      [&](const auto& o) {
        using T = std::decay_t<decltype(o)>;
        if constexpr (std::is_same_v<T, ReplaceSegmentation>) {
          for (const auto& r : o.after.regions) visit(r.id, LabelId::none);
        } else if constexpr (std::is_same_v<T, AssignSupervertices>) {
          for (const auto r : o.from) visit(r, LabelId::none);
          for (const auto r : o.to) visit(r, LabelId::none);
        } else if constexpr (std::is_same_v<T, CreateRegion> || std::is_same_v<T, DeleteRegion>) {
          visit(o.region.id, LabelId::none);
        } else if constexpr (std::is_same_v<T, SetRegionLabel> || std::is_same_v<T, SetRegionNote>) {
          visit(o.region, LabelId::none);
        } else if constexpr (std::is_same_v<T, CreateLabel> || std::is_same_v<T, DeleteLabel>) {
          visit(RegionId::none, o.label.id);
        } else if constexpr (std::is_same_v<T, RenameLabel> || std::is_same_v<T, RecolorLabel> ||
                             std::is_same_v<T, SetLabelClasses>) {
          visit(RegionId::none, o.label);
        }
      },
      op);
}

// Records, for every entity `change` touches, who touched it: the change itself, or, for a merge,
// the last merged change that touched the entity (MRG-40).
void record(const Change& change, std::size_t index, bool via_merge, std::map<RegionId, Touch>& regions,
            std::map<LabelId, Touch>& labels) {
  std::map<RegionId, Touch> merged_regions;
  std::map<LabelId, Touch> merged_labels;
  for (const Change& m : change.merged) record(m, index, true, merged_regions, merged_labels);
  for (const Op& op : change.ops)
    touched(op, [&](RegionId r, LabelId l) {
      if (r != RegionId::none) {
        const auto it = merged_regions.find(r);
        regions[r] = it != merged_regions.end() ? it->second : Touch{&change, index, via_merge};
      }
      if (l != LabelId::none) {
        const auto it = merged_labels.find(l);
        labels[l] = it != merged_labels.end() ? it->second : Touch{&change, index, via_merge};
      }
    });
}

BlameLine line(std::string entity, const Touch& t) {
  BlameLine b;
  b.entity = std::move(entity);
  if (t.change) {
    b.change_id = t.change->id.to_string();
    b.author = t.change->author;
    b.title = t.change->title;
    b.time_ms = t.change->time_ms;
  }
  b.change_index = t.index;
  b.via_merge = t.via_merge;
  return b;
}

}  // namespace

std::vector<BlameLine> blame(const History& history) {
  std::map<RegionId, Touch> regions;
  std::map<LabelId, Touch> labels;
  for (std::size_t i = 0; i < history.changes().size(); ++i) record(history.changes()[i], i, false, regions, labels);
  const auto& doc = history.current();
  std::vector<BlameLine> out;
  for (const RegionId id : doc.region_ids_sorted()) {
    auto b = line("region " + model::id_to_hex(raw(id)), regions[id]);
    b.region = id;
    out.push_back(std::move(b));
  }
  for (const auto& [id, label] : doc.labels()) {
    auto b = line("label " + label.name, labels[id]);
    b.label = id;
    out.push_back(std::move(b));
  }
  return out;
}

}  // namespace sm::ops
