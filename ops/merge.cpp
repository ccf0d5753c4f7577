#include "ops/merge.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <tuple>

namespace sm::ops {

namespace {

using model::Document;
using model::DocumentParts;
using model::Frame;
using model::Label;
using model::Mask;
using model::FrameId;
using model::LabelId;
using model::RegionAnnotation;
using model::RegionId;
using model::SupervertexIndex;

std::string hex(std::uint64_t id) { return model::id_to_hex(id); }
std::string region_text(RegionId id) { return id == RegionId::none ? "none" : "region " + hex(raw(id)); }

// One entity's three values and the merge's pick (MRG-10); a conflict leaves the value to the
// caller's choice (Merger::settle).
template <typename T>
struct Pick {
  std::optional<T> value;
  bool conflict = false;
  std::optional<Side> changed;  // the side whose change the value is (none: equal, or base)
};

template <typename T, typename Eq>
Pick<T> three_way(const std::optional<T>& b, const std::optional<T>& o, const std::optional<T>& t, Eq eq) {
  auto same = [&](const std::optional<T>& x, const std::optional<T>& y) {
    return x.has_value() == y.has_value() && (!x || eq(*x, *y));
  };
  if (same(o, t)) return {o, false, same(o, b) ? std::nullopt : std::optional(Side::ours)};
  if (same(o, b)) return {t, false, Side::theirs};
  if (same(t, b)) return {o, false, Side::ours};
  return {std::nullopt, true, std::nullopt};
}

template <typename T>
const std::optional<T>& chosen(std::optional<Choice> c, const std::optional<T>& b, const std::optional<T>& o,
                               const std::optional<T>& t) {
  return c == Choice::base ? b : c == Choice::theirs ? t : o;  // unresolved: ours, provisionally
}

std::string conflict_id(const Conflict& c) { return conflict_id_of({c.kind, c.entity, c.base, c.ours, c.theirs}); }

template <typename T>
std::optional<T> find_in(const std::map<std::uint64_t, T>& m, std::uint64_t id) {
  const auto it = m.find(id);
  return it == m.end() ? std::nullopt : std::optional(it->second);
}

class Merger {
 public:
  Merger(const Document& b, const Document& o, const Document& t, const MergeOptions& options)
      : b_(b), o_(o), t_(t), options_(options) {
    for (const auto& [name, c] : options.choices) matches_[name] = 0;
  }

  Result<MergeResult> run() {
    DocumentParts parts;
    parts.mesh = o_.mesh_ptr();
    merge_hierarchy(parts);
    merge_labels(parts);
    merge_frames(parts);
    merge_masks(parts);
    merge_metadata(parts);
    resolve_dangling(parts);
    if (error_) return *error_;
    for (const auto& [name, n] : matches_) {
      if (n > 1)
        return Error(ErrorCode::invalid_argument, "the conflict id " + name + " names " + std::to_string(n) +
                                                      " conflicts: give more of its digits");
      if (n == 0) result_.unmatched_choices.push_back(name);
    }
    if (result_.unresolved > 0) return std::move(result_);
    result_.resolved = !result_.conflicts.empty();
    auto doc = Document::assemble(std::move(parts));
    if (!doc) return doc.error().within("internal: the merged document breaks an invariant");
    result_.merged = std::move(*doc);
    return std::move(result_);
  }

 private:
  // The side whose choice stands where a rule must pick one: the preferred side, else ours.
  Side primary() const { return options_.prefer.value_or(Side::ours); }

  void count(std::optional<Side> side) {
    if (side == Side::ours) ++result_.from_ours;
    if (side == Side::theirs) ++result_.from_theirs;
  }

