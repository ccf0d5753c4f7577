#include "algorithms/photo_clutter.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <random>

namespace sm::algo {

namespace {

struct WallPatch {
  int wall = 0;            // 0: x = min, 1: x = max, 2: y = min, 3: y = max
  double u0 = 0, u1 = 0;   // along the wall (metres)
  double v0 = 0, v1 = 0;   // height (metres)
};

// The wall a point lies on (within 5 cm of a side of the room), −1 if none; u along it.
int wall_of(const Eigen::Vector3d& p, const Eigen::AlignedBox3d& room, double& u) {
  const double tol = 0.05;
  if (std::abs(p.x() - room.min().x()) < tol) return u = p.y(), 0;
  if (std::abs(p.x() - room.max().x()) < tol) return u = p.y(), 1;
  if (std::abs(p.y() - room.min().y()) < tol) return u = p.x(), 2;
  if (std::abs(p.y() - room.max().y()) < tol) return u = p.x(), 3;
  return -1;
}

float fract(double v) { return static_cast<float>(v - std::floor(v)); }

std::uint32_t hash32(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return static_cast<std::uint32_t>((z ^ (z >> 31)) >> 8);
}

}  // namespace

void add_photo_clutter(RgbImage& image, std::span<const std::int32_t> instance, std::span<const float> depth,
                       std::span<const ClutterSurface> surface_of_instance, const Camera& camera,
                       const Eigen::AlignedBox3d& room, std::size_t frame, const PhotoClutterOptions& o) {
  const int w = image.width, h = image.height;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  if (n == 0 || instance.size() != n || depth.size() != n) return;
  const double scale = std::max(w, h) / 640.0;
  std::mt19937_64 rng(o.seed * 0x9e3779b97f4a7c15ull + frame);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const Eigen::Vector3d size = room.sizes();

  // The walls' curtains (vertical folds over a span, full height) and pictures (a dark frame
  // around a lighter canvas), drawn in the walls' own coordinates so they move with the view.
  std::vector<WallPatch> curtains, pictures;
  const auto wall_length = [&](int wall) { return wall < 2 ? size.y() : size.x(); };
  const auto wall_start = [&](int wall) { return wall < 2 ? room.min().y() : room.min().x(); };
  for (int i = 0; i < o.curtains; ++i) {
    WallPatch c;
    c.wall = static_cast<int>(uni(rng) * 4) % 4;
    const double len = wall_length(c.wall), width = 0.6 + 0.8 * uni(rng);
    c.u0 = wall_start(c.wall) + uni(rng) * std::max(0.0, len - width), c.u1 = c.u0 + width;
    c.v0 = room.min().z(), c.v1 = room.max().z();
    curtains.push_back(c);
  }
  for (int i = 0; i < o.pictures; ++i) {
    WallPatch c;
    c.wall = static_cast<int>(uni(rng) * 4) % 4;
    const double len = wall_length(c.wall), width = 0.3 + 0.5 * uni(rng), height = 0.25 + 0.4 * uni(rng);
    c.u0 = wall_start(c.wall) + uni(rng) * std::max(0.0, len - width), c.u1 = c.u0 + width;
    c.v0 = room.min().z() + 1.0 + uni(rng) * 0.6, c.v1 = c.v0 + height;
    pictures.push_back(c);
  }
  const double fold = 0.08 + 0.06 * uni(rng);  // curtain fold period, metres
  const double spine = 0.02 + 0.02 * uni(rng); // book spine width, metres
  const Eigen::Matrix4d to_world = camera.world_to_camera.inverse();

  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t p = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
      if (instance[p] < 0 || depth[p] <= 0 || static_cast<std::size_t>(instance[p]) >= surface_of_instance.size()) continue;
      const double z = depth[p];
      const Eigen::Vector4d c((x - camera.cx) / camera.fx * z, (y - camera.cy) / camera.fy * z, z, 1.0);
      const Eigen::Vector3d world = (to_world * c).head<3>();
      float gain = 1.0f;
      float tint[3] = {0, 0, 0};
      switch (surface_of_instance[static_cast<std::size_t>(instance[p])]) {
        case ClutterSurface::floor: {
          // Tiles: grout lines 1 cm wide, each tile a little lighter or darker, and grain.
          const double a = world.x() / o.tile_size_m, b = world.y() / o.tile_size_m;
          const double grout = 0.01 / o.tile_size_m;
          if (fract(a) < grout || fract(b) < grout) gain = 0.72f;
          else gain = 0.92f + 0.16f * static_cast<float>(hash32(o.seed ^ (static_cast<std::uint64_t>(std::floor(a)) * 73856093u) ^
                                                                 (static_cast<std::uint64_t>(std::floor(b)) * 19349663u)) % 1000) / 1000.0f;
          break;
        }
        case ClutterSurface::wall: {
          double u = 0;
          const int wall = wall_of(world, room, u);
          if (wall < 0) break;
          for (const auto& c : curtains)
            if (c.wall == wall && u >= c.u0 && u < c.u1) {
              gain = 0.6f + 0.4f * static_cast<float>(0.5 + 0.5 * std::sin(2 * M_PI * (u - c.u0) / fold));
              tint[0] = 25, tint[1] = 20, tint[2] = 5;
            }
          for (const auto& c : pictures)
            if (c.wall == wall && u >= c.u0 && u < c.u1 && world.z() >= c.v0 && world.z() < c.v1) {
              const double edge = std::min({u - c.u0, c.u1 - u, world.z() - c.v0, c.v1 - world.z()});
              gain = edge < 0.03 ? 0.3f : 1.15f;
              if (edge >= 0.03) tint[0] = -20, tint[1] = 10, tint[2] = 30;
            }
          break;
        }
        case ClutterSurface::books: {
          // Spines: bands along the shelf, each its own colour.
          const double s = (world.x() + world.y()) / spine;
          const std::uint32_t band = hash32(o.seed ^ static_cast<std::uint64_t>(std::floor(s) + 1e6));
          gain = 0.55f + 0.6f * static_cast<float>(band % 1000) / 1000.0f;
          tint[0] = static_cast<float>(static_cast<int>(band >> 10) % 60 - 30);
          tint[1] = static_cast<float>(static_cast<int>(band >> 16) % 60 - 30);
          tint[2] = static_cast<float>(static_cast<int>(band >> 22) % 60 - 30);
          break;
        }
        case ClutterSurface::plain: break;
      }
      std::uint8_t* px = image.at(x, y);
      for (int k = 0; k < 3; ++k) px[k] = static_cast<std::uint8_t>(std::clamp(px[k] * gain + tint[k], 0.0f, 255.0f));
    }

