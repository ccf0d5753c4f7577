// Text op log (spec/oplog.md). Writing builds an ordered_json so that fields appear in the order
// the spec lists them. Reading goes through a SAX builder that bounds nesting and refuses
// duplicate keys (which a DOM parse would silently collapse), then a Reader that checks every
// type before it touches a value and keeps the field path, so an error can say where it is.
#include "format/oplog.hpp"

#include "format/json_dom.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <initializer_list>
#include <istream>
#include <limits>
#include <optional>
#include <ostream>
#include <type_traits>
#include <utility>

namespace sm::format {

namespace {

using nlohmann::json;
using nlohmann::ordered_json;
using model::FrameId;
using model::LabelId;
using model::MaskTile;
using model::RegionId;
using model::Uuid;

constexpr std::size_t kOpCount = std::variant_size_v<ops::Op>;

template <std::size_t... I>
std::array<std::string_view, kOpCount> op_names(std::index_sequence<I...>) {
  return {ops::op_name(ops::Op(std::in_place_index<I>))...};
}
// Names exactly as ops::op_name prints them, by variant index.
const std::array<std::string_view, kOpCount>& op_names() {
  static const auto names = op_names(std::make_index_sequence<kOpCount>{});
  return names;
}

// ------------------------------------------------------------------------------------------
// Writing

template <typename Id>
std::string hex(Id id) {
  return model::id_to_hex(model::raw(id));
}

// JSON has no NaN or infinities; nlohmann would print them as null, which cannot be read back.
ordered_json real(double v) {
  if (std::isfinite(v)) return v;
  if (std::isnan(v)) return "NaN";
  return v > 0 ? "Infinity" : "-Infinity";
}

template <typename T>
ordered_json nullable(const std::optional<T>& v) {
  return v ? ordered_json(*v) : ordered_json(nullptr);
}

ordered_json rgb(const model::Rgb8& c) { return ordered_json::array({c[0], c[1], c[2]}); }

ordered_json tile_json(const model::Mask::TilePtr& t) {
  if (!t) return nullptr;  // only an op that breaks OP-15.3 has one; the reader refuses it
  if (t->is_uniform()) return hex(t->uniform_value());
  ordered_json a = ordered_json::array();
  a.get_ref<ordered_json::array_t&>().reserve(MaskTile::kPixels);
  for (RegionId r : t->pixels()) a.push_back(hex(r));
  return a;
}

ordered_json mask_json(const std::optional<model::Mask>& m) {
  if (!m) return nullptr;
  ordered_json o = ordered_json::object();
  o["width"] = m->width();
  o["height"] = m->height();
  ordered_json tiles = ordered_json::array();
  for (const auto& t : m->tiles()) tiles.push_back(tile_json(t));
  o["tiles"] = std::move(tiles);
  return o;
}

ordered_json region_json(const model::RegionRecord& r) {
  ordered_json o = ordered_json::object();
  o["id"] = hex(r.id);
  o["label"] = hex(r.annotation.label);
  o["note"] = r.annotation.note;
  return o;
}

ordered_json label_json(const model::Label& l) {
  ordered_json o = ordered_json::object();
  o["id"] = hex(l.id);
  o["name"] = l.name;
  o["color"] = rgb(l.color);
  o["nyu40_id"] = nullable(l.nyu40_id);
  o["scannet_id"] = nullable(l.scannet_id);
  return o;
}

ordered_json frame_json(const model::Frame& f) {
  ordered_json k = ordered_json::object();
  k["fx"] = real(f.intrinsics.fx);
  k["fy"] = real(f.intrinsics.fy);
  k["cx"] = real(f.intrinsics.cx);
  k["cy"] = real(f.intrinsics.cy);
  k["width"] = f.intrinsics.width;
  k["height"] = f.intrinsics.height;
  ordered_json pose = ordered_json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) pose.push_back(real(f.camera_to_world(r, c)));
  ordered_json o = ordered_json::object();
  o["id"] = hex(f.id);
  o["intrinsics"] = std::move(k);
  o["camera_to_world"] = std::move(pose);
  o["color_image"] = f.color_image;
  o["depth_image"] = f.depth_image;
  o["timestamp"] = real(f.timestamp);
  return o;
}

template <typename Id>
ordered_json id_list(const std::vector<Id>& ids) {
  ordered_json a = ordered_json::array();
  for (Id id : ids) a.push_back(hex(id));
  return a;
}

ordered_json state_json(const ops::SegmentationState& s) {
  ordered_json o = ordered_json::object();
  if (s.segmentation) {
    ordered_json sv = ordered_json::array();
    for (auto v : s.segmentation->supervertex_of_vertex()) sv.push_back(v);
    o["supervertex_of_vertex"] = std::move(sv);
  } else {
    o["supervertex_of_vertex"] = nullptr;
  }
  o["region_of_supervertex"] = id_list(s.region_of_supervertex);
  ordered_json regions = ordered_json::array();
  for (const auto& r : s.regions) regions.push_back(region_json(r));
  o["regions"] = std::move(regions);
  return o;
}

// Adds an op's fields to `o`, which already holds "op".
struct OpWriter {
  ordered_json& o;

