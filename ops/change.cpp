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

Status apply_change(model::Document& doc, const Change& change) {
  SM_TRY(check_change_text(change.author, change.title, change.gesture));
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
  return bytes;
}

}  // namespace sm::ops