  cv::Mat rgb(h, w, CV_8UC3, image.pixels.data());
  // Specular highlights: bright spots that are no object's boundary.
  for (int i = 0; i < o.highlights; ++i) {
    const double cx = uni(rng) * w, cy = uni(rng) * h, r = (4 + 10 * uni(rng)) * scale;
    const int x0 = std::max(0, static_cast<int>(cx - 2 * r)), x1 = std::min(w, static_cast<int>(cx + 2 * r) + 1);
    const int y0 = std::max(0, static_cast<int>(cy - 2 * r)), y1 = std::min(h, static_cast<int>(cy + 2 * r) + 1);
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        const double d2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (r * r);
        const double a = std::exp(-d2) * 0.9;
        std::uint8_t* px = image.at(x, y);
        for (int k = 0; k < 3; ++k) px[k] = static_cast<std::uint8_t>(std::clamp(px[k] + (255 - px[k]) * a, 0.0, 255.0));
      }
  }
  // Motion blur: a line kernel in a random direction.
  const double blur = o.max_motion_blur * scale * uni(rng);
  if (blur >= 1.0) {
    const int size = static_cast<int>(std::ceil(blur)) | 1;
    cv::Mat kernel = cv::Mat::zeros(size, size, CV_32F);
    const double angle = uni(rng) * M_PI;
    const cv::Point2d centre(size / 2.0 - 0.5, size / 2.0 - 0.5), dir(std::cos(angle) * blur / 2, std::sin(angle) * blur / 2);
    cv::line(kernel, centre - dir, centre + dir, cv::Scalar(1.0), 1, cv::LINE_AA);
    kernel /= std::max(1e-6, cv::sum(kernel)[0]);
    cv::filter2D(rgb, rgb, -1, kernel, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  }
  // Exposure: a gain for the whole frame; then sensor noise.
  const double exposure = 1.0 + o.max_exposure_change * (2 * uni(rng) - 1);
  std::normal_distribution<double> noise(0.0, o.noise_sigma);
  for (auto& v : image.pixels) v = static_cast<std::uint8_t>(std::clamp(std::lround(v * exposure + noise(rng)), 0l, 255l));
  // The black border, with a soft rim (as ScanNet's colour frames have it).
  const int border = static_cast<int>(std::lround(o.border * scale));
  if (border > 0)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const int d = std::min({x, y, w - 1 - x, h - 1 - y});
        if (d > border + 1) continue;
        const double keep = d < border ? 0.03 : (d == border ? 0.35 : 0.7);
        std::uint8_t* px = image.at(x, y);
        for (int k = 0; k < 3; ++k) px[k] = static_cast<std::uint8_t>(px[k] * keep);
      }
}

}  // namespace sm::algo