  void operator()(const ops::ReplaceSegmentation& op) const {
    o["before"] = state_json(op.before);
    o["after"] = state_json(op.after);
  }
  void operator()(const ops::AssignSupervertices& op) const {
    o["supervertices"] = op.supervertices;
    o["from"] = id_list(op.from);
    o["to"] = id_list(op.to);
  }
  void operator()(const ops::CreateRegion& op) const { o["region"] = region_json(op.region); }
  void operator()(const ops::DeleteRegion& op) const { o["region"] = region_json(op.region); }
  void operator()(const ops::SetRegionLabel& op) const {
    o["region"] = hex(op.region);
    o["before"] = hex(op.before);
    o["after"] = hex(op.after);
  }
  void operator()(const ops::SetRegionNote& op) const {
    o["region"] = hex(op.region);
    o["before"] = op.before;
    o["after"] = op.after;
  }
  void operator()(const ops::CreateLabel& op) const { o["label"] = label_json(op.label); }
  void operator()(const ops::DeleteLabel& op) const { o["label"] = label_json(op.label); }
  void operator()(const ops::RenameLabel& op) const {
    o["label"] = hex(op.label);
    o["before"] = op.before;
    o["after"] = op.after;
  }
  void operator()(const ops::RecolorLabel& op) const {
    o["label"] = hex(op.label);
    o["before"] = rgb(op.before);
    o["after"] = rgb(op.after);
  }
  void operator()(const ops::SetLabelClasses& op) const {
    o["label"] = hex(op.label);
    o["nyu40_before"] = nullable(op.nyu40_before);
    o["nyu40_after"] = nullable(op.nyu40_after);
    o["scannet_before"] = nullable(op.scannet_before);
    o["scannet_after"] = nullable(op.scannet_after);
  }
  void operator()(const ops::AddFrame& op) const {
    o["position"] = op.position;
    o["frame"] = frame_json(op.frame);
  }
  void operator()(const ops::RemoveFrame& op) const {
    o["position"] = op.position;
    o["frame"] = frame_json(op.frame);
  }
  void operator()(const ops::SetMask& op) const {
    o["frame"] = hex(op.frame);
    o["before"] = mask_json(op.before);
    o["after"] = mask_json(op.after);
  }
  void operator()(const ops::PaintMask& op) const {
    o["frame"] = hex(op.frame);
    ordered_json edits = ordered_json::array();
    for (const auto& e : op.edits) {
      ordered_json edit = ordered_json::object();
      edit["tile"] = e.tile;
      edit["before"] = tile_json(e.before);
      edit["after"] = tile_json(e.after);
      edits.push_back(std::move(edit));
    }
    o["edits"] = std::move(edits);
  }
  void operator()(const ops::SetMetadata& op) const {
    o["key"] = op.key;
    o["before"] = nullable(op.before);
    o["after"] = nullable(op.after);
  }
};

// ------------------------------------------------------------------------------------------
// Parsing, stage 2: DOM → Change, every type checked, errors with the field path.

struct ParseFailure {
  std::string message;
};

std::string describe(const json& j) {
  switch (j.type()) {
    case json::value_t::object: return "an object";
    case json::value_t::array: return "an array";
    case json::value_t::string: {
      std::string s = j.dump(-1, ' ', false, json::error_handler_t::replace);
      if (s.size() > 40) {
        std::size_t cut = 37;
        while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;  // whole UTF-8 characters
        s = s.substr(0, cut) + "…\"";
      }
      return "string " + s;
    }
    default: return j.dump();
  }
}

bool all_hex(std::string_view s) {
  for (char c : s)
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F'))) return false;
  return true;
}

// Reads a Change from a DOM; throws ParseFailure (caught by change_from_json) with the path of
// the offending field. The entry point, change(), comes last: the helpers' deduced return types
// must be known where it uses them.
class Reader {
 private:
  struct Segment {
    std::string_view key;
    std::size_t index = 0;
    bool is_index = false;
  };

