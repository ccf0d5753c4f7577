#include "format/report_json.hpp"

#include <nlohmann/json.hpp>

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

}  // namespace sm::format
