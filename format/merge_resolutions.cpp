#include "format/merge_resolutions.hpp"

#include "format/atomic_file.hpp"
#include "format/json_dom.hpp"

namespace sm::format {

Result<std::map<std::string, ops::Choice>> read_merge_resolutions(const std::filesystem::path& path) {
  // A merge's JSON holds a line or two per conflict; 256 MiB is far past any real one.
  auto text = read_file(path, std::size_t{1} << 28);
  if (!text) return text.error();
  const std::string source = path.string();
  auto doc = parse_json(*text, source, {}, {16, true});
  if (!doc) return doc.error();
  const auto& root = doc->root;
  auto fail = [&](const std::string& where, const std::string& what) {
    return Error(ErrorCode::invalid_argument, what, json_where(source, where));
  };
  if (!root.is_object() || !root.contains("conflicts") || !root["conflicts"].is_array())
    return fail("", "expected the JSON of `merge --json`: an object with a \"conflicts\" array");
  std::map<std::string, ops::Choice> out;
  const auto& list = root["conflicts"];
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string where = "conflicts[" + std::to_string(i) + "]";
    const auto& c = list[i];
    if (!c.is_object()) return fail(where, "expected a conflict object");
    if (!c.contains("choice") || c["choice"].is_null()) continue;
    if (!c["choice"].is_string()) return fail(where + ".choice", "expected \"ours\", \"theirs\" or \"base\"");
    const std::string name = c["choice"].get<std::string>();
    const auto choice = ops::parse_choice(name);
    if (!choice) return fail(where + ".choice", "\"" + name.substr(0, 40) + "\" is none of ours, theirs, base");
    if (!c.contains("id") || !c["id"].is_string()) return fail(where + ".id", "a conflict with a choice needs its \"id\"");
    const std::string id = c["id"].get<std::string>();
    if (!ops::is_conflict_name(id))
      return fail(where + ".id", "\"" + id.substr(0, 40) + "\" is not a conflict id (4 to 16 hex digits)");
    if (!out.emplace(id, *choice).second) return fail(where, "conflict " + id + " is given a choice twice");
  }
  return out;
}

}  // namespace sm::format