  // Records a conflict and answers how it is resolved (MRG-51): its own choice (by id or a
  // unique prefix of it), else `prefer`, else none (unresolved; ours stands in provisionally).
  std::optional<Choice> decide(Conflict c) {
    c.id = conflict_id(c);
    for (std::size_t n = 4; n <= c.id.size(); ++n) {
      const auto it = options_.choices.find(c.id.substr(0, n));
      if (it == options_.choices.end()) continue;
      ++matches_[it->first];
      if (!c.choice) {
        c.choice = it->second;
        c.chosen_as = it->first;
      }
    }
    if (!c.choice && options_.prefer) {
      c.choice = choice_of(*options_.prefer);
      c.by_prefer = true;
    }
    if (c.choice == Choice::base && !c.base_choosable && !error_)
      error_ = Error(ErrorCode::invalid_argument,
                     "conflict " + c.id.substr(0, 8) + " (" + c.kind + ", " + c.entity +
                         "): base is not a choice here, the base holds no value for it; choose ours or theirs");
    if (!c.choice) ++result_.unresolved;
    const auto choice = c.choice;
    result_.conflicts.push_back(std::move(c));
    return choice;
  }
  std::optional<Choice> conflict(std::string kind, std::string entity, std::string b, std::string o, std::string t,
                                 bool base_choosable = true) {
    Conflict c{{}, std::move(kind), std::move(entity), std::move(b), std::move(o), std::move(t), {}, {}, false, {}, base_choosable};
    return decide(std::move(c));
  }
  static std::uint64_t segmentation_hash(const Document& d) { return d.is_segmented() ? d.segmentation()->content_hash() : 0; }
  const Document& doc_of(Choice c) const { return c == Choice::base ? b_ : c == Choice::theirs ? t_ : o_; }

  // MRG-11 … MRG-13: segmentation, supervertex assignments, region annotations.
  void merge_hierarchy(DocumentParts& parts) {
    const std::uint64_t hb = segmentation_hash(b_), ho = segmentation_hash(o_), ht = segmentation_hash(t_);
    auto unchanged_hierarchy = [&](const Document& d) {
      return segmentation_hash(d) == hb && std::equal(d.region_of_supervertex().begin(), d.region_of_supervertex().end(),
                                                       b_.region_of_supervertex().begin(), b_.region_of_supervertex().end());
    };
    const Document* wholesale = nullptr;  // the side whose hierarchy is taken whole
    if (ho != ht) {
      if (ho == hb && unchanged_hierarchy(o_)) {
        wholesale = &t_;
        count(Side::theirs);
      } else if (ht == hb && unchanged_hierarchy(t_)) {
        wholesale = &o_;
        count(Side::ours);
      } else {
        const auto c = conflict("segmentation", "segmentation", hb ? hex(hb) : "none", ho ? hex(ho) : "none",
                                ht ? hex(ht) : "none");
        wholesale = &doc_of(c.value_or(Choice::ours));
      }
    }
    if (wholesale) {
      parts.segmentation = wholesale->segmentation();
      parts.region_of_supervertex.assign(wholesale->region_of_supervertex().begin(), wholesale->region_of_supervertex().end());
    } else {
      parts.segmentation = o_.segmentation();
      merge_assignments(parts, /*base_known=*/ho == hb);
    }
    // Region annotations by id over every side (MRG-13).
    std::map<std::uint64_t, RegionAnnotation> rb, ro, rt;
    for (const auto& [id, r] : b_.regions()) rb.emplace(raw(id), r.annotation);
    for (const auto& [id, r] : o_.regions()) ro.emplace(raw(id), r.annotation);
    for (const auto& [id, r] : t_.regions()) rt.emplace(raw(id), r.annotation);
    std::set<std::uint64_t> ids;
    for (const auto* m : {&rb, &ro, &rt})
      for (const auto& [id, a] : *m) ids.insert(id);
    for (const std::uint64_t id : ids) {
      const auto b = find_in(rb, id), o = find_in(ro, id), t = find_in(rt, id);
      auto p = three_way(b, o, t, std::equal_to<>{});
      count(p.changed);
      if (p.conflict)
        p.value = chosen(conflict("region", region_text(RegionId{id}), annotation_text(b, b_), annotation_text(o, o_),
                                  annotation_text(t, t_)),
                         b, o, t);
      if (p.value) parts.regions.push_back({RegionId{id}, *p.value});
    }
  }

  static std::string annotation_text(const std::optional<RegionAnnotation>& a, const Document& d) {
    if (!a) return "absent";
    const Label* l = d.label(a->label);
    return std::string(l ? "label " + l->name : "unlabelled") + (a->note.empty() ? "" : ", note \"" + a->note + "\"");
  }

