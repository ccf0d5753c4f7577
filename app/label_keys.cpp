#include "app/label_keys.hpp"

#include <algorithm>
#include <cctype>

namespace sm::app {

namespace {
bool in_range(int slot) { return slot >= 1 && slot <= LabelKeys::kSlots; }

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// 0 exact, 1 prefix, 2 a word's prefix, 3 substring; -1 no match. Both already lower case.
int rank(const std::string& name, const std::string& needle) {
  if (name == needle) return 0;
  const auto at = name.find(needle);
  if (at == std::string::npos) return -1;
  if (at == 0) return 1;
  for (std::size_t p = at; p != std::string::npos; p = name.find(needle, p + 1))
    if (!std::isalnum(static_cast<unsigned char>(name[p - 1]))) return 2;
  return 3;
}
}  // namespace

const std::string& LabelKeys::pinned(int slot) const {
  static const std::string none;
  return in_range(slot) ? names_[static_cast<std::size_t>(slot - 1)] : none;
}

std::optional<int> LabelKeys::slot_of(const std::string& name) const {
  if (name.empty()) return std::nullopt;
  for (int s = 1; s <= kSlots; ++s)
    if (names_[static_cast<std::size_t>(s - 1)] == name) return s;
  return std::nullopt;
}

void LabelKeys::pin(int slot, const std::string& name) {
  if (!in_range(slot)) return;
  if (auto old = slot_of(name)) names_[static_cast<std::size_t>(*old - 1)].clear();
  names_[static_cast<std::size_t>(slot - 1)] = name;
}

void LabelKeys::unpin(int slot) {
  if (in_range(slot)) names_[static_cast<std::size_t>(slot - 1)].clear();
}

std::optional<int> LabelKeys::pin_to_free_slot(const std::string& name) {
  if (auto s = slot_of(name)) return s;
  for (int s = 1; s <= kSlots; ++s)
    if (names_[static_cast<std::size_t>(s - 1)].empty()) {
      names_[static_cast<std::size_t>(s - 1)] = name;
      return s;
    }
  return std::nullopt;
}

bool LabelKeys::adopt_small_label_set(const model::Document& doc) {
  if (doc.labels().size() > static_cast<std::size_t>(kSlots)) return false;
  bool changed = false;
  for (const auto id : ranked_labels(doc, ""))
    if (!slot_of(doc.label(id)->name)) changed = pin_to_free_slot(doc.label(id)->name).has_value() || changed;
  return changed;
}

std::optional<model::LabelId> LabelKeys::label(const model::Document& doc, int slot) const {
  const std::string& name = pinned(slot);
  if (name.empty()) return std::nullopt;
  const model::Label* l = doc.label_by_name(name);
  if (!l) return std::nullopt;
  return l->id;
}

std::vector<std::string> LabelKeys::to_lines() const { return {names_.begin(), names_.end()}; }

LabelKeys LabelKeys::from_lines(const std::vector<std::string>& lines) {
  LabelKeys keys;
  for (int s = 1; s <= kSlots && static_cast<std::size_t>(s) <= lines.size(); ++s)
    if (!lines[static_cast<std::size_t>(s - 1)].empty()) keys.pin(s, lines[static_cast<std::size_t>(s - 1)]);
  return keys;
}

std::vector<model::LabelId> ranked_labels(const model::Document& doc, const std::string& needle) {
  const std::string want = lower(needle);
  struct Hit {
    int rank;
    std::string name;
    model::LabelId id;
  };
  std::vector<Hit> hits;
  for (const auto& [id, l] : doc.labels()) {
    const int r = want.empty() ? 0 : rank(lower(l.name), want);
    if (r >= 0) hits.push_back({r, l.name, id});
  }
  std::sort(hits.begin(), hits.end(), [](const Hit& a, const Hit& b) {
    return a.rank != b.rank ? a.rank < b.rank : a.name < b.name;
  });
  std::vector<model::LabelId> out;
  out.reserve(hits.size());
  for (const auto& h : hits) out.push_back(h.id);
  return out;
}

}  // namespace sm::app
