#include "format/scannet_files.hpp"

#include <charconv>

#include "format/atomic_file.hpp"
#include "format/json_dom.hpp"

namespace sm::format {

namespace {

using nlohmann::json;
using nlohmann::ordered_json;

Error bad_entry(const std::filesystem::path& path, const std::string& entry, const std::string& what) {
  return Error(ErrorCode::corrupt_data, what, json_where(path.string(), entry));
}

std::string warning(const std::filesystem::path& path, const std::string& entry, const std::string& what) {
  return json_where(path.string(), entry) + ": " + what;
}

Result<JsonDocument> parse_object(std::string_view text, const std::filesystem::path& path, std::string_view capture_key) {
  auto doc = parse_json(text, path.string(), capture_key);
  if (!doc) return doc.error();
  if (!doc->root.is_object()) return Error(ErrorCode::corrupt_data, "the top level is not a JSON object", path.string());
  return doc;
}

// An optional string field of an object; another type is an error naming the entry.
Result<std::string> string_field(const json& object, const char* key, const std::string& entry,
                                 const std::filesystem::path& path) {
  const auto it = object.find(key);
  if (it == object.end() || it->is_null()) return std::string();
  if (!it->is_string()) return bad_entry(path, entry, "is " + std::string(it->type_name()) + ", not a string");
  return it->get<std::string>();
}

// An integer, or a string of digits (ScanNet's own reader accepts both); `as_string` says which.
std::optional<std::int64_t> integer_value(const json& v, bool& as_string) {
  as_string = false;
  if (v.is_number_integer()) return v.get<std::int64_t>();
  if (v.is_string()) {
    const auto& s = v.get_ref<const std::string&>();
    std::int64_t n = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), n);
    if (s.empty() || ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
    as_string = true;
    return n;
  }
  return std::nullopt;
}

void warn_duplicate_keys(const JsonDocument& doc, const std::filesystem::path& path, std::vector<std::string>& warnings) {
  for (const auto& key : doc.duplicate_keys) warnings.push_back(warning(path, key, "the key appears twice; the later value is used"));
}

Status write_text(const std::filesystem::path& path, const std::string& text) {
  return write_atomically(path, [&](int fd) { return write_all(fd, std::as_bytes(std::span(text.data(), text.size())), path.string()); });
}

}  // namespace

Result<ScannetSegs> read_scannet_segs(const std::filesystem::path& path) {
  auto text = read_file(path);
  if (!text) return text.error();
  return parse_scannet_segs(*text, path);
}

Result<ScannetAggregation> read_scannet_aggregation(const std::filesystem::path& path) {
  auto text = read_file(path);
  if (!text) return text.error();
  return parse_scannet_aggregation(*text, path);
}

Result<ScannetSegs> parse_scannet_segs(std::string_view text, const std::filesystem::path& path) {
  auto doc = parse_object(text, path, "segIndices");
  if (!doc) return doc.error();
  ScannetSegs out;
  const json& root = doc->root;
  if (!doc->captured_present) {
    if (root.contains("segIndices")) return bad_entry(path, "segIndices", "is " + std::string(root["segIndices"].type_name()) + ", not an array");
    return Error(ErrorCode::corrupt_data, "there is no segIndices array", path.string());
  }
  out.seg_indices = std::move(doc->captured);
  if (doc->captured_strings > 0)
    out.warnings.push_back(warning(path, "segIndices", std::to_string(doc->captured_strings) +
                                                           " segment ids are strings of digits; read as integers"));
  if (const auto params = root.find("params"); params != root.end() && !params->is_null()) {
    if (!params->is_object()) return bad_entry(path, "params", "is " + std::string(params->type_name()) + ", not an object");
    std::size_t strings = 0, numbers = 0;
    for (const auto& [key, value] : params->items()) {
      if (value.is_string()) ++strings;
      else if (value.is_number()) ++numbers;
    }
    if (strings > 0 || numbers > 0)
      out.warnings.push_back(warning(path, "params", strings > 0 && numbers > 0 ? "values are a mix of strings and numbers; kept as written"
                                                     : strings > 0 ? "values are strings (as ScanNet's released files write them); kept as written"
                                                                   : "values are numbers (as the public Segmentator writes them); kept as written"));
    out.params_json = params->dump();
  }
  auto scene = string_field(root, "sceneId", "sceneId", path);
  if (!scene) return scene.error();
  out.scene_id = std::move(*scene);
  warn_duplicate_keys(*doc, path, out.warnings);
  return out;
}

