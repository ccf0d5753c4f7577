#include "algorithms/project_labels.hpp"

#include <tbb/parallel_for.h>

namespace sm::algo {

ProjectedLabels project_labels(const PositionsView& positions, const FacesView& faces,
                               std::span<const std::int32_t> label_of_vertex, const RasterOptions& options,
                               const FaceChunks* chunks) {
  RasterResult raster = rasterize(positions, faces, options, chunks);
  ProjectedLabels out;
  out.width = raster.width;
  out.height = raster.height;
  out.labels.assign(raster.face.size(), -1);
  tbb::parallel_for(0, raster.height, [&](int y) {
    for (int x = 0; x < raster.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(raster.width) + static_cast<std::size_t>(x);
      const std::int32_t f = raster.face[i];
      if (f < 0) continue;
      const std::int32_t a = label_of_vertex[faces(f, 0)], b = label_of_vertex[faces(f, 1)], c = label_of_vertex[faces(f, 2)];
      if (a == b && b == c) {
        out.labels[i] = a;  // most faces: no need to find the nearest vertex
        continue;
      }
      const Eigen::Vector3f w = barycentric_at(raster, positions, faces, options.camera, x, y);
      int k = 0;
      if (w[1] > w[k]) k = 1;
      if (w[2] > w[k]) k = 2;
      out.labels[i] = label_of_vertex[faces(f, k)];
    }
  });
  out.depth = std::move(raster.depth);
  for (auto& l : out.labels)
    if (l < 0) l = -1;
  return out;
}

}  // namespace sm::algo
