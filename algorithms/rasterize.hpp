#pragma once
// CPU z-buffer rendering of a triangle mesh from a pinhole camera: per pixel, the depth and the
// face seen. Colours, vertex ids or any per-vertex attribute follow from the face and its
// perspective-correct barycentric coordinates. Serves frame generation, `render`, stroke
// picking and the projection of 3D labels into frames.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

namespace sm::algo {

// Pinhole camera: x right, y down, z forward; pixel (0, 0) is the centre of the top-left pixel.
struct Camera {
  double fx = 525, fy = 525, cx = 319.5, cy = 239.5;
  int width = 640, height = 480;
  Eigen::Matrix4d world_to_camera = Eigen::Matrix4d::Identity();
};

struct RasterOptions {
  Camera camera;
  double near = 0.05;  // metres; triangles reaching nearer are skipped (never clipped)
  double far = 50.0;
  bool cull_back_faces = false;  // skip triangles seen from behind (counter-clockwise = front)
  int threads = 0;               // 0: as many as the machine has

  std::string validate() const;  // empty when valid
};

struct RasterResult {
  int width = 0, height = 0;
  std::vector<float> depth;        // camera z in metres per pixel, row-major; 0 where nothing
  std::vector<std::int32_t> face;  // face index per pixel; -1 where nothing

  bool covered(int x, int y) const { return face[static_cast<std::size_t>(y) * width + x] >= 0; }
};

using PositionsView = Eigen::Ref<const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>>;
using FacesView = Eigen::Ref<const Eigen::Matrix<std::uint32_t, Eigen::Dynamic, 3, Eigen::RowMajor>>;

// Bounding boxes of runs of consecutive faces, computed once per mesh, so that each view skips
// whole runs outside its frustum (meshers and scanners emit faces with spatial locality).
struct FaceChunks {
  std::size_t chunk_size = 512;
  std::vector<Eigen::AlignedBox3f> bounds;  // chunk i: faces [i·chunk_size, (i+1)·chunk_size)
};
FaceChunks chunk_faces(const PositionsView& positions, const FacesView& faces, std::size_t chunk_size = 512);

// positions: #V by 3 (world, metres); faces: #F by 3 vertex indices. With `chunks` (from
// chunk_faces on the same mesh), runs of faces outside the view are skipped unread.
RasterResult rasterize(const PositionsView& positions, const FacesView& faces, const RasterOptions& options,
                       const FaceChunks* chunks = nullptr);

// Perspective-correct barycentric coordinates of pixel (x, y) in the face it shows.
Eigen::Vector3f barycentric_at(const RasterResult& result, const PositionsView& positions, const FacesView& faces,
                               const Camera& camera, int x, int y);

// Per pixel, the vertex of the seen face nearest to the pixel's surface point (-1 where nothing).
std::vector<std::int32_t> vertex_at_pixels(const RasterResult& result, const PositionsView& positions,
                                           const FacesView& faces, const Camera& camera);

}  // namespace sm::algo