  [[noreturn]] void fail(const std::string& what) const {
    std::string path;
    for (const auto& s : path_) {
      if (s.is_index) {
        path += "[" + std::to_string(s.index) + "]";
      } else {
        if (!path.empty()) path += '.';
        path += s.key;
      }
    }
    throw ParseFailure{path.empty() ? what : path + ": " + what};
  }

  // `j` must be an object with exactly these fields (each read later by field()).
  void object(const json& j, std::initializer_list<std::string_view> fields) {
    if (!j.is_object()) fail("expected an object, got " + describe(j));
    for (const auto& [key, value] : j.get_ref<const json::object_t&>()) {
      bool known = false;
      for (std::string_view f : fields) known = known || f == key;
      if (!known) {
        path_.push_back({key});
        fail("unknown field");
      }
    }
  }

  template <typename F>
  auto field(const json& obj, const char* key, F&& read) {
    path_.push_back({key});
    const auto it = obj.find(key);
    if (it == obj.end()) fail("missing field");
    auto value = read(*it);
    path_.pop_back();
    return value;
  }

  const json::array_t& array(const json& j) {
    if (!j.is_array()) fail("expected an array, got " + describe(j));
    return j.get_ref<const json::array_t&>();
  }

  // Sizes come from the DOM, which the line's length already bounds.
  template <typename F>
  auto list(const json& j, F&& read) {
    const auto& a = array(j);
    std::vector<decltype(read(j))> out;
    out.reserve(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      path_.push_back({{}, i, true});
      out.push_back(read(a[i]));
      path_.pop_back();
    }
    return out;
  }

  std::uint64_t uint(const json& j, std::uint64_t max, const char* what) {
    if (j.is_number_unsigned()) {
      const auto v = j.get<std::uint64_t>();
      if (v <= max) return v;
    }
    fail(std::string("expected ") + what + ", got " + describe(j));
  }

  std::int64_t sint(const json& j, std::int64_t min, std::int64_t max, const char* what) {
    if (j.is_number_unsigned()) {
      const auto v = j.get<std::uint64_t>();
      if (max >= 0 && v <= static_cast<std::uint64_t>(max)) return static_cast<std::int64_t>(v);
    } else if (j.is_number_integer()) {
      const auto v = j.get<std::int64_t>();
      if (v >= min && v <= max) return v;
    }
    fail(std::string("expected ") + what + ", got " + describe(j));
  }

  std::uint32_t u32(const json& j) {
    return static_cast<std::uint32_t>(uint(j, std::numeric_limits<std::uint32_t>::max(), "an unsigned 32-bit integer"));
  }

  int i32(const json& j) {
    return static_cast<int>(sint(j, std::numeric_limits<int>::min(), std::numeric_limits<int>::max(), "a 32-bit integer"));
  }

  double real(const json& j) {
    if (j.is_number()) return j.get<double>();
    if (j.is_string()) {
      const auto& s = j.get_ref<const std::string&>();
      if (s == "NaN") return std::numeric_limits<double>::quiet_NaN();
      if (s == "Infinity") return std::numeric_limits<double>::infinity();
      if (s == "-Infinity") return -std::numeric_limits<double>::infinity();
    }
    fail("expected a number (or \"NaN\", \"Infinity\", \"-Infinity\"), got " + describe(j));
  }

  std::string str(const json& j) {
    if (!j.is_string()) fail("expected a string, got " + describe(j));
    return j.get_ref<const std::string&>();
  }

