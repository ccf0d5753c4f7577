#include "format/trajectory.hpp"

#include <cstdio>
#include <sstream>

#include "format/atomic_file.hpp"

namespace sm::format {

Result<std::vector<Eigen::Matrix4d>> read_trajectory_log(const std::filesystem::path& path) {
  auto text = read_file(path, std::size_t{1} << 30);
  if (!text) return text.error();
  std::istringstream in(*text);
  std::vector<Eigen::Matrix4d> poses;
  std::string line;
  std::size_t number = 0;
  auto fail = [&](const std::string& what) {
    return Error(ErrorCode::corrupt_data, what, path.string() + ": line " + std::to_string(number));
  };
  while (std::getline(in, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    long long a = 0, b = 0, c = 0;
    std::istringstream header(line);
    if (!(header >> a >> b >> c)) return fail("expected a frame header \"i j n\"");
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r) {
      if (!std::getline(in, line)) return fail("the pose of frame " + std::to_string(a) + " is cut short");
      ++number;
      std::istringstream row(line);
      for (int col = 0; col < 4; ++col)
        if (!(row >> m(r, col))) return fail("expected four numbers in row " + std::to_string(r + 1) + " of a pose");
    }
    if (!m.allFinite()) return fail("the pose of frame " + std::to_string(a) + " is not finite");
    poses.push_back(m);
  }
  return poses;
}

Status write_trajectory_log(const std::filesystem::path& path, const std::vector<Eigen::Matrix4d>& poses) {
  std::string text;
  char buf[160];
  for (std::size_t i = 0; i < poses.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%zu %zu %zu\n", i, i, i + 1);
    text += buf;
    for (int r = 0; r < 4; ++r) {
      std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g %.17g\n", poses[i](r, 0), poses[i](r, 1), poses[i](r, 2),
                    poses[i](r, 3));
      text += buf;
    }
  }
  return write_atomically(path, [&](int fd) { return write_all(fd, std::as_bytes(std::span(text.data(), text.size())), path.string()); });
}

}  // namespace sm::format
