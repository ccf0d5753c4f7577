#include "format/capnp_codec.hpp"

#include <cstring>
#include <string>

namespace sm::format {

using model::FrameId;
using model::LabelId;
using model::RegionId;

namespace {

Error bad(const std::string& what) { return Error(ErrorCode::corrupt_data, what); }

// Text with its length (FMT-14): Cap'n Proto's conversion from std::string goes through
// c_str() and would cut the text at its first NUL byte; whatever a document holds is saved whole.
kj::StringPtr text(const std::string& s) { return kj::StringPtr(s.c_str(), s.size()); }
// …and read back with its length, the same way.
std::string str(capnp::Text::Reader t) { return std::string(t.begin(), t.size()); }

std::span<const std::byte> bytes_of(capnp::Data::Reader d) {
  return {reinterpret_cast<const std::byte*>(d.begin()), d.size()};
}

// Decodes an Array field of `count` elements into a fresh vector, checking the size first.
template <typename T>
Result<model::HugeVector<T>> decode_vector(schema::Array::Reader in, std::size_t elements_per_item, const std::string& what) {
  const auto bytes = bytes_of(in.getBytes());
  const std::uint64_t count = in.getCount();
  if (count > bytes.size()) return bad(what + " claims " + std::to_string(count) + " elements in " + std::to_string(bytes.size()) + " bytes");
  model::HugeVector<T> out(count / elements_per_item);
  if (out.size() * elements_per_item != count) return bad(what + " has a count that is not a multiple of " + std::to_string(elements_per_item));
  SM_TRY(decode_array(bytes, static_cast<std::uint8_t>(in.getCodec()), count, sizeof(T) / elements_per_item, out.data(), what));
  return out;
}

template <typename T>
Result<std::vector<T>> decode_std_vector(schema::Array::Reader in, const std::string& what) {
  auto v = decode_vector<T>(in, 1, what);
  if (!v) return v.error();
  return std::vector<T>(v->begin(), v->end());
}

std::uint32_t pack(model::Rgb8 c) { return (std::uint32_t{c[0]} << 16) | (std::uint32_t{c[1]} << 8) | c[2]; }
model::Rgb8 unpack(std::uint32_t c) {
  return {static_cast<std::uint8_t>(c >> 16), static_cast<std::uint8_t>(c >> 8), static_cast<std::uint8_t>(c)};
}

void encode_uuid(schema::Uuid::Builder out, const model::Uuid& u) {
  out.setHi(u.hi);
  out.setLo(u.lo);
}
model::Uuid decode_uuid(schema::Uuid::Reader in) { return {in.getHi(), in.getLo()}; }

void encode_label(schema::Label::Builder out, const model::Label& l) {
  out.setId(raw(l.id));
  out.setName(text(l.name));
  out.setColor(pack(l.color));
  out.setNyu40(l.nyu40_id.value_or(-1));
  out.setScannet(l.scannet_id.value_or(-1));
}
model::Label decode_label(schema::Label::Reader in) {
  model::Label l;
  l.id = LabelId{in.getId()};
  l.name = str(in.getName());
  l.color = unpack(in.getColor());
  if (in.getNyu40() >= 0) l.nyu40_id = in.getNyu40();
  if (in.getScannet() >= 0) l.scannet_id = in.getScannet();
  return l;
}

void encode_region(schema::RegionRecord::Builder out, const model::RegionRecord& r) {
  out.setId(raw(r.id));
  out.setLabel(raw(r.annotation.label));
  out.setNote(text(r.annotation.note));
}
model::RegionRecord decode_region(schema::RegionRecord::Reader in) {
  return {RegionId{in.getId()}, {LabelId{in.getLabel()}, str(in.getNote())}};
}

void encode_frame(schema::Frame::Builder out, const model::Frame& f) {
  out.setId(raw(f.id));
  out.setFx(f.intrinsics.fx);
  out.setFy(f.intrinsics.fy);
  out.setCx(f.intrinsics.cx);
  out.setCy(f.intrinsics.cy);
  out.setWidth(f.intrinsics.width);
  out.setHeight(f.intrinsics.height);
  auto m = out.initCameraToWorld(16);
  for (unsigned r = 0; r < 4; ++r)
    for (unsigned c = 0; c < 4; ++c) m.set(r * 4 + c, f.camera_to_world(r, c));
  out.setColorImage(text(f.color_image));
  out.setDepthImage(text(f.depth_image));
  out.setTimestamp(f.timestamp);
}
Result<model::Frame> decode_frame(schema::Frame::Reader in) {
  model::Frame f;
  f.id = FrameId{in.getId()};
  f.intrinsics = {in.getFx(), in.getFy(), in.getCx(), in.getCy(), in.getWidth(), in.getHeight()};
  auto m = in.getCameraToWorld();
  if (m.size() != 16) return bad("frame " + model::id_to_hex(raw(f.id)) + " has a pose of " + std::to_string(m.size()) + " values");
  for (unsigned r = 0; r < 4; ++r)
    for (unsigned c = 0; c < 4; ++c) f.camera_to_world(r, c) = m[r * 4 + c];
  f.color_image = str(in.getColorImage());
  f.depth_image = str(in.getDepthImage());
  f.timestamp = in.getTimestamp();
  return f;
}

void encode_tile(schema::MaskTile::Builder out, const model::MaskTile& t) {
  if (t.is_uniform()) {
    out.setUniform(raw(t.uniform_value()));
  } else {
    auto px = t.pixels();
    out.setDense(capnp::Data::Reader(reinterpret_cast<const kj::byte*>(px.data()), px.size_bytes()));
  }
}
Result<model::Mask::TilePtr> decode_tile(schema::MaskTile::Reader in) {
  if (in.isUniform()) return model::MaskTile::uniform(RegionId{in.getUniform()});
  auto d = in.getDense();
  if (d.size() != model::MaskTile::kPixels * sizeof(RegionId))
    return bad("dense mask tile of " + std::to_string(d.size()) + " bytes");
  std::vector<RegionId> px(model::MaskTile::kPixels);
  std::memcpy(px.data(), d.begin(), d.size());
  return model::MaskTile::dense(std::move(px));
}

void encode_mask(schema::Mask::Builder out, FrameId frame, const model::Mask& m) {
  out.setFrame(raw(frame));
  out.setWidth(m.width());
  out.setHeight(m.height());
  auto tiles = out.initTiles(static_cast<unsigned>(m.tile_count()));
  for (std::size_t i = 0; i < m.tile_count(); ++i) encode_tile(tiles[static_cast<unsigned>(i)], *m.tile(i));
}
Result<model::Mask> decode_mask(schema::Mask::Reader in, DecodeBudget& budget) {
  SM_TRY(budget.take(in.getTiles().size(), "mask tiles"));
  std::vector<model::Mask::TilePtr> tiles;
  tiles.reserve(in.getTiles().size());
  for (auto t : in.getTiles()) {
    auto tile = decode_tile(t);
    if (!tile) return tile.error();
    tiles.push_back(std::move(*tile));
  }
  auto m = model::Mask::from_tiles(in.getWidth(), in.getHeight(), std::move(tiles));
  if (!m) return bad(m.error().message);
  return m;
}

void encode_optional_mask(schema::OptionalMask::Builder out, FrameId frame, const std::optional<model::Mask>& m) {
  out.setPresent(m.has_value());
  if (m) encode_mask(out.initMask(), frame, *m);
}
Result<std::optional<model::Mask>> decode_optional_mask(schema::OptionalMask::Reader in, DecodeBudget& budget) {
  if (!in.getPresent()) return std::optional<model::Mask>{};
  auto m = decode_mask(in.getMask(), budget);
  if (!m) return m.error();
  return std::optional<model::Mask>(std::move(*m));
}

void encode_optional_text(schema::OptionalText::Builder out, const std::optional<std::string>& t) {
  out.setPresent(t.has_value());
  if (t) out.setValue(text(*t));
}
std::optional<std::string> decode_optional_text(schema::OptionalText::Reader in) {
  return in.getPresent() ? std::optional<std::string>(str(in.getValue())) : std::nullopt;
}
void encode_optional_int(schema::OptionalInt::Builder out, const std::optional<int>& v) {
  out.setPresent(v.has_value());
  if (v) out.setValue(*v);
}
std::optional<int> decode_optional_int(schema::OptionalInt::Reader in) {
  return in.getPresent() ? std::optional<int>(in.getValue()) : std::nullopt;
}

void encode_hierarchy(schema::Hierarchy::Builder out, const ops::SegmentationState& s, SegmentationTable& table) {
  out.setSegmentation(table.index_of(s.segmentation));
  encode_array_field(out.initRegionOfSupervertex(), s.region_of_supervertex.data(), s.region_of_supervertex.size(),
                     sizeof(RegionId), ArrayCodec::shuffled);
  auto regions = out.initRegions(static_cast<unsigned>(s.regions.size()));
  for (std::size_t i = 0; i < s.regions.size(); ++i) encode_region(regions[static_cast<unsigned>(i)], s.regions[i]);
}
Result<ops::SegmentationState> decode_hierarchy(schema::Hierarchy::Reader in, const Segmentations& segmentations,
                                               DecodeBudget& budget) {
  ops::SegmentationState s;
  const std::int32_t index = in.getSegmentation();
  if (index >= 0) {
    if (static_cast<std::size_t>(index) >= segmentations.size())
      return bad("hierarchy names segmentation " + std::to_string(index) + " of " + std::to_string(segmentations.size()));
    s.segmentation = segmentations[static_cast<std::size_t>(index)];
  } else if (index != -1) {
    return bad("hierarchy names segmentation " + std::to_string(index));
  }
  auto regions_of = decode_std_vector<RegionId>(in.getRegionOfSupervertex(), "region of supervertex");
  if (!regions_of) return regions_of.error();
  s.region_of_supervertex = std::move(*regions_of);
  SM_TRY(budget.take(in.getRegions().size(), "regions"));
  s.regions.reserve(in.getRegions().size());
  for (auto r : in.getRegions()) s.regions.push_back(decode_region(r));
  return s;
}

struct OpEncoder {
  schema::Op::Builder out;
  SegmentationTable& table;