  template <typename F>
  auto nullable(const json& j, F&& read) -> std::optional<decltype(read(j))> {
    if (j.is_null()) return std::nullopt;
    return read(j);
  }

  template <typename Id>
  Id id(const json& j) {
    if (j.is_string()) {
      const auto& s = j.get_ref<const std::string&>();
      if (s.size() == 16 && all_hex(s))
        if (const auto v = model::id_from_hex(s)) return static_cast<Id>(*v);
    }
    fail("expected an id of 16 hex digits, got " + describe(j));
  }

  Uuid uuid(const json& j) {
    if (j.is_string()) {
      // The exact 8-4-4-4-12 layout, checked here so the rule does not depend on how lenient Uuid::parse is.
      const auto& s = j.get_ref<const std::string&>();
      bool layout = s.size() == 36;
      for (std::size_t i = 0; layout && i < s.size(); ++i) {
        const bool dash = i == 8 || i == 13 || i == 18 || i == 23;
        layout = dash ? s[i] == '-' : all_hex(std::string_view(s).substr(i, 1));
      }
      if (layout)
        if (const auto u = Uuid::parse(s)) return *u;
    }
    fail("expected a UUID (8-4-4-4-12 hex digits), got " + describe(j));
  }

  model::Rgb8 rgb(const json& j) {
    const auto& a = array(j);
    if (a.size() != 3) fail("expected [r, g, b], got " + std::to_string(a.size()) + " entries");
    model::Rgb8 c{};
    for (std::size_t i = 0; i < 3; ++i) {
      path_.push_back({{}, i, true});
      c[i] = static_cast<std::uint8_t>(uint(a[i], 255, "an integer 0 … 255"));
      path_.pop_back();
    }
    return c;
  }

  model::RegionRecord region(const json& j) {
    object(j, {"id", "label", "note"});
    model::RegionRecord r;
    r.id = field(j, "id", [&](const json& v) { return id<RegionId>(v); });
    r.annotation.label = field(j, "label", [&](const json& v) { return id<LabelId>(v); });
    r.annotation.note = field(j, "note", [&](const json& v) { return str(v); });
    return r;
  }

  model::Label label(const json& j) {
    object(j, {"id", "name", "color", "nyu40_id", "scannet_id"});
    model::Label l;
    l.id = field(j, "id", [&](const json& v) { return id<LabelId>(v); });
    l.name = field(j, "name", [&](const json& v) { return str(v); });
    l.color = field(j, "color", [&](const json& v) { return rgb(v); });
    l.nyu40_id = field(j, "nyu40_id", [&](const json& v) { return nullable(v, [&](const json& x) { return i32(x); }); });
    l.scannet_id =
        field(j, "scannet_id", [&](const json& v) { return nullable(v, [&](const json& x) { return i32(x); }); });
    return l;
  }

  model::Frame frame(const json& j) {
    object(j, {"id", "intrinsics", "camera_to_world", "color_image", "depth_image", "timestamp"});
    model::Frame f;
    f.id = field(j, "id", [&](const json& v) { return id<FrameId>(v); });
    f.intrinsics = field(j, "intrinsics", [&](const json& v) {
      object(v, {"fx", "fy", "cx", "cy", "width", "height"});
      model::Intrinsics k;
      k.fx = field(v, "fx", [&](const json& x) { return real(x); });
      k.fy = field(v, "fy", [&](const json& x) { return real(x); });
      k.cx = field(v, "cx", [&](const json& x) { return real(x); });
      k.cy = field(v, "cy", [&](const json& x) { return real(x); });
      k.width = field(v, "width", [&](const json& x) { return u32(x); });
      k.height = field(v, "height", [&](const json& x) { return u32(x); });
      return k;
    });
    f.camera_to_world = field(j, "camera_to_world", [&](const json& v) {
      const auto& a = array(v);
      if (a.size() != 16) fail("expected 16 numbers (row-major 4×4), got " + std::to_string(a.size()));
      Eigen::Matrix4d m;
      for (std::size_t i = 0; i < 16; ++i) {
        path_.push_back({{}, i, true});
        m(static_cast<Eigen::Index>(i / 4), static_cast<Eigen::Index>(i % 4)) = real(a[i]);
        path_.pop_back();
      }
      return m;
    });
    f.color_image = field(j, "color_image", [&](const json& v) { return str(v); });
    f.depth_image = field(j, "depth_image", [&](const json& v) { return str(v); });
    f.timestamp = field(j, "timestamp", [&](const json& v) { return real(v); });
    return f;
  }

