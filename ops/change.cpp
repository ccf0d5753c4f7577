#include "ops/change.hpp"

#include <algorithm>
#include <string>

namespace sm::ops {

Status check_text(std::string_view text, std::string_view field) {
  const auto at = text.find('\0');
  if (at == std::string_view::npos) return {};
  std::string shown(text.substr(0, std::min<std::size_t>(at, 40)));
  return Error(ErrorCode::invalid_argument,
               std::string(field) + " \"" + shown + "\\0…\" holds a NUL byte at byte " + std::to_string(at) +
                   " (text is stored whole, so NUL is refused)",
               "CHG-5");
}

Status check_change_text(std::string_view author, std::string_view title, std::string_view gesture) {
  SM_TRY(check_text(author, "author"));
  SM_TRY(check_text(title, "title"));
  return check_text(gesture, "gesture");
}

// HIST-41: a resolution names one of the three choices and holds text like a change's own.
Status check_resolutions(const Change& change) {
  for (std::size_t i = 0; i < change.resolutions.size(); ++i) {
    const Resolution& r = change.resolutions[i];
    const std::string where = "resolution " + std::to_string(i);
    // A vote's tie names an annotator (1-based): "annotator 3".
    const bool annotator = r.choice.starts_with("annotator ") && r.choice.size() > 10 && r.choice.size() <= 14 &&
                           r.choice.find_first_not_of("0123456789", 10) == std::string::npos && r.choice[10] != '0';
    if (r.choice != "ours" && r.choice != "theirs" && r.choice != "base" && !annotator)
      return Error(ErrorCode::invalid_argument, where + ": the choice \"" + r.choice.substr(0, 40) +
                                                    "\" is none of ours, theirs, base, annotator N", "HIST-41");
    for (const auto& [text, field] : {std::pair(&r.conflict, "conflict"), std::pair(&r.kind, "kind"),
                                      std::pair(&r.entity, "entity"), std::pair(&r.author, "author")}) {
      Status ok = check_text(*text, field);
      if (!ok) return ok.error().within(where);
    }
  }
  return {};
}

Status apply_change(model::Document& doc, const Change& change) {
  SM_TRY(check_change_text(change.author, change.title, change.gesture));
  SM_TRY(check_resolutions(change));
  for (std::size_t i = 0; i < change.ops.size(); ++i) {
    Status status = validate(doc, change.ops[i]);
    if (!status) {
      for (std::size_t k = i; k-- > 0;) apply_op(doc, inverse(change.ops[k]));
      status.error().within("op " + std::to_string(i));
      return status;
    }
    apply_op(doc, change.ops[i]);
  }
  return {};
}

std::vector<Op> inverse_ops(const std::vector<Op>& ops) {
  std::vector<Op> out;
  out.reserve(ops.size());
  for (auto it = ops.rbegin(); it != ops.rend(); ++it) out.push_back(inverse(*it));
  return out;
}

std::size_t memory_bytes(const Change& change) {
  std::size_t bytes = sizeof(Change) + change.author.size() + change.title.size() + change.gesture.size() +
                      change.undoes.size() * sizeof(Uuid);
  for (const auto& op : change.ops) bytes += memory_bytes(op);
  for (const auto& r : change.resolutions)
    bytes += sizeof(Resolution) + r.conflict.size() + r.kind.size() + r.entity.size() + r.choice.size() + r.author.size();
  return bytes;
}

}  // namespace sm::ops
