#include "format/rgbd_calibration.hpp"

#include <string>

#include "format/atomic_file.hpp"
#include "format/camera_poses.hpp"

namespace sm::format {

namespace {

using KeyValues = std::map<std::string, std::string>;

struct Reader {
  const KeyValues& kv;
  const std::filesystem::path& path;

  Result<std::vector<double>> values(const std::string& key, std::size_t count) const {
    const auto it = kv.find(key);
    if (it == kv.end()) return Error(ErrorCode::corrupt_data, "has no " + key, path.string());
    auto v = parse_numbers(it->second);
    if (!v || v->size() != count)
      return Error(ErrorCode::corrupt_data, key + " must hold " + std::to_string(count) + " number(s)", path.string());
    return *v;
  }
  Result<double> number(const std::string& key) const {
    auto v = values(key, 1);
    if (!v) return v.error();
    return v->front();
  }
  Result<std::uint32_t> side(const std::string& key) const {
    auto v = number(key);
    if (!v) return v.error();
    if (!(*v >= 1 && *v <= model::kMaxImageSide) || *v != static_cast<double>(static_cast<std::uint32_t>(*v)))
      return Error(ErrorCode::corrupt_data, key + " = " + std::to_string(*v) + " is not an image side", path.string());
    return static_cast<std::uint32_t>(*v);
  }
  Result<Eigen::Matrix4d> matrix(const std::string& key) const {
    auto v = values(key, 16);
    if (!v) return v.error();
    Eigen::Matrix4d m;
    for (int i = 0; i < 16; ++i) m(i / 4, i % 4) = (*v)[static_cast<std::size_t>(i)];
    return m;
  }
};

// ScanNet's intrinsic matrices: fx 0 cx 0 / 0 fy cy 0 / …
model::Intrinsics from_matrix(const Eigen::Matrix4d& m, std::uint32_t w, std::uint32_t h) {
  return {m(0, 0), m(1, 1), m(0, 2), m(1, 2), w, h};
}

}  // namespace

Result<RgbdCalibration> read_rgbd_calibration(const std::filesystem::path& path) {
  auto text = read_file(path, std::size_t{1} << 20);
  if (!text) return text.error();
  const KeyValues kv = parse_key_values(*text);
  const Reader r{kv, path};
  RgbdCalibration c;
  std::optional<std::string> extrinsic_key;
  if (kv.count("m_calibrationColorIntrinsic")) {  // <scene>_info.txt
    auto cw = r.side("m_colorWidth"), ch = r.side("m_colorHeight"), dw = r.side("m_depthWidth"), dh = r.side("m_depthHeight");
    for (const auto* s : {&cw, &ch, &dw, &dh})
      if (!*s) return s->error();
    auto ck = r.matrix("m_calibrationColorIntrinsic");
    if (!ck) return ck.error();
    auto dk = r.matrix("m_calibrationDepthIntrinsic");
    if (!dk) return dk.error();
    c.color = from_matrix(*ck, *cw, *ch);
    c.depth = from_matrix(*dk, *dw, *dh);
    if (kv.count("m_depthShift")) {
      auto shift = r.number("m_depthShift");
      if (!shift) return shift.error();
      if (!(*shift > 0)) return Error(ErrorCode::corrupt_data, "m_depthShift must be positive", path.string());
      c.depth_scale = *shift;
    }
    if (kv.count("m_colorToDepthExtrinsics")) extrinsic_key = "m_colorToDepthExtrinsics";
  } else if (kv.count("fx_depth")) {  // <scene>.txt
    Result<double> v[8] = {r.number("fx_color"), r.number("fy_color"), r.number("mx_color"), r.number("my_color"),
                           r.number("fx_depth"), r.number("fy_depth"), r.number("mx_depth"), r.number("my_depth")};
    for (const auto& x : v)
      if (!x) return x.error();
    auto cw = r.side("colorWidth"), ch = r.side("colorHeight"), dw = r.side("depthWidth"), dh = r.side("depthHeight");
    for (const auto* s : {&cw, &ch, &dw, &dh})
      if (!*s) return s->error();
    c.color = {*v[0], *v[1], *v[2], *v[3], *cw, *ch};
    c.depth = {*v[4], *v[5], *v[6], *v[7], *dw, *dh};
    if (kv.count("colorToDepthExtrinsics")) extrinsic_key = "colorToDepthExtrinsics";
  } else {
    return Error(ErrorCode::corrupt_data,
                 "expected ScanNet's <scene>_info.txt (m_calibrationColorIntrinsic …) or <scene>.txt (fx_depth …)",
                 path.string());
  }
  if (!model::is_valid(c.color)) return Error(ErrorCode::corrupt_data, "the colour intrinsics are not usable", path.string());
  if (!model::is_valid(c.depth)) return Error(ErrorCode::corrupt_data, "the depth intrinsics are not usable", path.string());
  if (extrinsic_key) {
    auto m = r.matrix(*extrinsic_key);
    if (!m) return m.error();
    if (!model::is_rigid(*m)) return Error(ErrorCode::corrupt_data, *extrinsic_key + " is not a rigid transform", path.string());
    c.color_to_depth = *m;
  }
  return c;
}

}  // namespace sm::format