  // MRG-12: per supervertex. When both sides re-segmented alike, the base's assignment means
  // nothing for these supervertices: the sides must agree.
  void merge_assignments(DocumentParts& parts, bool base_known) {
    const std::size_t n = o_.supervertex_count();
    parts.region_of_supervertex.resize(n);
    std::map<std::tuple<RegionId, RegionId, RegionId>, std::vector<std::uint32_t>> conflicts;
    for (std::size_t s = 0; s < n; ++s) {
      const auto sv = static_cast<SupervertexIndex>(s);
      const RegionId o = o_.region_of(sv), t = t_.region_of(sv);
      const RegionId b = base_known ? b_.region_of(sv) : RegionId::none;
      RegionId pick = o;
      if (o == t) {
        pick = o;
      } else if (base_known && o == b) {
        pick = t;
        ++result_.from_theirs;
      } else if (base_known && t == b) {
        pick = o;
        ++result_.from_ours;
      } else {
        conflicts[{b, o, t}].push_back(static_cast<std::uint32_t>(s));
      }
      parts.region_of_supervertex[s] = pick;
    }
    for (auto& [key, svs] : conflicts) {
      const auto& [b, o, t] = key;
      Conflict c{{},   "supervertex",   std::to_string(svs.size()) + " supervertices", base_known ? region_text(b) : "unknown",
                 region_text(o), region_text(t), svs, {}, false, {}, base_known};
      const auto choice = decide(std::move(c)).value_or(Choice::ours);
      const RegionId pick = choice == Choice::base ? b : choice == Choice::theirs ? t : o;
      for (const std::uint32_t s : svs) parts.region_of_supervertex[s] = pick;
    }
  }

  // MRG-14: labels by id, field by field where all three have the label.
  void merge_labels(DocumentParts& parts) {
    std::map<std::uint64_t, Label> lb, lo, lt;
    for (const auto& [id, l] : b_.labels()) lb.emplace(raw(id), l);
    for (const auto& [id, l] : o_.labels()) lo.emplace(raw(id), l);
    for (const auto& [id, l] : t_.labels()) lt.emplace(raw(id), l);
    std::set<std::uint64_t> ids;
    for (const auto* m : {&lb, &lo, &lt})
      for (const auto& [id, l] : *m) ids.insert(id);
    const std::string id_text = "label ";
    for (const std::uint64_t id : ids) {
      const auto b = find_in(lb, id), o = find_in(lo, id), t = find_in(lt, id);
      if (b && o && t) {
        Label merged = *o;
        auto field = [&](const char* kind, auto get, auto text) {
          using V = std::decay_t<decltype(get(*b))>;
          const std::optional<V> vb(get(*b)), vo(get(*o)), vt(get(*t));
          auto p = three_way(vb, vo, vt, std::equal_to<>{});
          count(p.changed);
          if (p.conflict) p.value = chosen(conflict(kind, id_text + b->name, text(*vb), text(*vo), text(*vt)), vb, vo, vt);
          return *p.value;
        };
        merged.name = field("label name", [](const Label& l) { return l.name; }, [](const std::string& s) { return s; });
        merged.color = field("label colour", [](const Label& l) { return l.color; }, [](const model::Rgb8& c) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
          return std::string(buf);
        });
        const auto classes = field("label classes", [](const Label& l) { return std::pair(l.nyu40_id, l.scannet_id); },
                                   [](const std::pair<std::optional<int>, std::optional<int>>& c) {
                                     return "nyu40 " + (c.first ? std::to_string(*c.first) : "-") + ", scannet " +
                                            (c.second ? std::to_string(*c.second) : "-");
                                   });
        merged.nyu40_id = classes.first;
        merged.scannet_id = classes.second;
        parts.labels.push_back(merged);
        continue;
      }
      auto p = three_way(b, o, t, std::equal_to<>{});
      count(p.changed);
      auto text = [](const std::optional<Label>& l) { return l ? "\"" + l->name + "\"" : std::string("absent"); };
      if (p.conflict)
        p.value = chosen(conflict("label", id_text + (o ? o->name : t ? t->name : b->name), text(b), text(o), text(t)), b, o, t);
      if (p.value) parts.labels.push_back(*p.value);
    }
    unify_label_names(parts);
  }