  model::Mask::TilePtr tile(const json& j) {
    if (j.is_string()) return MaskTile::uniform(id<RegionId>(j));
    if (j.is_array()) {
      const auto& a = array(j);
      if (a.size() != MaskTile::kPixels)
        fail("a dense tile has " + std::to_string(MaskTile::kPixels) + " pixels, got " + std::to_string(a.size()));
      std::vector<RegionId> pixels;
      pixels.reserve(MaskTile::kPixels);
      for (std::size_t i = 0; i < a.size(); ++i) {
        path_.push_back({{}, i, true});
        pixels.push_back(id<RegionId>(a[i]));
        path_.pop_back();
      }
      return MaskTile::dense(std::move(pixels));
    }
    fail("expected a tile (a region id, or an array of " + std::to_string(MaskTile::kPixels) + "), got " + describe(j));
  }

  model::Mask mask(const json& j) {
    object(j, {"width", "height", "tiles"});
    const std::uint32_t width = field(j, "width", [&](const json& v) { return u32(v); });
    const std::uint32_t height = field(j, "height", [&](const json& v) { return u32(v); });
    auto tiles = field(j, "tiles", [&](const json& v) {
      const std::uint64_t side = MaskTile::kSide;
      const std::uint64_t expected = ((width + side - 1) / side) * ((height + side - 1) / side);
      if (const auto n = array(v).size(); n != expected)
        fail("a " + std::to_string(width) + "×" + std::to_string(height) + " mask has " + std::to_string(expected) +
             " tiles, got " + std::to_string(n));
      return list(v, [&](const json& t) { return tile(t); });
    });
    auto m = model::Mask::from_tiles(width, height, std::move(tiles));
    if (!m) fail(m.error().message);
    return std::move(*m);
  }

  ops::SegmentationState state(const json& j) {
    object(j, {"supervertex_of_vertex", "region_of_supervertex", "regions"});
    ops::SegmentationState s;
    s.segmentation = field(j, "supervertex_of_vertex", [&](const json& v) -> std::shared_ptr<const model::Segmentation> {
      if (v.is_null()) return nullptr;
      const auto& a = array(v);
      model::HugeVector<model::SupervertexIndex> sv;
      sv.reserve(a.size());
      for (std::size_t i = 0; i < a.size(); ++i) {
        path_.push_back({{}, i, true});
        sv.push_back(u32(a[i]));
        path_.pop_back();
      }
      auto seg = model::Segmentation::create(std::move(sv));
      if (!seg) fail(seg.error().message);
      return *seg;
    });
    s.region_of_supervertex = field(j, "region_of_supervertex", [&](const json& v) {
      const std::size_t expected = s.segmentation ? s.segmentation->supervertex_count() : 0;
      if (const auto n = array(v).size(); n != expected)
        fail("has " + std::to_string(n) + " entries, the segmentation has " + std::to_string(expected) +
             " supervertices");
      return list(v, [&](const json& e) { return id<RegionId>(e); });
    });
    s.regions = field(j, "regions", [&](const json& v) { return list(v, [&](const json& e) { return region(e); }); });
    return s;
  }

