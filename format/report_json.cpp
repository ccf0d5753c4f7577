#include "format/report_json.hpp"

#include <nlohmann/json.hpp>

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

}  // namespace sm::format