  // MRG-15: two labels of one name. Created on both sides alike: one label (the primary side's
  // id), the other's regions repointed. Otherwise a conflict; resolved, the label of the side not
  // chosen is renamed (MRG-52: the base holds neither, so base is no choice).
  void unify_label_names(DocumentParts& parts) {
    std::map<std::string, std::vector<std::size_t>> by_name;
    for (std::size_t i = 0; i < parts.labels.size(); ++i) by_name[parts.labels[i].name].push_back(i);
    std::set<std::size_t> drop;
    auto& repoint = repoint_;
    std::set<std::string> names;
    for (const auto& l : parts.labels) names.insert(l.name);
    for (const auto& entry : by_name) {
      // Not a structured binding: Clang 14 (the fuzz build's) cannot capture one in a lambda.
      const std::string& name = entry.first;
      const auto& idx = entry.second;
      if (idx.size() < 2) continue;
      for (std::size_t k = 1; k < idx.size(); ++k) {
        // Of the pair, `keep` is the given side's (ids sort arbitrarily between sides).
        auto keep_lose = [&](Side side) {
          const Document& doc = side == Side::ours ? o_ : t_;
          const bool first = doc.label(parts.labels[idx[0]].id) != nullptr;
          return first ? std::pair(idx[0], idx[k]) : std::pair(idx[k], idx[0]);
        };
        auto [keep, lose] = keep_lose(primary());
        const Label &a = parts.labels[keep], &b = parts.labels[lose];
        const bool both_new = !b_.label(a.id) && !b_.label(b.id);
        const bool alike = a.color == b.color && a.nyu40_id == b.nyu40_id && a.scannet_id == b.scannet_id;
        if (both_new && alike && !drop.contains(keep)) {
          repoint[b.id] = a.id;
          drop.insert(lose);
          continue;
        }
        const auto [o_label, t_label] = primary() == Side::ours ? std::pair(&a, &b) : std::pair(&b, &a);
        const auto c = conflict("label name", "label name \"" + name + "\"", "-", "label " + hex(raw(o_label->id)),
                                "label " + hex(raw(t_label->id)), /*base_choosable=*/false);
        if (c == Choice::theirs) std::tie(keep, lose) = keep_lose(Side::theirs);
        if (c == Choice::ours) std::tie(keep, lose) = keep_lose(Side::ours);
        // Resolved, the label of the side not chosen takes a new name.
        Label& renamed = parts.labels[lose];
        std::string candidate = name + " (2)";
        for (int n = 3; names.contains(candidate); ++n) candidate = name + " (" + std::to_string(n) + ")";
        names.insert(candidate);
        renamed.name = candidate;
      }
    }
    if (drop.empty()) return;
    std::vector<Label> kept;
    for (std::size_t i = 0; i < parts.labels.size(); ++i)
      if (!drop.contains(i)) kept.push_back(parts.labels[i]);
    parts.labels = std::move(kept);
    for (auto& r : parts.regions)
      if (repoint.contains(r.annotation.label)) r.annotation.label = repoint.at(r.annotation.label);
  }

  // MRG-16: frames by id; the order of the side that changed it.
  void merge_frames(DocumentParts& parts) {
    std::map<std::uint64_t, Frame> fb, fo, ft;
    for (const auto& f : b_.frames()) fb.emplace(raw(f.id), f);
    for (const auto& f : o_.frames()) fo.emplace(raw(f.id), f);
    for (const auto& f : t_.frames()) ft.emplace(raw(f.id), f);
    std::set<std::uint64_t> ids, present;
    for (const auto* m : {&fb, &fo, &ft})
      for (const auto& [id, f] : *m) ids.insert(id);
    std::map<std::uint64_t, Frame> merged;
    for (const std::uint64_t id : ids) {
      const auto b = find_in(fb, id), o = find_in(fo, id), t = find_in(ft, id);
      auto p = three_way(b, o, t, std::equal_to<>{});
      count(p.changed);
      auto text = [](const std::optional<Frame>& f) { return f ? f->color_image.empty() ? "present" : f->color_image : "absent"; };
      if (p.conflict) p.value = chosen(conflict("frame", "frame " + hex(id), text(b), text(o), text(t)), b, o, t);
      if (p.value) merged.emplace(id, *p.value);
    }
    auto order = [](const Document& d) {
      std::vector<std::uint64_t> ids;
      for (const auto& f : d.frames()) ids.push_back(raw(f.id));
      return ids;
    };
    auto kept = [&](std::vector<std::uint64_t> ids) {
      std::erase_if(ids, [&](std::uint64_t id) { return !merged.contains(id); });
      return ids;
    };
    const auto ob = kept(order(b_)), oo = kept(order(o_)), ot = kept(order(t_));
    // The order the changed side left; both changed it: the primary side's (MRG-16).
    const bool ours_primary = primary() == Side::ours;
    std::vector<std::uint64_t> sequence = ob == oo ? ot : ob == ot ? oo : ours_primary ? oo : ot;
    std::set<std::uint64_t> placed(sequence.begin(), sequence.end());
    for (const auto& other : ours_primary ? std::vector{ot, oo, ob} : std::vector{oo, ot, ob})
      for (const std::uint64_t id : other)
        if (placed.insert(id).second) sequence.push_back(id);
    for (const std::uint64_t id : sequence) parts.frames.push_back(merged.at(id));
  }