  // One reader per op kind, selected by the tag.
  ops::ReplaceSegmentation read(const json& j, std::type_identity<ops::ReplaceSegmentation>) {
    object(j, {"op", "before", "after"});
    ops::ReplaceSegmentation op;
    op.before = field(j, "before", [&](const json& v) { return state(v); });
    op.after = field(j, "after", [&](const json& v) { return state(v); });
    return op;
  }
  ops::AssignSupervertices read(const json& j, std::type_identity<ops::AssignSupervertices>) {
    object(j, {"op", "supervertices", "from", "to"});
    ops::AssignSupervertices op;
    op.supervertices = field(j, "supervertices", [&](const json& v) { return list(v, [&](const json& e) { return u32(e); }); });
    op.from = field(j, "from", [&](const json& v) {
      if (array(v).size() != op.supervertices.size())
        fail("has " + std::to_string(v.size()) + " entries, supervertices has " + std::to_string(op.supervertices.size()));
      return list(v, [&](const json& e) { return id<RegionId>(e); });
    });
    op.to = field(j, "to", [&](const json& v) {
      if (array(v).size() != op.supervertices.size())
        fail("has " + std::to_string(v.size()) + " entries, supervertices has " + std::to_string(op.supervertices.size()));
      return list(v, [&](const json& e) { return id<RegionId>(e); });
    });
    return op;
  }
  ops::CreateRegion read(const json& j, std::type_identity<ops::CreateRegion>) {
    object(j, {"op", "region"});
    return {field(j, "region", [&](const json& v) { return region(v); })};
  }
  ops::DeleteRegion read(const json& j, std::type_identity<ops::DeleteRegion>) {
    object(j, {"op", "region"});
    return {field(j, "region", [&](const json& v) { return region(v); })};
  }
  ops::SetRegionLabel read(const json& j, std::type_identity<ops::SetRegionLabel>) {
    object(j, {"op", "region", "before", "after"});
    ops::SetRegionLabel op;
    op.region = field(j, "region", [&](const json& v) { return id<RegionId>(v); });
    op.before = field(j, "before", [&](const json& v) { return id<LabelId>(v); });
    op.after = field(j, "after", [&](const json& v) { return id<LabelId>(v); });
    return op;
  }
  ops::SetRegionNote read(const json& j, std::type_identity<ops::SetRegionNote>) {
    object(j, {"op", "region", "before", "after"});
    ops::SetRegionNote op;
    op.region = field(j, "region", [&](const json& v) { return id<RegionId>(v); });
    op.before = field(j, "before", [&](const json& v) { return str(v); });
    op.after = field(j, "after", [&](const json& v) { return str(v); });
    return op;
  }
  ops::CreateLabel read(const json& j, std::type_identity<ops::CreateLabel>) {
    object(j, {"op", "label"});
    return {field(j, "label", [&](const json& v) { return label(v); })};
  }
  ops::DeleteLabel read(const json& j, std::type_identity<ops::DeleteLabel>) {
    object(j, {"op", "label"});
    return {field(j, "label", [&](const json& v) { return label(v); })};
  }
  ops::RenameLabel read(const json& j, std::type_identity<ops::RenameLabel>) {
    object(j, {"op", "label", "before", "after"});
    ops::RenameLabel op;
    op.label = field(j, "label", [&](const json& v) { return id<LabelId>(v); });
    op.before = field(j, "before", [&](const json& v) { return str(v); });
    op.after = field(j, "after", [&](const json& v) { return str(v); });
    return op;
  }
  ops::RecolorLabel read(const json& j, std::type_identity<ops::RecolorLabel>) {
    object(j, {"op", "label", "before", "after"});
    ops::RecolorLabel op;
    op.label = field(j, "label", [&](const json& v) { return id<LabelId>(v); });
    op.before = field(j, "before", [&](const json& v) { return rgb(v); });
    op.after = field(j, "after", [&](const json& v) { return rgb(v); });
    return op;
  }
  ops::SetLabelClasses read(const json& j, std::type_identity<ops::SetLabelClasses>) {
    object(j, {"op", "label", "nyu40_before", "nyu40_after", "scannet_before", "scannet_after"});
    auto opt_int = [&](const json& v) { return nullable(v, [&](const json& x) { return i32(x); }); };
    ops::SetLabelClasses op;
    op.label = field(j, "label", [&](const json& v) { return id<LabelId>(v); });
    op.nyu40_before = field(j, "nyu40_before", opt_int);
    op.nyu40_after = field(j, "nyu40_after", opt_int);
    op.scannet_before = field(j, "scannet_before", opt_int);
    op.scannet_after = field(j, "scannet_after", opt_int);
    return op;
  }
  ops::AddFrame read(const json& j, std::type_identity<ops::AddFrame>) {
    object(j, {"op", "position", "frame"});
    ops::AddFrame op;
    op.position = field(j, "position", [&](const json& v) { return u32(v); });
    op.frame = field(j, "frame", [&](const json& v) { return frame(v); });
    return op;
  }
  ops::RemoveFrame read(const json& j, std::type_identity<ops::RemoveFrame>) {
    object(j, {"op", "position", "frame"});
    ops::RemoveFrame op;
    op.position = field(j, "position", [&](const json& v) { return u32(v); });
    op.frame = field(j, "frame", [&](const json& v) { return frame(v); });
    return op;
  }
  ops::SetMask read(const json& j, std::type_identity<ops::SetMask>) {
    object(j, {"op", "frame", "before", "after"});
    auto opt_mask = [&](const json& v) { return nullable(v, [&](const json& x) { return mask(x); }); };
    ops::SetMask op;
    op.frame = field(j, "frame", [&](const json& v) { return id<FrameId>(v); });
    op.before = field(j, "before", opt_mask);
    op.after = field(j, "after", opt_mask);
    return op;
  }
  ops::PaintMask read(const json& j, std::type_identity<ops::PaintMask>) {
    object(j, {"op", "frame", "edits"});
    ops::PaintMask op;
    op.frame = field(j, "frame", [&](const json& v) { return id<FrameId>(v); });
    op.edits = field(j, "edits", [&](const json& v) {
      return list(v, [&](const json& e) {
        object(e, {"tile", "before", "after"});
        ops::TileEdit edit;
        edit.tile = field(e, "tile", [&](const json& x) { return u32(x); });
        edit.before = field(e, "before", [&](const json& x) { return tile(x); });
        edit.after = field(e, "after", [&](const json& x) { return tile(x); });
        return edit;
      });
    });
    return op;
  }
  ops::SetMetadata read(const json& j, std::type_identity<ops::SetMetadata>) {
    object(j, {"op", "key", "before", "after"});
    auto opt_str = [&](const json& v) { return nullable(v, [&](const json& x) { return str(x); }); };
    ops::SetMetadata op;
    op.key = field(j, "key", [&](const json& v) { return str(v); });
    op.before = field(j, "before", opt_str);
    op.after = field(j, "after", opt_str);
    return op;
  }

