#include "ops/change.hpp"

#include <string>

namespace sm::ops {

Status apply_change(model::Document& doc, const Change& change) {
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
