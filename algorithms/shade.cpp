#include "algorithms/shade.hpp"

#include <Eigen/Geometry>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace sm::algo {

RgbImage shade(const RasterResult& raster, const PositionsView& positions, const FacesView& faces,
               std::span<const std::array<std::uint8_t, 3>> colors, const Camera& camera, const ShadeOptions& options) {
  RgbImage image(raster.width, raster.height, options.background);
  const Eigen::Matrix3f r = camera.world_to_camera.topLeftCorner<3, 3>().cast<float>();
  tbb::parallel_for(0, raster.height, [&](int y) {
    for (int x = 0; x < raster.width; ++x) {
      const std::int32_t f = raster.face[static_cast<std::size_t>(y) * raster.width + x];
      if (f < 0) continue;
      const Eigen::Vector3f b = barycentric_at(raster, positions, faces, camera, x, y);
      Eigen::Vector3f color = Eigen::Vector3f::Zero();
      if (options.interpolate) {
        for (int k = 0; k < 3; ++k) {
          const auto& c = colors[faces(f, k)];
          color += std::clamp(b[k], 0.0f, 1.0f) * Eigen::Vector3f(c[0], c[1], c[2]);
        }
      } else {
        int k = 0;
        if (b[1] > b[k]) k = 1;
        if (b[2] > b[k]) k = 2;
        const auto& c = colors[faces(f, k)];
        color = Eigen::Vector3f(c[0], c[1], c[2]);
      }
      // Headlight shading: the face normal against the viewing direction (sign-free, so that
      // meshes of either orientation shade alike).
      const Eigen::Vector3f e1 = positions.row(faces(f, 1)) - positions.row(faces(f, 0));
      const Eigen::Vector3f e2 = positions.row(faces(f, 2)) - positions.row(faces(f, 0));
      const Eigen::Vector3f n = (r * e1.cross(e2)).normalized();
      const Eigen::Vector3f ray =
          Eigen::Vector3f((x - static_cast<float>(camera.cx)) / static_cast<float>(camera.fx),
                          (y - static_cast<float>(camera.cy)) / static_cast<float>(camera.fy), 1.0f)
              .normalized();
      const float lambert = std::isfinite(n.x()) ? std::fabs(n.dot(ray)) : 1.0f;
      const float light = static_cast<float>(1.0 - options.lighting + options.lighting * lambert);
      std::uint8_t* px = image.at(x, y);
      for (int k = 0; k < 3; ++k) px[k] = static_cast<std::uint8_t>(std::clamp(color[k] * light + 0.5f, 0.0f, 255.0f));
    }
  });
  return image;
}

}  // namespace sm::algo