  template <std::size_t... I>
  ops::Op dispatch(std::string_view kind, const json& j, std::index_sequence<I...>) {
    std::optional<ops::Op> out;
    (void)((kind == op_names()[I] &&
            (out.emplace(std::in_place_index<I>, read(j, std::type_identity<std::variant_alternative_t<I, ops::Op>>{})),
             true)) ||
           ...);
    return std::move(*out);
  }

  ops::Op op(const json& j) {
    if (!j.is_object()) fail("expected an op object, got " + describe(j));
    const std::string kind = field(j, "op", [&](const json& v) {
      const std::string k = str(v);
      bool known = false;
      for (std::string_view n : op_names()) known = known || n == k;
      if (!known) fail("unknown op kind " + describe(v));
      return k;
    });
    return dispatch(kind, j, std::make_index_sequence<kOpCount>{});
  }

 public:
  ops::Change change(const json& j) {
    object(j, {"id", "parent", "author", "time_ms", "title", "gesture", "undoes", "ops", "merge_parent", "merged", "resolutions"});
    ops::Change c;
    c.id = field(j, "id", [&](const json& v) { return uuid(v); });
    c.parent = field(j, "parent", [&](const json& v) { return uuid(v); });
    c.author = field(j, "author", [&](const json& v) { return str(v); });
    c.time_ms = field(j, "time_ms", [&](const json& v) {
      return sint(v, std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::max(),
                  "a 64-bit integer");
    });
    c.title = field(j, "title", [&](const json& v) { return str(v); });
    c.gesture = field(j, "gesture", [&](const json& v) { return str(v); });
    c.undoes = field(j, "undoes", [&](const json& v) { return list(v, [&](const json& e) { return uuid(e); }); });
    c.ops = field(j, "ops", [&](const json& v) { return list(v, [&](const json& e) { return op(e); }); });
    // Only merge changes carry these (OPLOG-8).
    if (j.contains("merge_parent")) c.merge_parent = field(j, "merge_parent", [&](const json& v) { return uuid(v); });
    if (j.contains("merged"))
      c.merged = field(j, "merged", [&](const json& v) { return list(v, [&](const json& e) { return change(e); }); });
    if (j.contains("resolutions"))  // HIST-40
      c.resolutions = field(j, "resolutions", [&](const json& v) { return list(v, [&](const json& e) { return resolution(e); }); });
    return c;
  }