  // MRG-17: masks per frame; tile by tile where all three have a mask of one size.
  void merge_masks(DocumentParts& parts) {
    std::set<std::uint64_t> ids;
    for (const Document* d : {&b_, &o_, &t_})
      for (const auto& [id, m] : d->masks()) ids.insert(raw(id));
    auto mask_of = [](const Document& d, std::uint64_t id) {
      const Mask* m = d.mask(FrameId{id});
      return m ? std::optional(*m) : std::nullopt;
    };
    for (const std::uint64_t id : ids) {
      const auto b = mask_of(b_, id), o = mask_of(o_, id), t = mask_of(t_, id);
      const bool tiled = b && o && t && b->width() == o->width() && b->width() == t->width() &&
                         b->height() == o->height() && b->height() == t->height();
      if (tiled) {
        std::vector<Mask::TilePtr> tiles(o->tiles());
        for (std::size_t k = 0; k < tiles.size(); ++k) {
          const std::optional hb = b->tile(k)->content_hash(), ho = o->tile(k)->content_hash(), ht = t->tile(k)->content_hash();
          auto p = three_way(hb, ho, ht, std::equal_to<>{});
          count(p.changed);
          if (p.conflict) {
            const auto c = conflict("mask tile", "frame " + hex(id) + " tile " + std::to_string(k), hex(*hb), hex(*ho), hex(*ht));
            tiles[k] = (c == Choice::base ? *b : c == Choice::theirs ? *t : *o).tile(k);
          } else {
            tiles[k] = *p.value == *ho ? o->tile(k) : t->tile(k);
          }
        }
        auto mask = Mask::from_tiles(o->width(), o->height(), std::move(tiles));
        parts.masks.emplace_back(FrameId{id}, std::move(*mask));
        continue;
      }
      auto p = three_way(b, o, t, [](const Mask& x, const Mask& y) { return x == y; });
      count(p.changed);
      auto text = [](const std::optional<Mask>& m) { return m ? hex(m->content_hash()) : std::string("absent"); };
      if (p.conflict) p.value = chosen(conflict("mask", "mask of frame " + hex(id), text(b), text(o), text(t)), b, o, t);
      if (p.value) parts.masks.emplace_back(FrameId{id}, std::move(*p.value));
    }
  }

  void merge_metadata(DocumentParts& parts) {
    std::set<std::string> keys;
    for (const Document* d : {&b_, &o_, &t_})
      for (const auto& [k, v] : d->metadata()) keys.insert(k);
    auto value = [](const Document& d, const std::string& k) {
      const auto it = d.metadata().find(k);
      return it == d.metadata().end() ? std::nullopt : std::optional(it->second);
    };
    for (const auto& k : keys) {
      const auto b = value(b_, k), o = value(o_, k), t = value(t_, k);
      auto p = three_way(b, o, t, std::equal_to<>{});
      count(p.changed);
      auto text = [](const std::optional<std::string>& v) { return v ? "\"" + *v + "\"" : std::string("absent"); };
      if (p.conflict) p.value = chosen(conflict("metadata", "key " + k, text(b), text(o), text(t)), b, o, t);
      if (p.value) parts.metadata.emplace(k, *p.value);
    }
  }

