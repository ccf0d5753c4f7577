#include "ops/refine_commands.hpp"

#include "ops/refine.hpp"
#include "ops/region_table.hpp"

namespace sm::ops {

namespace {

std::string hex(RegionId id) { return model::id_to_hex(raw(id)); }

std::string counted(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

std::string hex_list(const std::vector<RegionId>& ids) {
  std::string out;
  for (const auto id : ids) out += (out.empty() ? "" : ", ") + hex(id);
  return out;
}

Result<std::vector<RegionId>> chosen_regions(const model::Document& doc, const RegionChoice& choice) {
  if (!choice.region_texts.empty()) {
    std::vector<RegionId> ids = choice.regions;
    for (const auto& text : choice.region_texts) {
      auto id = find_region_id(doc.region_ids_sorted(), text);
      if (!id) return id.error();
      ids.push_back(*id);
    }
    return ids;
  }
  if (!choice.regions.empty() || !choice.stroke) return choice.regions;
  return stroke_regions(doc, *choice.stroke);
}

}  // namespace

EditCommand merge_command(RegionChoice choice) {
  return {"Merge regions", [choice = std::move(choice)](ChangeBuilder& b) -> Result<std::string> {
            auto regions = chosen_regions(b.document(), choice);
            if (!regions) return regions.error();
            auto target = merge_regions(b, *regions);
            if (!target) return target.error();
            b.name("Merge " + counted(regions->size(), "region", "regions"));  // OP-30
            return "merged " + hex_list(*regions) + " into " + hex(*target);
          }};
}

EditCommand extract_command(std::vector<model::SupervertexIndex> supervertices, std::optional<Stroke> stroke) {
  return {"Extract", [chosen = std::move(supervertices), stroke = std::move(stroke)](ChangeBuilder& b) mutable
                         -> Result<std::string> {
            if (chosen.empty() && stroke) {
              auto under = stroke_supervertices(b.document(), *stroke);
              if (!under) return under.error();
              chosen = *under;
            }
            const auto from = chosen.empty() || chosen[0] >= b.document().supervertex_count()
                                  ? RegionId::none
                                  : b.document().region_of(chosen[0]);
            auto id = extract_supervertices(b, chosen);
            if (!id) return id.error();
            b.name("Extract " + counted(chosen.size(), "supervertex", "supervertices"));  // OP-30
            return "extracted " + counted(chosen.size(), "supervertex", "supervertices") + " of " + hex(from) + " as " + hex(*id);
          }};
}

EditCommand split_command(std::optional<std::pair<model::SupervertexIndex, model::SupervertexIndex>> ends,
                          std::optional<Stroke> stroke, double gamma) {
  return {"Split region", [ends, stroke = std::move(stroke), gamma](ChangeBuilder& b) -> Result<std::string> {
            SplitRequest request;
            request.gamma = gamma;
            if (ends) {
              request.first = ends->first;
              request.last = ends->second;
            } else {
              if (!stroke) return Error(ErrorCode::invalid_argument, "a split needs its two ends or a stroke");
              auto vertices = stroke_vertices(b.document(), *stroke);
              if (!vertices) return vertices.error();
              if (!b.document().is_segmented())
                return Error(ErrorCode::precondition, "the document is not segmented (run segment first)");
              const auto& seg = *b.document().segmentation();
              request.first = seg.supervertex_of(vertices->front());
              request.last = seg.supervertex_of(vertices->back());
            }
            auto r = split_region(b, request);
            if (!r) return r.error();
            return "split " + hex(r->region) + " (" + std::to_string(r->supervertices) + " supervertices) into it and " +
                   hex_list(r->created);
          }};
}

EditCommand label_command(RegionChoice choice, std::string label, std::optional<std::string> note, bool clear) {
  std::string title = clear ? "Clear label" : "Label " + label;
  return {std::move(title), [choice = std::move(choice), label = std::move(label), note = std::move(note),
                             clear](ChangeBuilder& b) -> Result<std::string> {
            if (clear == !label.empty()) return Error(ErrorCode::invalid_argument, "give a label, or --clear, not both");
            auto regions = chosen_regions(b.document(), choice);
            if (!regions) return regions.error();
            LabelId id = LabelId::none;
            if (!clear) {
              auto found = find_label(b.document(), label);
              if (!found) return found.error();
              id = *found;
              b.name("Label " + b.document().label(id)->name);  // OP-30: by its name, whether given by name or id
            }
            for (const auto r : *regions) SM_TRY(label_region(b, r, id, note));
            return (clear ? "cleared the label of " : "labelled ") + hex_list(*regions) + (clear ? "" : " " + label);
          }};
}

EditCommand create_label_command(LabelSpec spec) {
  std::string title = "Create label " + spec.name;
  return {std::move(title), [spec = std::move(spec)](ChangeBuilder& b) -> Result<std::string> {
            auto id = create_label(b, spec);
            if (!id) return id.error();
            return "created label " + spec.name + " (" + model::id_to_hex(raw(*id)) + ")";
          }};
}

}  // namespace sm::ops
