#include "ops/change_builder.hpp"

#include <algorithm>
#include <map>
#include <string>

namespace sm::ops {

using model::Label;
using model::RegionAnnotation;

ChangeBuilder::ChangeBuilder(model::Document& doc, Uuid change_id) : doc_(doc), change_id_(change_id) {}

ChangeBuilder::~ChangeBuilder() {
  if (!finished_) rollback();
}

std::uint64_t ChangeBuilder::mint() {
  // An id that some entity already holds (a 2^-64 event, or a replayed change id) is skipped.
  for (;;) {
    const std::uint64_t id = model::derive_entity_id(change_id_, next_ordinal_++);
    if (!doc_.has_region(RegionId{id}) && !doc_.label(LabelId{id}) && !doc_.frame(FrameId{id})) return id;
  }
}

Status ChangeBuilder::add(Op op) {
  SM_TRY(validate(doc_, op));
  apply_op(doc_, op);
  ops_.push_back(std::move(op));
  return {};
}

Status ChangeBuilder::replace_segmentation(std::shared_ptr<const model::Segmentation> segmentation,
                                           std::span<const std::uint32_t> region_of_supervertex,
                                           std::span<const RegionAnnotation> regions) {
  SegmentationState after;
  after.segmentation = std::move(segmentation);
  std::vector<RegionId> ids;
  ids.reserve(regions.size());
  for (const auto& a : regions) {
    ids.push_back(RegionId{mint()});
    after.regions.push_back({ids.back(), a});
  }
  after.region_of_supervertex.reserve(region_of_supervertex.size());
  for (std::size_t s = 0; s < region_of_supervertex.size(); ++s) {
    if (region_of_supervertex[s] >= ids.size())
      return Error(ErrorCode::out_of_range, "supervertex " + std::to_string(s) + " names region " +
                                                std::to_string(region_of_supervertex[s]) + " of " +
                                                std::to_string(ids.size()));
    after.region_of_supervertex.push_back(ids[region_of_supervertex[s]]);
  }
  std::sort(after.regions.begin(), after.regions.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  return add(ReplaceSegmentation{SegmentationState::of(doc_), std::move(after)});
}

Result<RegionId> ChangeBuilder::create_region(RegionAnnotation annotation) {
  const RegionId id{mint()};
  SM_TRY(add(CreateRegion{{id, std::move(annotation)}}));
  return id;
}

Status ChangeBuilder::delete_region(RegionId region) {
  const auto* r = doc_.region(region);
  if (!r) return Error(ErrorCode::not_found, "unknown region " + model::id_to_hex(raw(region)));
  return add(DeleteRegion{{region, r->annotation}});
}

Status ChangeBuilder::assign(std::span<const SupervertexIndex> supervertices, RegionId to) {
  AssignSupervertices op;
  for (SupervertexIndex s : supervertices) {
    if (s >= doc_.supervertex_count())
      return Error(ErrorCode::out_of_range, "supervertex " + std::to_string(s) + " is out of range (the document has " +
                                                std::to_string(doc_.supervertex_count()) + ")");
    if (doc_.region_of(s) == to) continue;  // already there: nothing to record
    op.supervertices.push_back(s);
    op.from.push_back(doc_.region_of(s));
    op.to.push_back(to);
  }
  if (op.supervertices.empty()) return {};
  return add(std::move(op));
}

Status ChangeBuilder::merge_regions(RegionId target, std::span<const RegionId> sources) {
  if (!doc_.has_region(target)) return Error(ErrorCode::not_found, "unknown region " + model::id_to_hex(raw(target)));
  std::vector<SupervertexIndex> members;
  std::vector<RegionId> emptied;
  for (RegionId source : sources) {
    if (source == target || std::find(emptied.begin(), emptied.end(), source) != emptied.end()) continue;
    const auto* r = doc_.region(source);
    if (!r) return Error(ErrorCode::not_found, "unknown region " + model::id_to_hex(raw(source)));
    members.insert(members.end(), r->supervertices.begin(), r->supervertices.end());
    emptied.push_back(source);
  }
  SM_TRY(assign(members, target));
  for (RegionId source : emptied) SM_TRY(delete_region(source));
  return {};
}

Result<RegionId> ChangeBuilder::extract(std::span<const SupervertexIndex> supervertices) {
  std::vector<RegionId> sources;
  for (SupervertexIndex s : supervertices) {
    if (s >= doc_.supervertex_count())
      return Error(ErrorCode::out_of_range, "supervertex " + std::to_string(s) + " is out of range (the document has " +
                                                std::to_string(doc_.supervertex_count()) + ")");
    sources.push_back(doc_.region_of(s));
  }
  std::sort(sources.begin(), sources.end());
  sources.erase(std::unique(sources.begin(), sources.end()), sources.end());
  RegionAnnotation annotation;
  if (sources.size() == 1) annotation = doc_.region(sources[0])->annotation;
  auto id = create_region(annotation);
  if (!id) return id.error();
  SM_TRY(assign(supervertices, *id));
  for (RegionId source : sources)
    if (doc_.region(source)->supervertices.empty()) SM_TRY(delete_region(source));
  return *id;
}

Status ChangeBuilder::set_region_label(RegionId region, LabelId label) {
  const auto* r = doc_.region(region);
  if (!r) return Error(ErrorCode::not_found, "unknown region " + model::id_to_hex(raw(region)));
  if (r->annotation.label == label) return {};
  return add(SetRegionLabel{region, r->annotation.label, label});
}

Status ChangeBuilder::set_region_note(RegionId region, std::string note) {
  const auto* r = doc_.region(region);
  if (!r) return Error(ErrorCode::not_found, "unknown region " + model::id_to_hex(raw(region)));
  if (r->annotation.note == note) return {};
  return add(SetRegionNote{region, r->annotation.note, std::move(note)});
}

Result<LabelId> ChangeBuilder::create_label(std::string name, model::Rgb8 color, std::optional<int> nyu40,
                                            std::optional<int> scannet) {
  const LabelId id{mint()};
  SM_TRY(add(CreateLabel{Label{id, std::move(name), color, nyu40, scannet}}));
  return id;
}

namespace {
Result<const Label*> find_label(const model::Document& doc, LabelId id) {
  const Label* l = doc.label(id);
  if (!l) return Error(ErrorCode::not_found, "unknown label " + model::id_to_hex(raw(id)));
  return l;
}
}  // namespace

Status ChangeBuilder::delete_label(LabelId label) {
  auto l = find_label(doc_, label);
  if (!l) return l.error();
  return add(DeleteLabel{**l});
}

Status ChangeBuilder::rename_label(LabelId label, std::string name) {
  auto l = find_label(doc_, label);
  if (!l) return l.error();
  return add(RenameLabel{label, (*l)->name, std::move(name)});
}

Status ChangeBuilder::recolor_label(LabelId label, model::Rgb8 color) {
  auto l = find_label(doc_, label);
  if (!l) return l.error();
  return add(RecolorLabel{label, (*l)->color, color});
}

Status ChangeBuilder::set_label_classes(LabelId label, std::optional<int> nyu40, std::optional<int> scannet) {
  auto l = find_label(doc_, label);
  if (!l) return l.error();
  return add(SetLabelClasses{label, (*l)->nyu40_id, nyu40, (*l)->scannet_id, scannet});
}

Result<FrameId> ChangeBuilder::add_frame(model::Frame frame, std::optional<std::size_t> position) {
  frame.id = FrameId{mint()};
  const std::size_t at = position.value_or(doc_.frames().size());
  SM_TRY(add(AddFrame{static_cast<std::uint32_t>(at), frame}));
  return frame.id;
}

Status ChangeBuilder::remove_frame(FrameId frame) {
  auto position = doc_.frame_position(frame);
  if (!position) return Error(ErrorCode::not_found, "unknown frame " + model::id_to_hex(raw(frame)));
  if (doc_.mask(frame)) SM_TRY(set_mask(frame, std::nullopt));
  return add(RemoveFrame{static_cast<std::uint32_t>(*position), doc_.frames()[*position]});
}

Status ChangeBuilder::set_mask(FrameId frame, std::optional<model::Mask> mask) {
  const model::Mask* current = doc_.mask(frame);
  std::optional<model::Mask> before = current ? std::optional(*current) : std::nullopt;
  return add(SetMask{frame, std::move(before), std::move(mask)});
}

Status ChangeBuilder::paint_mask(FrameId frame, std::span<const Pixel> pixels) {
  const model::Mask* mask = doc_.mask(frame);
  if (!mask) return Error(ErrorCode::not_found, "frame " + model::id_to_hex(raw(frame)) + " has no mask to paint");
  constexpr std::uint32_t side = model::MaskTile::kSide;
  std::map<std::uint32_t, std::vector<RegionId>> touched;  // tile → its pixels, edited
  for (const Pixel& p : pixels) {
    if (p.x >= mask->width() || p.y >= mask->height())
      return Error(ErrorCode::out_of_range, "pixel (" + std::to_string(p.x) + ", " + std::to_string(p.y) +
                                                ") is outside the " + std::to_string(mask->width()) + "×" +
                                                std::to_string(mask->height()) + " mask");
    const std::uint32_t tile = (p.y / side) * mask->tiles_x() + p.x / side;
    auto [it, fresh] = touched.try_emplace(tile);
    if (fresh) {
      const auto& t = *mask->tile(tile);
      it->second.assign(model::MaskTile::kPixels, t.uniform_value());
      if (!t.is_uniform()) std::copy(t.pixels().begin(), t.pixels().end(), it->second.begin());
    }
    it->second[(p.y % side) * side + p.x % side] = p.value;
  }
  PaintMask op{frame, {}};
  for (auto& [tile, block] : touched) {
    auto after = model::MaskTile::dense(std::move(block));
    const auto& before = mask->tile(tile);
    if (after->content_hash() != before->content_hash()) op.edits.push_back({tile, before, std::move(after)});
  }
  if (op.edits.empty()) return {};
  return add(std::move(op));
}

Status ChangeBuilder::set_metadata(std::string key, std::optional<std::string> value) {
  const auto& md = doc_.metadata();
  auto it = md.find(key);
  std::optional<std::string> before = it == md.end() ? std::nullopt : std::optional(it->second);
  if (before == value) return {};
  return add(SetMetadata{std::move(key), std::move(before), std::move(value)});
}

std::vector<Op> ChangeBuilder::finish() {
  finished_ = true;
  return std::move(ops_);
}

void ChangeBuilder::rollback() {
  for (auto it = ops_.rbegin(); it != ops_.rend(); ++it) apply_op(doc_, inverse(*it));
  ops_.clear();
  finished_ = true;
}

}  // namespace sm::ops
