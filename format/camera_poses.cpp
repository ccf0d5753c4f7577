#include "format/camera_poses.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "format/atomic_file.hpp"
#include "format/json_dom.hpp"
#include "format/trajectory.hpp"

namespace sm::format {

namespace {

Error bad_line(const std::filesystem::path& path, std::size_t line, const std::string& what) {
  return Error(ErrorCode::corrupt_data, what, path.string() + ": line " + std::to_string(line));
}

// The numbers of a line; "inf", "-inf" and "nan" read as such (ScanNet writes -inf poses).
std::optional<std::vector<double>> numbers(std::string_view line) {
  std::vector<double> out;
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; };
  for (std::size_t i = 0; i < line.size();) {  // tokens split at white space, without a stream per line
    while (i < line.size() && space(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !space(line[i])) ++i;
    if (i == start) break;
    const std::string_view token = line.substr(start, i - start);
    double v = 0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
    if (ec != std::errc() || end != token.data() + token.size()) {
      if (token == "inf" || token == "+inf") v = INFINITY;
      else if (token == "-inf") v = -INFINITY;
      else if (token == "nan" || token == "-nan") v = NAN;
      else return std::nullopt;
    }
    out.push_back(v);
  }
  return out;
}

// Lines with their numbers, skipping blank and '#' lines.
template <typename Fn>
Status for_each_line(const std::string& text, Fn&& fn) {
  std::size_t number = 0;
  for (std::size_t pos = 0; pos < text.size();) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    ++number;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string_view::npos || line[first] == '#') continue;
    SM_TRY(fn(number, line));
  }
  return {};
}

Result<Trajectory> read_quaternion_list(const std::filesystem::path& path, bool timestamps) {
  auto text = read_file(path, std::size_t{1} << 30);
  if (!text) return text.error();
  Trajectory out;
  const std::size_t expected = timestamps ? 8 : 7;
  SM_TRY(for_each_line(*text, [&](std::size_t line, std::string_view content) -> Status {
    const auto v = numbers(content);
    if (!v || v->size() != expected)
      return bad_line(path, line, timestamps ? "expected 8 numbers: timestamp tx ty tz qx qy qz qw"
                                             : "expected 7 numbers: tx ty tz qx qy qz qw");
    const std::size_t o = timestamps ? 1 : 0;
    const auto pose = pose_from_quaternion({(*v)[o], (*v)[o + 1], (*v)[o + 2]}, (*v)[o + 3], (*v)[o + 4], (*v)[o + 5], (*v)[o + 6]);
    if (!pose) return bad_line(path, line, "the quaternion or position is zero or not finite");
    out.frames.push_back({*pose, timestamps ? (*v)[0] : 0.0, out.frames.size()});
    return {};
  }));
  return out;
}

Result<Eigen::Matrix4d> read_matrix_file(const std::filesystem::path& path) {
  auto text = read_file(path, std::size_t{1} << 20);
  if (!text) return text.error();
  const auto v = numbers(*text);
  if (!v || v->size() != 16) return Error(ErrorCode::corrupt_data, "expected a 4×4 matrix (16 numbers)", path.string());
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i) m(i / 4, i % 4) = (*v)[static_cast<std::size_t>(i)];
  return m;
}

Result<Trajectory> read_scannet_poses(const std::filesystem::path& path) {
  std::error_code ec;
  const auto dir = std::filesystem::is_directory(path / "pose", ec) ? path / "pose" : path;
  if (!std::filesystem::is_directory(dir, ec))
    return Error(ErrorCode::io, "cannot read ScanNet poses from " + path.string() + ": not a folder of pose/<frame>.txt files");
  std::map<std::size_t, std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const auto stem = entry.path().stem().string();
    std::size_t index = 0;
    const auto [end, err] = std::from_chars(stem.data(), stem.data() + stem.size(), index);
    if (entry.path().extension() == ".txt" && err == std::errc() && end == stem.data() + stem.size()) files[index] = entry.path();
  }
  if (ec) return Error(ErrorCode::io, "cannot list " + dir.string() + ": " + ec.message());
  if (files.empty()) return Error(ErrorCode::not_found, "there are no <frame>.txt pose files", dir.string());
  Trajectory out;
  for (const auto& [index, file] : files) {
    auto m = read_matrix_file(file);
    if (!m) return m.error();
    if (!m->allFinite()) {
      // ScanNet marks frames whose tracking was lost with -inf poses.
      out.warnings.push_back(file.string() + ": the pose is not finite (tracking lost); frame " + std::to_string(index) + " skipped");
      continue;
    }
    if (!model::is_rigid(*m)) return Error(ErrorCode::corrupt_data, "the pose is not a rigid transform", file.string());
    out.frames.push_back({*m, 0.0, index});
  }
  return out;
}