Result<ScannetAggregation> parse_scannet_aggregation(std::string_view text, const std::filesystem::path& path) {
  auto doc = parse_object(text, path, {});
  if (!doc) return doc.error();
  ScannetAggregation out;
  const json& root = doc->root;
  for (auto [field, key] : {std::pair{&out.scene_id, "sceneId"}, {&out.app_id, "appId"}, {&out.segments_file, "segmentsFile"}}) {
    auto value = string_field(root, key, key, path);
    if (!value) return value.error();
    *field = std::move(*value);
  }
  const auto groups = root.find("segGroups");
  if (groups == root.end()) return Error(ErrorCode::corrupt_data, "there is no segGroups array", path.string());
  if (!groups->is_array()) return bad_entry(path, "segGroups", "is " + std::string(groups->type_name()) + ", not an array");
  out.groups.reserve(groups->size());
  for (std::size_t g = 0; g < groups->size(); ++g) {
    const json& group = (*groups)[g];
    const std::string entry = "segGroups[" + std::to_string(g) + "]";
    if (!group.is_object()) return bad_entry(path, entry, "is " + std::string(group.type_name()) + ", not an object");
    ScannetSegGroup out_group;
    bool as_string = false;
    if (const auto id = group.find("id"); id == group.end()) {
      out_group.id = static_cast<std::int64_t>(g);
      out.warnings.push_back(warning(path, entry, "has no id; its position " + std::to_string(g) + " is used"));
    } else if (const auto n = integer_value(*id, as_string)) {
      out_group.id = *n;
      if (as_string) out.warnings.push_back(warning(path, entry + ".id", "is a string of digits; read as an integer"));
    } else {
      return bad_entry(path, entry + ".id", "is " + std::string(id->type_name()) + ", not an integer");
    }
    if (const auto object = group.find("objectId"); object != group.end() && !object->is_null()) {
      const auto n = integer_value(*object, as_string);
      if (!n) return bad_entry(path, entry + ".objectId", "is " + std::string(object->type_name()) + ", not an integer");
      out_group.object_id = *n;
      if (as_string) out.warnings.push_back(warning(path, entry + ".objectId", "is a string of digits; read as an integer"));
    }
    auto label = string_field(group, "label", entry + ".label", path);
    if (!label) return label.error();
    out_group.label = std::move(*label);
    const auto segments = group.find("segments");
    if (segments == group.end() || !segments->is_array())
      return bad_entry(path, entry + ".segments", segments == group.end() ? "is missing" : "is " + std::string(segments->type_name()) + ", not an array");
    std::size_t strings = 0;
    out_group.segments.reserve(segments->size());
    for (std::size_t k = 0; k < segments->size(); ++k) {
      const auto n = integer_value((*segments)[k], as_string);
      if (!n)
        return bad_entry(path, entry + ".segments[" + std::to_string(k) + "]",
                         "is " + std::string((*segments)[k].type_name()) + ", not a segment id");
      out_group.segments.push_back(*n);
      strings += as_string;
    }
    if (strings > 0)
      out.warnings.push_back(warning(path, entry + ".segments", std::to_string(strings) + " segment ids are strings of digits; read as integers"));
    out.groups.push_back(std::move(out_group));
  }
  warn_duplicate_keys(*doc, path, out.warnings);
  return out;
}

Status write_scannet_segs(const std::filesystem::path& path, const std::string& params_json, const std::string& scene_id,
                          std::span<const std::int64_t> seg_indices) {
  std::string text = "{\"params\":" + (params_json.empty() ? std::string("{}") : params_json) +
                     ",\"sceneId\":" + json(scene_id).dump(-1, ' ', false, json::error_handler_t::replace) + ",\"segIndices\":[";
  const std::size_t head = text.size();
  text.resize(head + seg_indices.size() * 21 + 4);
  char* out = text.data() + head;
  for (std::size_t i = 0; i < seg_indices.size(); ++i) {
    if (i > 0) *out++ = ',';
    out = std::to_chars(out, out + 20, seg_indices[i]).ptr;
  }
  text.resize(static_cast<std::size_t>(out - text.data()));
  text += "]}\n";
  return write_text(path, text);
}

Status write_scannet_aggregation(const std::filesystem::path& path, const ScannetAggregation& aggregation) {
  ordered_json root;
  root["sceneId"] = aggregation.scene_id;
  root["appId"] = aggregation.app_id;
  ordered_json groups = ordered_json::array();
  for (const auto& g : aggregation.groups) {
    ordered_json group;
    group["id"] = g.id;
    if (g.object_id) group["objectId"] = *g.object_id;
    group["segments"] = g.segments;
    group["label"] = g.label;
    groups.push_back(std::move(group));
  }
  root["segGroups"] = std::move(groups);
  root["segmentsFile"] = aggregation.segments_file;
  return write_text(path, root.dump(1, '\t', false, ordered_json::error_handler_t::replace) + "\n");
}

}  // namespace sm::format
