#include "format/report_json.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <map>

namespace sm::format {

using nlohmann::json;

std::string to_json(const ops::DocumentSummary& s, const FileState& f) {
  json j = {
      {"path", f.path},
      {"file_bytes", f.file_bytes},
      {"journal", {{"bytes", f.journal_bytes}, {"changes", f.journaled_changes}, {"problem", f.journal_problem}}},
      {"mesh", {{"vertices", s.vertices}, {"faces", s.faces}, {"colors", s.has_colors}, {"normals", s.has_normals}}},
      {"hierarchy", {{"supervertices", s.supervertices}, {"regions", s.regions}, {"labelled_regions", s.labelled_regions}}},
      {"labels", s.labels},
      {"frames", s.frames},
      {"masks", s.masks},
      {"history", {{"changes", s.changes}, {"undo", s.undo_title}, {"redo", s.redo_title}}},
      {"content_hash", model::id_to_hex(s.content_hash)},
  };
  return j.dump();
}

std::string to_json(const std::vector<ops::ChangeSummary>& changes) {
  json list = json::array();
  for (const auto& c : changes)
    list.push_back({{"index", c.index},
                    {"id", c.id},
                    {"parent", c.parent},
                    {"author", c.author},
                    {"time_ms", c.time_ms},
                    {"title", c.title},
                    {"gesture", c.gesture},
                    {"undoes", c.undoes},
                    {"ops", c.ops}});
  return list.dump();
}

std::string to_json(const std::vector<VerifyCheck>& checks) {
  json list = json::array();
  bool ok = true;
  for (const auto& c : checks) {
    list.push_back({{"check", c.name}, {"ok", c.ok}, {"detail", c.detail}});
    ok = ok && c.ok;
  }
  return json{{"ok", ok}, {"checks", list}}.dump();
}

std::string to_json(const std::vector<ops::RegionRow>& regions) {
  json list = json::array();
  for (const auto& r : regions) {
    json row{{"id", model::id_to_hex(raw(r.id))}, {"supervertices", r.supervertices}, {"vertices", r.vertices},
             {"label", r.label.empty() ? json(nullptr) : json(r.label)}, {"note", r.note}};
    if (!r.members.empty()) row["members"] = r.members;
    if (!r.bounds.isEmpty())
      row["bounds"] = {{"min", {r.bounds.min().x(), r.bounds.min().y(), r.bounds.min().z()}},
                       {"max", {r.bounds.max().x(), r.bounds.max().y(), r.bounds.max().z()}}};
    list.push_back(std::move(row));
  }
  return list.dump();
}

std::string labels_to_json(const model::Document& doc) {
  json list = json::array();
  std::map<model::LabelId, std::size_t> regions;
  for (const auto& [id, r] : doc.regions()) ++regions[r.annotation.label];
  for (const auto& [id, label] : doc.labels()) {
    char color[8];
    std::snprintf(color, sizeof color, "#%02x%02x%02x", label.color[0], label.color[1], label.color[2]);
    list.push_back({{"id", model::id_to_hex(raw(id))},
                    {"name", label.name},
                    {"color", color},
                    {"nyu40", label.nyu40_id ? json(*label.nyu40_id) : json(nullptr)},
                    {"scannet", label.scannet_id ? json(*label.scannet_id) : json(nullptr)},
                    {"regions", regions.contains(id) ? regions.at(id) : 0}});
  }
  return list.dump();
}

namespace {
std::string hex(model::RegionId id) { return model::id_to_hex(raw(id)); }
json change_list(const std::vector<ops::ChangeSummary>& changes) {
  json list = json::array();
  for (const auto& c : changes) list.push_back({{"index", c.index}, {"id", c.id}, {"author", c.author}, {"title", c.title}});
  return list;
}
}  // namespace

std::string to_json(const ops::DocumentDiff& d, bool verbose) {
  json regions_added = json::array(), regions_removed = json::array(), relabelled = json::array(), moved = json::array();
  for (const auto id : d.added) regions_added.push_back(hex(id));
  for (const auto id : d.removed) regions_removed.push_back(hex(id));
  for (const auto& r : d.relabelled)
    relabelled.push_back({{"a", hex(r.a)}, {"b", hex(r.b)}, {"label_a", r.label_a}, {"label_b", r.label_b},
                          {"note_a", r.note_a}, {"note_b", r.note_b}});
  for (const auto& m : d.moved) {
    json row{{"from", hex(m.from)}, {"to", hex(m.to)}, {"supervertices", m.supervertices.size()}, {"vertices", m.vertices}};
    if (verbose) row["supervertex_list"] = m.supervertices;
    moved.push_back(std::move(row));
  }
  json labels = json::array();
  for (const auto& l : d.labels) labels.push_back({{"change", l.what}, {"name_a", l.name_a}, {"name_b", l.name_b}});
  json masks = json::array();
  for (const auto& [frame, tiles] : d.mask_tiles_changed) masks.push_back({{"frame", frame}, {"tiles", tiles}});
  json matched = json::array();
  for (const auto& [a, b] : d.matched) matched.push_back({hex(a), hex(b)});
  return json{{"empty", d.empty()},
              {"shared_history", d.shared_history},
              {"shared_changes", d.shared_changes},
              {"only_a", change_list(d.only_a)},
              {"only_b", change_list(d.only_b)},
              {"same_segmentation", d.same_segmentation},
              {"regions_added", regions_added},
              {"regions_removed", regions_removed},
              {"regions_matched", matched},
              {"relabelled", relabelled},
              {"moved", moved},
              {"labels", labels},
              {"frames_added", d.frames_added},
              {"frames_removed", d.frames_removed},
              {"mask_tiles_changed", masks},
              {"metadata_changed", d.metadata_changed}}
      .dump();
}

std::string to_json(const ops::HistoryMerge& m, const std::string& output) {
  json conflicts = json::array();
  for (const auto& c : m.merge.conflicts) {
    json row{{"id", c.id},         {"kind", c.kind},     {"entity", c.entity},
             {"base", c.base},     {"ours", c.ours},     {"theirs", c.theirs},
             {"choice", c.choice ? json(ops::choice_name(*c.choice)) : json(nullptr)}};
    if (!c.elements.empty()) row["supervertices"] = c.elements;
    conflicts.push_back(std::move(row));
  }
  return json{{"merged", m.merge.merged.has_value()},
              {"output", m.merge.merged ? json(output) : json(nullptr)},
              {"up_to_date", m.up_to_date},
              {"resolved", m.merge.resolved},
              {"unresolved", m.merge.unresolved},
              {"conflicts", conflicts},
              {"from_ours", m.merge.from_ours},
              {"from_theirs", m.merge.from_theirs},
              {"ours_changes", m.ours_changes},
              {"theirs_changes", m.theirs_changes}}
      .dump();
}

std::string to_json(const std::vector<ops::BlameLine>& lines) {
  json list = json::array();
  for (const auto& b : lines)
    list.push_back({{"entity", b.entity},
                    {"change", b.change_id},
                    {"index", b.change_index},
                    {"author", b.author},
                    {"time_ms", b.time_ms},
                    {"title", b.title},
                    {"via_merge", b.via_merge}});
  return list.dump();
}

namespace {

json bounds_json(const Eigen::AlignedBox3f& b) {
  return {{"min", {b.min().x(), b.min().y(), b.min().z()}}, {"max", {b.max().x(), b.max().y(), b.max().z()}}};
}

json scores_json(const ops::SearchScores& s) {
  return {{"precision", s.precision}, {"recall", s.recall}, {"f", s.f}, {"average_precision", s.average_precision}};
}

json row_json(const ops::TemplateEvaluation& t, int row) {
  json outcomes = json::array();
  for (const auto& o : t.outcomes[row]) outcomes.push_back({{"hit", o.hit}, {"iou", o.iou}, {"cost", o.cost},
                        {"error", std::isfinite(o.error) ? json(o.error) : json(nullptr)}, {"overlap", o.overlap},
                        {"color_distance", o.color_distance}, {"detection", o.detection}});
  return {{"proposals", t.proposals[row]}, {"detections", t.detections[row]}, {"scores", scores_json(t.scores[row])},
          {"outcomes", outcomes}};
}

}  // namespace

std::string to_json(const ops::SearchReport& search) {
  json proposals = json::array();
  for (const auto& p : search.proposals) {
    json regions = json::array();
    for (const auto r : p.regions) regions.push_back(model::id_to_hex(raw(r)));
    proposals.push_back({{"regions", regions}, {"supervertices", p.supervertices}, {"cost", p.cost}, {"error", std::isfinite(p.error) ? json(p.error) : json(nullptr)},
                         {"overlap", p.overlap}, {"color_distance", p.color_distance}, {"score", p.score}, {"vertices", p.vertices},
                         {"bounds", bounds_json(p.bounds)}});
  }
  return json{{"template_points", search.template_points}, {"windows", search.windows},
              {"windows_examined", search.windows_examined}, {"evaluations", search.evaluations},
              {"proposals", proposals}}.dump();
}

std::string to_json(const ops::SearchEvaluation& e) {
  json templates = json::array();
  for (const auto& t : e.templates)
    templates.push_back({{"instance", model::id_to_hex(raw(t.instance))}, {"class", t.name},
                         {"template_regions", t.template_regions}, {"truths", t.truths},
                         {"without_alignment", row_json(t, 0)}, {"with_alignment", row_json(t, 1)}});
  json classes = json::array();
  for (const auto& c : e.classes)
    classes.push_back({{"class", c.name}, {"instances", c.instances}, {"templates", c.templates},
                       {"without_alignment", scores_json(c.scores[0])}, {"with_alignment", scores_json(c.scores[1])}});
  return json{{"without_alignment", scores_json(e.without_alignment)}, {"with_alignment", scores_json(e.with_alignment)},
              {"grouping", e.grouping}, {"template_from", e.template_source}, {"classes", classes},
              {"seconds_per_search", e.seconds_per_search}, {"templates", templates}, {"skipped", e.skipped}}.dump();
}

}  // namespace sm::format