// Reads `key = value` lines (ScanNet's scan metadata).
std::map<std::string, std::string> key_values(const std::string& text) {
  std::map<std::string, std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const auto trim = [](std::string s) {
      s.erase(0, s.find_first_not_of(" \t\r"));
      s.erase(s.find_last_not_of(" \t\r") + 1);
      return s;
    };
    out[trim(line.substr(0, eq))] = trim(line.substr(eq + 1));
  }
  return out;
}

Status read_intrinsics_file(const std::filesystem::path& path, IntrinsicsOverrides& k) {
  auto text = read_file(path, std::size_t{1} << 20);
  if (!text) return text.error();
  const auto corrupt = [&](const std::string& what) { return Error(ErrorCode::corrupt_data, what, path.string()); };
  const auto first = text->find_first_not_of(" \t\r\n");
  if (first != std::string::npos && (*text)[first] == '{') {
    auto doc = parse_json(*text, path.string());
    if (!doc) return doc.error();
    const auto& j = doc->root;
    const auto m = j.find("intrinsic_matrix");
    if (!j.is_object() || m == j.end() || !m->is_array() || m->size() != 9 || !j.contains("width") || !j.contains("height") ||
        !j["width"].is_number_unsigned() || !j["height"].is_number_unsigned())
      return corrupt("expected Open3D's camera JSON: width, height, intrinsic_matrix (9 numbers, column-major)");
    for (const auto& v : *m)
      if (!v.is_number()) return corrupt("intrinsic_matrix holds a value that is not a number");
    k.fx = k.fx.value_or((*m)[0].get<double>());
    k.fy = k.fy.value_or((*m)[4].get<double>());
    k.cx = k.cx.value_or((*m)[6].get<double>());
    k.cy = k.cy.value_or((*m)[7].get<double>());
    k.width = k.width.value_or(j["width"].get<std::uint32_t>());
    k.height = k.height.value_or(j["height"].get<std::uint32_t>());
    return {};
  }
  if (text->find('=') != std::string::npos) {
    const auto kv = key_values(*text);
    const auto number = [&](const char* key) -> std::optional<double> {
      const auto it = kv.find(key);
      if (it == kv.end()) return std::nullopt;
      double v = 0;
      const auto [end, ec] = std::from_chars(it->second.data(), it->second.data() + it->second.size(), v);
      if (ec != std::errc()) return std::nullopt;
      return v;
    };
    const auto fx = number("fx_color"), fy = number("fy_color"), cx = number("mx_color"), cy = number("my_color");
    const auto w = number("colorWidth"), h = number("colorHeight");
    if (!fx || !fy || !cx || !cy || !w || !h)
      return corrupt("expected ScanNet's scan metadata: fx_color, fy_color, mx_color, my_color, colorWidth, colorHeight");
    k.fx = k.fx.value_or(*fx);
    k.fy = k.fy.value_or(*fy);
    k.cx = k.cx.value_or(*cx);
    k.cy = k.cy.value_or(*cy);
    k.width = k.width.value_or(static_cast<std::uint32_t>(*w));
    k.height = k.height.value_or(static_cast<std::uint32_t>(*h));
    return {};
  }
  std::vector<double> v;
  Status lines = for_each_line(*text, [&](std::size_t line, std::string_view content) -> Status {
    const auto n = numbers(content);
    if (!n) return bad_line(path, line, "expected numbers");
    v.insert(v.end(), n->begin(), n->end());
    return {};
  });
  if (!lines) return lines;
  if (v.size() == 16 || v.size() == 9) {  // a matrix, row by row: fx 0 cx / 0 fy cy / …
    const std::size_t row = v.size() == 16 ? 4 : 3;
    k.fx = k.fx.value_or(v[0]);
    k.cx = k.cx.value_or(v[2]);
    k.fy = k.fy.value_or(v[row + 1]);
    k.cy = k.cy.value_or(v[row + 2]);
    return {};
  }
  if (v.size() == 6 || v.size() == 4) {  // fx fy cx cy [width height]
    k.fx = k.fx.value_or(v[0]);
    k.fy = k.fy.value_or(v[1]);
    k.cx = k.cx.value_or(v[2]);
    k.cy = k.cy.value_or(v[3]);
    if (v.size() == 6) {
      if (!(v[4] >= 1 && v[5] >= 1 && v[4] <= model::kMaxImageSide && v[5] <= model::kMaxImageSide))
        return corrupt("the image size " + std::to_string(v[4]) + " × " + std::to_string(v[5]) + " is out of range");
      k.width = k.width.value_or(static_cast<std::uint32_t>(v[4]));
      k.height = k.height.value_or(static_cast<std::uint32_t>(v[5]));
    }
    return {};
  }
  return corrupt("expected 'fx fy cx cy [width height]', a 3×3 or 4×4 intrinsic matrix, ScanNet's scan metadata or "
                 "Open3D's camera JSON (" + std::to_string(v.size()) + " numbers found)");
}

