#include "ops/label_set.hpp"

#include <xxhash.h>

#include <set>

#include "ops/scannet_categories.hpp"
#include "ops/vertex_colors.hpp"

namespace sm::ops {

model::Rgb8 default_label_color(std::string_view name, std::optional<int> nyu40_id) {
  if (nyu40_id && *nyu40_id >= 1 && *nyu40_id <= 40) return nyu40_color(*nyu40_id);
  return id_color(XXH3_64bits(name.data(), name.size()));
}

Result<LabelId> find_label(const model::Document& doc, std::string_view name_or_id) {
  if (const auto* label = doc.label_by_name(name_or_id)) return label->id;
  if (const auto id = model::id_from_hex(name_or_id); id && doc.label(LabelId{*id})) return LabelId{*id};
  return Error(ErrorCode::not_found, "unknown label \"" + std::string(name_or_id) + "\" (see `scenemark labels list`)");
}

Result<LabelId> create_label(ChangeBuilder& b, const LabelSpec& spec) {
  if (b.document().label_by_name(spec.name))
    return Error(ErrorCode::already_exists, "a label named \"" + spec.name + "\" exists already");
  return b.create_label(spec.name, spec.color.value_or(default_label_color(spec.name, spec.nyu40_id)), spec.nyu40_id,
                        spec.scannet_id);
}

Result<LabelImport> import_labels(ChangeBuilder& b, std::span<const LabelSpec> specs) {
  LabelImport out;
  std::set<std::string, std::less<>> seen;
  for (const LabelSpec& spec : specs) {
    if (!seen.insert(spec.name).second) {
      out.duplicates.push_back(spec.name);
      continue;
    }
    const model::Label* existing = b.document().label_by_name(spec.name);
    if (!existing) {
      auto id = create_label(b, spec);
      if (!id) return id.error().within("label \"" + spec.name + "\"");
      ++out.created;
      continue;
    }
    const LabelId id = existing->id;
    bool changed = false;
    if (spec.has_classes && (existing->nyu40_id != spec.nyu40_id || existing->scannet_id != spec.scannet_id)) {
      // REF-52: a colour the label had only by default (its old class's, its name's, or the
      // grey older imports gave a label without a class) follows the new class; a colour someone
      // chose stays.
      const model::Rgb8 old = existing->color;
      const bool by_default = old == default_label_color(spec.name, existing->nyu40_id) ||
                              old == default_label_color(spec.name, std::nullopt) || old == model::Rgb8{128, 128, 128};
      SM_TRY(b.set_label_classes(id, spec.nyu40_id, spec.scannet_id));
      if (!spec.color && by_default && old != default_label_color(spec.name, spec.nyu40_id))
        SM_TRY(b.recolor_label(id, default_label_color(spec.name, spec.nyu40_id)));
      changed = true;
    }
    if (spec.color && b.document().label(id)->color != *spec.color) {
      SM_TRY(b.recolor_label(id, *spec.color));
      changed = true;
    }
    ++(changed ? out.updated : out.unchanged);
  }
  return out;
}

}  // namespace sm::ops