  ops::Resolution resolution(const json& j) {
    object(j, {"conflict", "kind", "entity", "choice", "by_prefer", "author", "time_ms"});
    ops::Resolution r;
    r.conflict = field(j, "conflict", [&](const json& v) { return str(v); });
    r.kind = field(j, "kind", [&](const json& v) { return str(v); });
    r.entity = field(j, "entity", [&](const json& v) { return str(v); });
    r.choice = field(j, "choice", [&](const json& v) { return str(v); });
    r.by_prefer = field(j, "by_prefer", [&](const json& v) {
      if (!v.is_boolean()) fail("expected true or false, got " + describe(v));
      return v.get<bool>();
    });
    r.author = field(j, "author", [&](const json& v) { return str(v); });
    r.time_ms = field(j, "time_ms", [&](const json& v) {
      return sint(v, std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::max(),
                  "a 64-bit integer");
    });
    return r;
  }


 private:
  std::vector<Segment> path_;
};

}  // namespace

namespace {
ordered_json change_object(const ops::Change& c);
}

std::string change_to_json(const ops::Change& c) {
  // Strings that are not UTF-8 cannot be JSON; they are written with U+FFFD (OPLOG-3).
  return change_object(c).dump(-1, ' ', false, ordered_json::error_handler_t::replace);
}

namespace {
ordered_json change_object(const ops::Change& c) {
  ordered_json o = ordered_json::object();
  o["id"] = c.id.to_string();
  o["parent"] = c.parent.to_string();
  o["author"] = c.author;
  o["time_ms"] = c.time_ms;
  o["title"] = c.title;
  o["gesture"] = c.gesture;
  ordered_json undoes = ordered_json::array();
  for (const auto& u : c.undoes) undoes.push_back(u.to_string());
  o["undoes"] = std::move(undoes);
  ordered_json list = ordered_json::array();
  for (const auto& op : c.ops) {
    ordered_json j = ordered_json::object();
    j["op"] = ops::op_name(op);
    std::visit(OpWriter{j}, op);
    list.push_back(std::move(j));
  }
  o["ops"] = std::move(list);
  if (!c.merge_parent.is_nil()) o["merge_parent"] = c.merge_parent.to_string();
  if (!c.merged.empty()) {
    ordered_json merged = ordered_json::array();
    for (const auto& m : c.merged) merged.push_back(change_object(m));
    o["merged"] = std::move(merged);
  }
  if (!c.resolutions.empty()) {
    ordered_json list = ordered_json::array();
    for (const auto& r : c.resolutions)
      list.push_back(ordered_json{{"conflict", r.conflict}, {"kind", r.kind}, {"entity", r.entity}, {"choice", r.choice},
                                  {"by_prefer", r.by_prefer}, {"author", r.author}, {"time_ms", r.time_ms}});
    o["resolutions"] = std::move(list);
  }
  return o;
}
}  // namespace

Result<ops::Change> change_from_json(std::string_view line) {
  try {
    // Parsing, stage 1: text → DOM, bounded: a record nests 6 levels, hostile input millions;
    // a duplicate field is an error, as every field has one meaning.
    auto dom = parse_json(line, "", {}, JsonLimits{16, true});
    if (!dom) return dom.error();
    return Reader().change(dom->root);
  } catch (const ParseFailure& f) {
    return Error(ErrorCode::corrupt_data, f.message);
  } catch (const std::exception& e) {
    return Error(ErrorCode::corrupt_data, std::string("unreadable change: ") + e.what());
  }
}

Result<std::vector<ops::Change>> read_oplog(std::istream& in) {
  std::vector<ops::Change> changes;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    auto change = change_from_json(line);
    if (!change) return std::move(change.error().within("line " + std::to_string(number)));
    changes.push_back(std::move(*change));
  }
  if (in.bad()) return Error(ErrorCode::io, "reading the op log failed", "line " + std::to_string(number + 1));
  return changes;
}

void write_oplog(std::ostream& out, std::span<const ops::Change> changes) {
  for (const auto& c : changes) out << change_to_json(c) << '\n';
}

}  // namespace sm::format