  // MRG-18: a reference to an entity the merge dropped — a supervertex to a deleted region, a
  // region to a deleted label, a mask to a removed frame — is a conflict ("deleted on one side,
  // used on the other"); resolved, the entity is kept (use beats delete: no work is lost), with
  // the record of the chosen side where it has one (MRG-54).
  void resolve_dangling(DocumentParts& parts) {
    auto side_with = [&](std::optional<Choice> c, auto has) -> const Document* {
      const Document* first = &doc_of(c.value_or(Choice::ours));
      for (const Document* d : {first, &o_, &t_, &b_})
        if (has(*d)) return d;
      return nullptr;
    };
    std::set<RegionId> regions;
    for (const auto& r : parts.regions) regions.insert(r.id);
    std::set<RegionId> missing;
    for (const RegionId r : parts.region_of_supervertex)
      if (!regions.contains(r)) missing.insert(r);
    for (const RegionId r : missing) {
      const auto c = conflict("region", region_text(r),
                              std::string(b_.has_region(r) ? "present" : "absent") + "; supervertices still assigned to it",
                              o_.has_region(r) ? "present" : "deleted", t_.has_region(r) ? "present" : "deleted",
                              b_.has_region(r));
      const Document* from = side_with(c, [&](const Document& d) { return d.has_region(r); });
      if (from) {
        RegionAnnotation a = from->region(r)->annotation;
        if (repoint_.contains(a.label)) a.label = repoint_.at(a.label);  // a label MRG-15 unified
        parts.regions.push_back({r, a});
      }
    }
    std::set<LabelId> labels;
    for (const auto& l : parts.labels) labels.insert(l.id);
    std::set<LabelId> missing_labels;
    for (const auto& r : parts.regions)
      if (r.annotation.label != LabelId::none && !labels.contains(r.annotation.label)) missing_labels.insert(r.annotation.label);
    for (const LabelId l : missing_labels) {
      const auto c = conflict("label", "label " + hex(raw(l)),
                              std::string(b_.label(l) ? "present" : "absent") + "; a region still carries it",
                              o_.label(l) ? "present" : "deleted", t_.label(l) ? "present" : "deleted", b_.label(l) != nullptr);
      const Document* from = side_with(c, [&](const Document& d) { return d.label(l) != nullptr; });
      if (from) parts.labels.push_back(*from->label(l));
    }
    std::set<FrameId> frames;
    for (const auto& f : parts.frames) frames.insert(f.id);
    for (const auto& entry : parts.masks) {
      const FrameId id = entry.first;  // named: a structured binding cannot be captured (clang)
      if (frames.contains(id)) continue;
      const auto c = conflict("frame", "frame " + hex(raw(id)),
                              std::string(b_.frame(id) ? "present" : "absent") + "; its mask was edited",
                              o_.frame(id) ? "present" : "removed", t_.frame(id) ? "present" : "removed",
                              b_.frame(id) != nullptr);
      const Document* from = side_with(c, [&](const Document& d) { return d.frame(id) != nullptr; });
      if (from) parts.frames.push_back(*from->frame(id));
      frames.insert(id);
    }
  }

  const Document &b_, &o_, &t_;
  const MergeOptions& options_;
  MergeResult result_;
  std::map<LabelId, LabelId> repoint_;  // labels unified by name (MRG-15): dropped → kept
  std::map<std::string, std::size_t> matches_;  // per choice name: how many conflicts it named
  std::optional<Error> error_;
};

}  // namespace

Result<MergeResult> merge3(const model::Document& base, const model::Document& ours, const model::Document& theirs,
                           const MergeOptions& options) {
  if (base.mesh().content_hash() != ours.mesh().content_hash() || base.mesh().content_hash() != theirs.mesh().content_hash())
    return Error(ErrorCode::invalid_argument, "the documents are not over the same mesh: they cannot be merged");
  return Merger(base, ours, theirs, options).run();
}

// MRG-50: FNV-1a over what the conflict is about — stable across runs on the same inputs, and
// independent of the order conflicts are found in.
std::string conflict_id_of(std::initializer_list<std::string_view> parts) {
  std::uint64_t h = 1469598103934665603ull;
  for (const std::string_view part : parts) {
    for (const char ch : part) h = (h ^ static_cast<unsigned char>(ch)) * 1099511628211ull;
    h = (h ^ 0x1fu) * 1099511628211ull;  // a separator no text holds
  }
  return model::id_to_hex(h);
}

const char* choice_name(Choice choice) {
  switch (choice) {
    case Choice::ours: return "ours";
    case Choice::theirs: return "theirs";
    case Choice::base: return "base";
  }
  return "?";
}

std::optional<Choice> parse_choice(std::string_view text) {
  for (const Choice c : {Choice::ours, Choice::theirs, Choice::base})
    if (text == choice_name(c)) return c;
  return std::nullopt;
}

bool is_conflict_name(std::string_view text) {
  return text.size() >= 4 && text.size() <= 16 && text.find_first_not_of("0123456789abcdef") == std::string_view::npos;
}

std::string short_conflict_id(const std::vector<Conflict>& conflicts, const std::string& id) {
  for (std::size_t n = std::min<std::size_t>(8, id.size()); n < id.size(); ++n) {
    const std::string prefix = id.substr(0, n);
    const bool unique = std::none_of(conflicts.begin(), conflicts.end(),
                                     [&](const Conflict& c) { return c.id != id && c.id.starts_with(prefix); });
    if (unique) return prefix;
  }
  return id;
}

}  // namespace sm::ops