Status write_text(const std::filesystem::path& path, const std::string& text) {
  return write_atomically(path, [&](int fd) { return write_all(fd, std::as_bytes(std::span(text.data(), text.size())), path.string()); });
}

}  // namespace

std::map<std::string, std::string> parse_key_values(const std::string& text) { return key_values(text); }
std::optional<std::vector<double>> parse_numbers(std::string_view text) { return numbers(text); }
Result<Eigen::Matrix4d> read_matrix4(const std::filesystem::path& path) { return read_matrix_file(path); }

Status write_scannet_pose(const std::filesystem::path& path, const Eigen::Matrix4d& m) {
  std::string text;
  char buf[128];
  for (int r = 0; r < 4; ++r) {
    std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g %.17g\n", m(r, 0), m(r, 1), m(r, 2), m(r, 3));
    text += buf;
  }
  return write_text(path, text);
}

Status write_scannet_scan_info(const std::filesystem::path& path, const model::Intrinsics& k, std::size_t frames) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "colorHeight = %u\ncolorWidth = %u\nfx_color = %.17g\nfy_color = %.17g\nmx_color = %.17g\nmy_color = %.17g\n"
                "numColorFrames = %zu\n",
                k.height, k.width, k.fx, k.fy, k.cx, k.cy, frames);
  return write_text(path, buf);
}

std::optional<TrajectoryFormat> parse_trajectory_format(const std::string& name) {
  if (name == "redwood" || name == "scenenn") return TrajectoryFormat::redwood;
  if (name == "tum") return TrajectoryFormat::tum;
  if (name == "scannet") return TrajectoryFormat::scannet;
  if (name == "plain") return TrajectoryFormat::plain;
  return std::nullopt;
}

std::optional<Eigen::Matrix4d> pose_from_quaternion(const Eigen::Vector3d& t, double qx, double qy, double qz, double qw) {
  Eigen::Quaterniond q(qw, qx, qy, qz);
  const double norm = q.norm();
  if (!std::isfinite(norm) || norm < 1e-12 || !t.allFinite()) return std::nullopt;
  q.normalize();
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = q.toRotationMatrix();
  m.topRightCorner<3, 1>() = t;
  return m;
}

Result<Trajectory> read_trajectory(const std::filesystem::path& path, TrajectoryFormat format) {
  switch (format) {
    case TrajectoryFormat::tum: return read_quaternion_list(path, true);
    case TrajectoryFormat::plain: return read_quaternion_list(path, false);
    case TrajectoryFormat::scannet: return read_scannet_poses(path);
    case TrajectoryFormat::redwood: break;
  }
  auto poses = read_trajectory_log(path);
  if (!poses) return poses.error();
  Trajectory out;
  for (std::size_t i = 0; i < poses->size(); ++i) {
    if (!model::is_rigid((*poses)[i]))
      return Error(ErrorCode::corrupt_data, "the pose of frame " + std::to_string(i) + " is not a rigid transform (finite, "
                                            "orthonormal rotation, last row 0 0 0 1)", path.string());
    out.frames.push_back({(*poses)[i], 0.0, i});
  }
  return out;
}

Result<model::Intrinsics> read_intrinsics(const std::optional<std::filesystem::path>& path, const IntrinsicsOverrides& overrides) {
  IntrinsicsOverrides k = overrides;
  if (path) SM_TRY(read_intrinsics_file(*path, k));
  std::string missing;
  for (auto [name, known] : {std::pair{"fx", k.fx.has_value()}, {"fy", k.fy.has_value()}, {"cx", k.cx.has_value()},
                             {"cy", k.cy.has_value()}, {"width", k.width.has_value()}, {"height", k.height.has_value()}})
    if (!known) missing += std::string(missing.empty() ? "" : ", ") + name;
  if (!missing.empty())
    return Error(ErrorCode::invalid_argument, "the intrinsics lack " + missing + " (give them with --intrinsics or flags)");
  model::Intrinsics out{*k.fx, *k.fy, *k.cx, *k.cy, *k.width, *k.height};
  if (!model::is_valid(out))
    return Error(ErrorCode::invalid_argument, "the intrinsics are out of range: fx, fy must be > 0 and finite, the size 1 … " +
                                                  std::to_string(model::kMaxImageSide) + " pixels a side");
  return out;
}

}  // namespace sm::format