  void operator()(const ops::ReplaceSegmentation& op) {
    auto g = out.initReplaceSegmentation();
    encode_hierarchy(g.initBefore(), op.before, table);
    encode_hierarchy(g.initAfter(), op.after, table);
  }
  void operator()(const ops::AssignSupervertices& op) {
    auto g = out.initAssignSupervertices();
    encode_array_field(g.initSupervertices(), op.supervertices.data(), op.supervertices.size(), 4, ArrayCodec::delta_shuffled);
    encode_array_field(g.initFrom(), op.from.data(), op.from.size(), 8, ArrayCodec::shuffled);
    encode_array_field(g.initTo(), op.to.data(), op.to.size(), 8, ArrayCodec::shuffled);
  }
  void operator()(const ops::CreateRegion& op) { encode_region(out.initCreateRegion(), op.region); }
  void operator()(const ops::DeleteRegion& op) { encode_region(out.initDeleteRegion(), op.region); }
  void operator()(const ops::SetRegionLabel& op) {
    auto g = out.initSetRegionLabel();
    g.setRegion(raw(op.region));
    g.setBefore(raw(op.before));
    g.setAfter(raw(op.after));
  }
  void operator()(const ops::SetRegionNote& op) {
    auto g = out.initSetRegionNote();
    g.setRegion(raw(op.region));
    g.setBefore(text(op.before));
    g.setAfter(text(op.after));
  }
  void operator()(const ops::CreateLabel& op) { encode_label(out.initCreateLabel(), op.label); }
  void operator()(const ops::DeleteLabel& op) { encode_label(out.initDeleteLabel(), op.label); }
  void operator()(const ops::RenameLabel& op) {
    auto g = out.initRenameLabel();
    g.setLabel(raw(op.label));
    g.setBefore(text(op.before));
    g.setAfter(text(op.after));
  }
  void operator()(const ops::RecolorLabel& op) {
    auto g = out.initRecolorLabel();
    g.setLabel(raw(op.label));
    g.setBefore(pack(op.before));
    g.setAfter(pack(op.after));
  }
  void operator()(const ops::SetLabelClasses& op) {
    auto g = out.initSetLabelClasses();
    g.setLabel(raw(op.label));
    encode_optional_int(g.initNyu40Before(), op.nyu40_before);
    encode_optional_int(g.initNyu40After(), op.nyu40_after);
    encode_optional_int(g.initScannetBefore(), op.scannet_before);
    encode_optional_int(g.initScannetAfter(), op.scannet_after);
  }
  void operator()(const ops::AddFrame& op) {
    auto g = out.initAddFrame();
    g.setPosition(op.position);
    encode_frame(g.initFrame(), op.frame);
  }
  void operator()(const ops::RemoveFrame& op) {
    auto g = out.initRemoveFrame();
    g.setPosition(op.position);
    encode_frame(g.initFrame(), op.frame);
  }
  void operator()(const ops::SetMask& op) {
    auto g = out.initSetMask();
    g.setFrame(raw(op.frame));
    encode_optional_mask(g.initBefore(), op.frame, op.before);
    encode_optional_mask(g.initAfter(), op.frame, op.after);
  }
  void operator()(const ops::PaintMask& op) {
    auto g = out.initPaintMask();
    g.setFrame(raw(op.frame));
    auto edits = g.initEdits(static_cast<unsigned>(op.edits.size()));
    for (std::size_t i = 0; i < op.edits.size(); ++i) {
      auto e = edits[static_cast<unsigned>(i)];
      e.setTile(op.edits[i].tile);
      encode_tile(e.initBefore(), *op.edits[i].before);
      encode_tile(e.initAfter(), *op.edits[i].after);
    }
  }
  void operator()(const ops::SetMetadata& op) {
    auto g = out.initSetMetadata();
    g.setKey(text(op.key));
    encode_optional_text(g.initBefore(), op.before);
    encode_optional_text(g.initAfter(), op.after);
  }
};

Result<ops::Op> decode_op(schema::Op::Reader in, const Segmentations& segmentations, DecodeBudget& budget) {
  using W = schema::Op::Which;
  switch (in.which()) {
    case W::REPLACE_SEGMENTATION: {
      auto g = in.getReplaceSegmentation();
      auto before = decode_hierarchy(g.getBefore(), segmentations, budget);
      if (!before) return before.error();
      auto after = decode_hierarchy(g.getAfter(), segmentations, budget);
      if (!after) return after.error();
      return ops::Op(ops::ReplaceSegmentation{std::move(*before), std::move(*after)});
    }
    case W::ASSIGN_SUPERVERTICES: {
      auto g = in.getAssignSupervertices();
      auto svs = decode_std_vector<model::SupervertexIndex>(g.getSupervertices(), "supervertices");
      if (!svs) return svs.error();
      auto from = decode_std_vector<RegionId>(g.getFrom(), "from");
      if (!from) return from.error();
      auto to = decode_std_vector<RegionId>(g.getTo(), "to");
      if (!to) return to.error();
      return ops::Op(ops::AssignSupervertices{std::move(*svs), std::move(*from), std::move(*to)});
    }
    case W::CREATE_REGION: return ops::Op(ops::CreateRegion{decode_region(in.getCreateRegion())});
    case W::DELETE_REGION: return ops::Op(ops::DeleteRegion{decode_region(in.getDeleteRegion())});
    case W::SET_REGION_LABEL: {
      auto g = in.getSetRegionLabel();
      return ops::Op(ops::SetRegionLabel{RegionId{g.getRegion()}, LabelId{g.getBefore()}, LabelId{g.getAfter()}});
    }
    case W::SET_REGION_NOTE: {
      auto g = in.getSetRegionNote();
      return ops::Op(ops::SetRegionNote{RegionId{g.getRegion()}, str(g.getBefore()), str(g.getAfter())});
    }
    case W::CREATE_LABEL: return ops::Op(ops::CreateLabel{decode_label(in.getCreateLabel())});
    case W::DELETE_LABEL: return ops::Op(ops::DeleteLabel{decode_label(in.getDeleteLabel())});
    case W::RENAME_LABEL: {
      auto g = in.getRenameLabel();
      return ops::Op(ops::RenameLabel{LabelId{g.getLabel()}, str(g.getBefore()), str(g.getAfter())});
    }
    case W::RECOLOR_LABEL: {
      auto g = in.getRecolorLabel();
      return ops::Op(ops::RecolorLabel{LabelId{g.getLabel()}, unpack(g.getBefore()), unpack(g.getAfter())});
    }
    case W::SET_LABEL_CLASSES: {
      auto g = in.getSetLabelClasses();
      return ops::Op(ops::SetLabelClasses{LabelId{g.getLabel()}, decode_optional_int(g.getNyu40Before()),
                                          decode_optional_int(g.getNyu40After()), decode_optional_int(g.getScannetBefore()),
                                          decode_optional_int(g.getScannetAfter())});
    }
    case W::ADD_FRAME: {
      auto g = in.getAddFrame();
      auto f = decode_frame(g.getFrame());
      if (!f) return f.error();
      return ops::Op(ops::AddFrame{g.getPosition(), std::move(*f)});
    }
    case W::REMOVE_FRAME: {
      auto g = in.getRemoveFrame();
      auto f = decode_frame(g.getFrame());
      if (!f) return f.error();
      return ops::Op(ops::RemoveFrame{g.getPosition(), std::move(*f)});
    }
    case W::SET_MASK: {
      auto g = in.getSetMask();
      auto before = decode_optional_mask(g.getBefore(), budget);
      if (!before) return before.error();
      auto after = decode_optional_mask(g.getAfter(), budget);
      if (!after) return after.error();
      return ops::Op(ops::SetMask{FrameId{g.getFrame()}, std::move(*before), std::move(*after)});
    }
    case W::PAINT_MASK: {
      auto g = in.getPaintMask();
      ops::PaintMask op{FrameId{g.getFrame()}, {}};
      SM_TRY(budget.take(g.getEdits().size(), "mask edits"));
      for (auto e : g.getEdits()) {
        auto before = decode_tile(e.getBefore());
        if (!before) return before.error();
        auto after = decode_tile(e.getAfter());
        if (!after) return after.error();
        op.edits.push_back({e.getTile(), std::move(*before), std::move(*after)});
      }
      return ops::Op(std::move(op));
    }
    case W::SET_METADATA: {
      auto g = in.getSetMetadata();
      return ops::Op(ops::SetMetadata{str(g.getKey()), decode_optional_text(g.getBefore()), decode_optional_text(g.getAfter())});
    }
  }
  return bad("unknown op kind " + std::to_string(static_cast<unsigned>(in.which())));
}

}  // namespace

Status DecodeBudget::take(std::uint64_t elements, const char* what) {
  if (elements > left_)
    return bad(std::string("the ") + what + " take the file past its budget of " +
               std::to_string(kFloor + kPerFileByte * file_bytes_) + " list elements for " + std::to_string(file_bytes_) +
               " bytes (FMT-7)");
  left_ -= elements;
  return {};
}

std::int32_t SegmentationTable::index_of(const std::shared_ptr<const model::Segmentation>& s) {
  if (!s) return -1;
  auto [it, fresh] = by_hash_.try_emplace(s->content_hash(), static_cast<std::int32_t>(items_.size()));
  if (fresh) items_.push_back(s);
  return it->second;
}

void encode_array_field(schema::Array::Builder out, const void* data, std::size_t count, std::size_t element_size,
                        ArrayCodec codec) {
  out.setCount(count);
  out.setCodec(static_cast<schema::Codec>(codec));
  auto bytes = out.initBytes(static_cast<unsigned>(count * element_size));
  encode_array(data, count, element_size, codec, std::as_writable_bytes(std::span(bytes.begin(), bytes.size())));
}

void encode_mesh(schema::Mesh::Builder out, const model::Mesh& mesh) {
  encode_array_field(out.initPositions(), mesh.positions().data(), mesh.vertex_count() * 3, 4, ArrayCodec::shuffled);
  encode_array_field(out.initFaces(), mesh.faces().data(), mesh.face_count() * 3, 4, ArrayCodec::delta_shuffled);
  encode_array_field(out.initColors(), mesh.colors().data(), mesh.colors().size() * 3, 1, ArrayCodec::raw);
  encode_array_field(out.initNormals(), mesh.normals().data(), mesh.normals().size() * 3, 4, ArrayCodec::shuffled);
}

void encode_mesh_summary(schema::MeshSummary::Builder out, const model::MeshSummary& summary) {
  out.setVertexCount(summary.vertices);
  out.setFaceCount(summary.faces);
  out.setHasColors(summary.colors);
  out.setHasNormals(summary.normals);
  out.setContentHash(summary.content_hash);
}

model::MeshSummary decode_mesh_summary(schema::MeshSummary::Reader in) {
  return {in.getVertexCount(), in.getFaceCount(), in.getHasColors(), in.getHasNormals(), in.getContentHash()};
}

Result<std::shared_ptr<const model::Mesh>> decode_mesh(schema::Mesh::Reader in) {
  auto data = decode_mesh_data(in);
  if (!data) return data.error();
  auto mesh = model::Mesh::create(std::move(*data));
  if (!mesh) return bad("mesh: " + mesh.error().message);
  return mesh;
}

Result<model::MeshData> decode_mesh_data(schema::Mesh::Reader in) {
  model::MeshData data;
  auto positions = decode_vector<model::Vec3f>(in.getPositions(), 3, "mesh positions");
  if (!positions) return positions.error();
  data.positions = std::move(*positions);
  auto faces = decode_vector<model::Face>(in.getFaces(), 3, "mesh faces");
  if (!faces) return faces.error();
  data.faces = std::move(*faces);
  auto colors = decode_vector<model::Rgb8>(in.getColors(), 3, "mesh colours");
  if (!colors) return colors.error();
  data.colors = std::move(*colors);
  auto normals = decode_vector<model::Vec3f>(in.getNormals(), 3, "mesh normals");
  if (!normals) return normals.error();
  data.normals = std::move(*normals);
  return data;
}

void encode_segmentations(schema::Segmentations::Builder out, const Segmentations& items) {
  auto list = out.initItems(static_cast<unsigned>(items.size()));
  for (std::size_t i = 0; i < items.size(); ++i) {
    auto sv = items[i]->supervertex_of_vertex();
    encode_array_field(list[static_cast<unsigned>(i)], sv.data(), sv.size(), 4, ArrayCodec::delta_shuffled);
  }
}

Result<Segmentations> decode_segmentations(schema::Segmentations::Reader in, std::optional<std::size_t> vertex_count,
                                           DecodeBudget& budget) {
  Segmentations out;
  SM_TRY(budget.take(in.getItems().size(), "segmentations"));
  unsigned i = 0;
  for (auto item : in.getItems()) {
    const std::string what = "segmentation " + std::to_string(i++);
    if (vertex_count && item.getCount() != *vertex_count)
      return bad(what + " covers " + std::to_string(item.getCount()) + " vertices, the mesh has " + std::to_string(*vertex_count));
    auto sv = decode_vector<model::SupervertexIndex>(item, 1, what);
    if (!sv) return sv.error();
    auto seg = model::Segmentation::create(std::move(*sv));
    if (!seg) return bad(what + ": " + seg.error().message);
    out.push_back(std::move(*seg));
  }
  return out;
}

void encode_state(schema::State::Builder out, const model::Document& doc, SegmentationTable& table) {
  encode_hierarchy(out.initHierarchy(), ops::SegmentationState::of(doc), table);
  auto labels = out.initLabels(static_cast<unsigned>(doc.labels().size()));
  unsigned i = 0;
  for (const auto& [id, l] : doc.labels()) encode_label(labels[i++], l);
  auto frames = out.initFrames(static_cast<unsigned>(doc.frames().size()));
  for (std::size_t k = 0; k < doc.frames().size(); ++k) encode_frame(frames[static_cast<unsigned>(k)], doc.frames()[k]);
  auto masks = out.initMasks(static_cast<unsigned>(doc.masks().size()));
  i = 0;
  for (const auto& [frame, m] : doc.masks()) encode_mask(masks[i++], frame, m);
  auto md = out.initMetadata(static_cast<unsigned>(doc.metadata().size()));
  i = 0;
  for (const auto& [k, v] : doc.metadata()) {
    md[i].setKey(text(k));
    md[i++].setValue(text(v));
  }
}

Result<model::Document> decode_state(schema::State::Reader in, std::shared_ptr<const model::Mesh> mesh,
                                     const Segmentations& segmentations, DecodeBudget& budget) {
  model::DocumentParts parts;
  parts.mesh = std::move(mesh);
  auto h = decode_hierarchy(in.getHierarchy(), segmentations, budget);
  if (!h) return h.error();
  parts.segmentation = h->segmentation;
  parts.region_of_supervertex = std::move(h->region_of_supervertex);
  parts.regions = std::move(h->regions);
  SM_TRY(budget.take(in.getLabels().size(), "labels"));
  SM_TRY(budget.take(in.getFrames().size(), "frames"));
  SM_TRY(budget.take(in.getMasks().size(), "masks"));
  SM_TRY(budget.take(in.getMetadata().size(), "metadata"));
  for (auto l : in.getLabels()) parts.labels.push_back(decode_label(l));
  for (auto f : in.getFrames()) {
    auto frame = decode_frame(f);
    if (!frame) return frame.error();
    parts.frames.push_back(std::move(*frame));
  }
  for (auto m : in.getMasks()) {
    auto mask = decode_mask(m, budget);
    if (!mask) return mask.error();
    parts.masks.emplace_back(FrameId{m.getFrame()}, std::move(*mask));
  }
  for (auto e : in.getMetadata()) parts.metadata[str(e.getKey())] = str(e.getValue());
  auto doc = model::Document::assemble(std::move(parts));
  if (!doc) return Error(ErrorCode::corrupt_data, doc.error().message, doc.error().context);
  return doc;
}

void encode_change(schema::Change::Builder out, const ops::Change& c, SegmentationTable& table) {
  encode_uuid(out.initId(), c.id);
  encode_uuid(out.initParent(), c.parent);
  out.setAuthor(text(c.author));
  out.setTimeMs(c.time_ms);
  out.setTitle(text(c.title));
  out.setGesture(text(c.gesture));
  auto undoes = out.initUndoes(static_cast<unsigned>(c.undoes.size()));
  for (std::size_t i = 0; i < c.undoes.size(); ++i) encode_uuid(undoes[static_cast<unsigned>(i)], c.undoes[i]);
  auto ops_list = out.initOps(static_cast<unsigned>(c.ops.size()));
  for (std::size_t i = 0; i < c.ops.size(); ++i) std::visit(OpEncoder{ops_list[static_cast<unsigned>(i)], table}, c.ops[i]);
  if (!c.merge_parent.is_nil()) encode_uuid(out.initMergeParent(), c.merge_parent);
  if (!c.merged.empty()) {
    auto merged = out.initMerged(static_cast<unsigned>(c.merged.size()));
    for (std::size_t i = 0; i < c.merged.size(); ++i) encode_change(merged[static_cast<unsigned>(i)], c.merged[i], table);
  }
  if (!c.resolutions.empty()) {  // HIST-40
    auto list = out.initResolutions(static_cast<unsigned>(c.resolutions.size()));
    for (std::size_t i = 0; i < c.resolutions.size(); ++i) {
      const ops::Resolution& r = c.resolutions[i];
      auto w = list[static_cast<unsigned>(i)];
      w.setConflict(text(r.conflict));
      w.setKind(text(r.kind));
      w.setEntity(text(r.entity));
      w.setChoice(text(r.choice));
      w.setByPrefer(r.by_prefer);
      w.setAuthor(text(r.author));
      w.setTimeMs(r.time_ms);
    }
  }
}

Result<ops::Change> decode_change(schema::Change::Reader in, const Segmentations& segmentations, DecodeBudget& budget) {
  SM_TRY(budget.take(in.getUndoes().size() + in.getOps().size() + in.getMerged().size(), "ops of a change"));
  ops::Change c;
  c.id = decode_uuid(in.getId());
  c.parent = decode_uuid(in.getParent());
  c.author = str(in.getAuthor());
  c.time_ms = in.getTimeMs();
  c.title = str(in.getTitle());
  c.gesture = str(in.getGesture());
  for (auto u : in.getUndoes()) c.undoes.push_back(decode_uuid(u));
  unsigned i = 0;
  for (auto op : in.getOps()) {
    auto decoded = decode_op(op, segmentations, budget);
    if (!decoded) return decoded.error().within("op " + std::to_string(i));
    c.ops.push_back(std::move(*decoded));
    ++i;
  }
  if (in.hasMergeParent()) c.merge_parent = decode_uuid(in.getMergeParent());
  unsigned k = 0;
  for (auto m : in.getMerged()) {
    auto decoded = decode_change(m, segmentations, budget);
    if (!decoded) return decoded.error().within("merged change " + std::to_string(k));
    c.merged.push_back(std::move(*decoded));
    ++k;
  }
  SM_TRY(budget.take(in.getResolutions().size(), "resolutions of a change"));
  for (auto r : in.getResolutions())
    c.resolutions.push_back({str(r.getConflict()), str(r.getKind()), str(r.getEntity()), str(r.getChoice()), r.getByPrefer(),
                             str(r.getAuthor()), r.getTimeMs()});
  return c;
}

capnp::ReaderOptions reader_options(std::size_t words) {
  capnp::ReaderOptions options;
  // Every word can be visited a few times (shared far pointers); more is a hostile amplification.
  options.traversalLimitInWords = 4 * words + 1024;
  options.nestingLimit = 32;
  return options;
}

}  // namespace sm::format
