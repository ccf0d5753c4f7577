#include "model/document.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "model/content_hasher.hpp"

namespace sm::model {

namespace {
std::string region_name(RegionId id) { return "region " + id_to_hex(raw(id)); }
std::string label_name(LabelId id) { return "label " + id_to_hex(raw(id)); }
std::string frame_name(FrameId id) { return "frame " + id_to_hex(raw(id)); }
}  // namespace

Document::Document(std::shared_ptr<const Mesh> mesh) : mesh_(std::move(mesh)) {
  SM_ASSERT(mesh_ != nullptr, "a document needs a mesh");
}

Result<Document> Document::assemble(DocumentParts parts) {
  if (!parts.mesh) return Error(ErrorCode::invalid_argument, "document has no mesh");
  Document doc(parts.mesh);
  if (parts.segmentation) {
    if (parts.segmentation->vertex_count() != parts.mesh->vertex_count())
      return Error(ErrorCode::invalid_argument,
                   "segmentation covers " + std::to_string(parts.segmentation->vertex_count()) + " vertices, mesh has " +
                       std::to_string(parts.mesh->vertex_count()),
                   "INV-3");
    if (parts.region_of_supervertex.size() != parts.segmentation->supervertex_count())
      return Error(ErrorCode::invalid_argument,
                   "hierarchy assigns " + std::to_string(parts.region_of_supervertex.size()) + " supervertices, " +
                       "segmentation has " + std::to_string(parts.segmentation->supervertex_count()),
                   "INV-5");
  } else if (!parts.region_of_supervertex.empty()) {
    return Error(ErrorCode::invalid_argument, "supervertices assigned without a segmentation", "INV-12");
  }
  for (const auto& r : parts.regions) {
    if (r.id == RegionId::none) return Error(ErrorCode::invalid_argument, "region with id 0", "INV-6");
    if (!doc.regions_.emplace(r.id, RegionEntry{r.annotation, {}, 0}).second)
      return Error(ErrorCode::already_exists, region_name(r.id) + " appears twice", "INV-6");
  }
  for (std::size_t s = 0; s < parts.region_of_supervertex.size(); ++s)
    if (!doc.regions_.contains(parts.region_of_supervertex[s]))
      return Error(ErrorCode::not_found,
                   "supervertex " + std::to_string(s) + " is assigned to unknown " +
                       region_name(parts.region_of_supervertex[s]),
                   "INV-5");
  doc.segmentation_ = std::move(parts.segmentation);
  doc.region_of_sv_ = std::move(parts.region_of_supervertex);
  doc.rebuild_region_index();
  for (auto& l : parts.labels) {
    const LabelId id = l.id;
    if (!doc.labels_.emplace(id, std::move(l)).second)
      return Error(ErrorCode::already_exists, label_name(id) + " appears twice", "INV-7");
  }
  doc.frames_ = std::move(parts.frames);
  doc.rebuild_frame_index();
  for (auto& [frame, mask] : parts.masks)
    if (!doc.masks_.emplace(frame, std::move(mask)).second)
      return Error(ErrorCode::already_exists, "two masks for " + frame_name(frame), "INV-10");
  doc.metadata_ = std::move(parts.metadata);
  SM_TRY(doc.check_invariants());
  return doc;
}

void Document::rebuild_region_index() {
  for (auto& [id, entry] : regions_) {
    entry.supervertices.clear();
    entry.vertex_count = 0;
  }
  slot_of_sv_.assign(region_of_sv_.size(), 0);
  for (std::size_t s = 0; s < region_of_sv_.size(); ++s) {
    auto& entry = regions_.at(region_of_sv_[s]);
    slot_of_sv_[s] = static_cast<std::uint32_t>(entry.supervertices.size());
    entry.supervertices.push_back(static_cast<SupervertexIndex>(s));
    entry.vertex_count += segmentation_->size_of(static_cast<SupervertexIndex>(s));
  }
}

const RegionEntry* Document::region(RegionId id) const {
  auto it = regions_.find(id);
  return it == regions_.end() ? nullptr : &it->second;
}

std::vector<RegionId> Document::region_ids_sorted() const {
  std::vector<RegionId> ids;
  ids.reserve(regions_.size());
  for (const auto& [id, entry] : regions_) ids.push_back(id);
  std::sort(ids.begin(), ids.end());
  return ids;
}

std::vector<VertexIndex> Document::vertices_of(RegionId id) const {
  std::vector<VertexIndex> out;
  const RegionEntry* entry = region(id);
  if (!entry) return out;
  out.reserve(entry->vertex_count);
  for (SupervertexIndex s : entry->supervertices) {
    auto vs = segmentation_->vertices_of(s);
    out.insert(out.end(), vs.begin(), vs.end());
  }
  std::sort(out.begin(), out.end());
  return out;
}

const Label* Document::label(LabelId id) const {
  auto it = labels_.find(id);
  return it == labels_.end() ? nullptr : &it->second;
}

const Label* Document::label_by_name(std::string_view name) const {
  for (const auto& [id, l] : labels_)
    if (l.name == name) return &l;
  return nullptr;
}

std::optional<std::size_t> Document::frame_position(FrameId id) const {
  const auto it = frame_position_.find(id);
  if (it == frame_position_.end()) return std::nullopt;
  return it->second;
}

void Document::rebuild_frame_index() {
  frame_position_.clear();
  frame_position_.reserve(frames_.size());
  for (std::size_t i = 0; i < frames_.size(); ++i) frame_position_.emplace(frames_[i].id, i);
}

const Frame* Document::frame(FrameId id) const {
  auto pos = frame_position(id);
  return pos ? &frames_[*pos] : nullptr;
}

const Mask* Document::mask(FrameId id) const {
  auto it = masks_.find(id);
  return it == masks_.end() ? nullptr : &it->second;
}

Status Document::check_invariants() const {
  const std::size_t nv = mesh_->vertex_count();
  if (segmentation_) {
    if (segmentation_->vertex_count() != nv)
      return Error(ErrorCode::corrupt_data, "segmentation does not cover the mesh", "INV-3");
    if (region_of_sv_.size() != segmentation_->supervertex_count())
      return Error(ErrorCode::corrupt_data, "hierarchy size differs from the supervertex count", "INV-5");
  } else if (!region_of_sv_.empty()) {
    return Error(ErrorCode::corrupt_data, "supervertices without a segmentation", "INV-12");
  }
  if (slot_of_sv_.size() != region_of_sv_.size())
    return Error(ErrorCode::corrupt_data, "region index out of step with the hierarchy", "INV-6");
  for (std::size_t s = 0; s < region_of_sv_.size(); ++s) {
    const RegionEntry* entry = region(region_of_sv_[s]);
    if (!entry)
      return Error(ErrorCode::corrupt_data, "supervertex " + std::to_string(s) + " names unknown " +
                                                region_name(region_of_sv_[s]), "INV-5");
    if (slot_of_sv_[s] >= entry->supervertices.size() || entry->supervertices[slot_of_sv_[s]] != s)
      return Error(ErrorCode::corrupt_data, "region index misses supervertex " + std::to_string(s), "INV-6");
  }
  std::size_t indexed = 0;
  for (const auto& [id, entry] : regions_) {
    if (id == RegionId::none) return Error(ErrorCode::corrupt_data, "region with id 0", "INV-6");
    std::uint64_t vertices = 0;
    for (SupervertexIndex s : entry.supervertices) {
      if (s >= region_of_sv_.size() || region_of_sv_[s] != id)
        return Error(ErrorCode::corrupt_data, region_name(id) + " lists supervertex " + std::to_string(s) +
                                                  " that is not its own", "INV-6");
      vertices += segmentation_->size_of(s);
    }
    if (vertices != entry.vertex_count)
      return Error(ErrorCode::corrupt_data, region_name(id) + " has a wrong vertex count", "INV-6");
    indexed += entry.supervertices.size();
    if (entry.annotation.label != LabelId::none && !labels_.contains(entry.annotation.label))
      return Error(ErrorCode::corrupt_data, region_name(id) + " carries unknown " + label_name(entry.annotation.label),
                   "INV-8");
  }
  if (indexed != region_of_sv_.size())
    return Error(ErrorCode::corrupt_data, "region index lists a supervertex twice", "INV-6");

  std::set<std::string_view> names;
  for (const auto& [id, l] : labels_) {
    if (id == LabelId::none || l.id != id) return Error(ErrorCode::corrupt_data, label_name(id) + " has a wrong id", "INV-7");
    if (l.name.empty()) return Error(ErrorCode::corrupt_data, label_name(id) + " has an empty name", "INV-7");
    if (!names.insert(l.name).second)
      return Error(ErrorCode::corrupt_data, "label name \"" + l.name + "\" is used twice", "INV-7");
    if (l.nyu40_id && (*l.nyu40_id < 0 || *l.nyu40_id > 40))
      return Error(ErrorCode::corrupt_data, "label \"" + l.name + "\" has NYU40 id " + std::to_string(*l.nyu40_id) +
                                                " outside 0 … 40", "INV-7");
  }

  for (std::size_t i = 0; i < frames_.size(); ++i) {
    const Frame& f = frames_[i];
    if (f.id == FrameId::none || frame_position(f.id) != i)
      return Error(ErrorCode::corrupt_data, frame_name(f.id) + " is 0 or appears twice", "INV-9");
    if (!is_valid(f.intrinsics) || !std::isfinite(f.timestamp))
      return Error(ErrorCode::corrupt_data, frame_name(f.id) + " has invalid intrinsics", "INV-9");
    if (!is_rigid(f.camera_to_world))
      return Error(ErrorCode::corrupt_data, frame_name(f.id) + " has a pose that is not rigid", "INV-9");
  }
  for (const auto& [id, m] : masks_) {
    const Frame* f = frame(id);
    if (!f) return Error(ErrorCode::corrupt_data, "mask of unknown " + frame_name(id), "INV-10");
    if (m.width() != f->intrinsics.width || m.height() != f->intrinsics.height)
      return Error(ErrorCode::corrupt_data, "mask of " + frame_name(id) + " is not the frame's size", "INV-10");
  }
  for (const auto& [key, value] : metadata_)
    if (key.empty()) return Error(ErrorCode::corrupt_data, "metadata key is empty", "INV-13");
  return {};
}

std::uint64_t Document::content_hash() const {
  ContentHasher h;
  h.u64(mesh_->content_hash());
  h.u64(segmentation_ ? segmentation_->content_hash() : 0);
  h.array(region_of_sv_);
  h.u64(regions_.size());
  for (RegionId id : region_ids_sorted()) {
    const auto& a = regions_.at(id).annotation;
    h.u64(raw(id));
    h.u64(raw(a.label));
    h.str(a.note);
  }
  h.u64(labels_.size());
  for (const auto& [id, l] : labels_) {
    h.u64(raw(id));
    h.str(l.name);
    h.bytes(l.color.data(), 3);
    h.u64((l.nyu40_id ? 1u : 0u) | (l.scannet_id ? 2u : 0u));
    h.i64(l.nyu40_id.value_or(0));
    h.i64(l.scannet_id.value_or(0));
  }
  h.u64(frames_.size());
  for (const auto& f : frames_) {
    h.u64(raw(f.id));
    h.bytes(&f.intrinsics.fx, 4 * sizeof(double));
    h.u64((std::uint64_t{f.intrinsics.width} << 32) | f.intrinsics.height);
    h.bytes(f.camera_to_world.data(), 16 * sizeof(double));
    h.str(f.color_image);
    h.str(f.depth_image);
    h.bytes(&f.timestamp, sizeof(double));
  }
  h.u64(masks_.size());
  for (const auto& [id, m] : masks_) {
    h.u64(raw(id));
    h.u64(m.content_hash());
  }
  h.u64(metadata_.size());
  for (const auto& [k, v] : metadata_) {
    h.str(k);
    h.str(v);
  }
  return h.digest();
}

std::size_t Document::mutable_state_bytes() const {
  std::size_t bytes = region_of_sv_.size() * (sizeof(RegionId) + sizeof(std::uint32_t));
  for (const auto& [id, e] : regions_)
    bytes += sizeof(RegionEntry) + e.annotation.note.size() + e.supervertices.size() * sizeof(SupervertexIndex);
  bytes += labels_.size() * sizeof(Label) + frames_.size() * sizeof(Frame);
  for (const auto& [id, m] : masks_) bytes += m.tile_count() * sizeof(Mask::TilePtr);
  return bytes;
}

DocumentParts Document::to_parts() const {
  DocumentParts p;
  p.mesh = mesh_;
  p.segmentation = segmentation_;
  p.region_of_supervertex = region_of_sv_;
  for (RegionId id : region_ids_sorted()) p.regions.push_back({id, regions_.at(id).annotation});
  for (const auto& [id, l] : labels_) p.labels.push_back(l);
  p.frames = frames_;
  for (const auto& [id, m] : masks_) p.masks.emplace_back(id, m);
  p.metadata = metadata_;
  return p;
}

}  // namespace sm::model
