#pragma once
// Everything the 3D view keeps on the GPU and how it draws it (OpenGL 3.3 core):
//  - vertex buffers: position, normal, colour (RGB8, updated by runs), supervertex index;
//  - index buffers: the full mesh and a coarse level for drawing while the camera moves;
//  - one byte of flags per supervertex in a texture buffer (hidden, hovered, selected), so that
//    hover, selection and "hide labelled" cost S bytes, never a pass over the vertices;
//  - an id pass into an offscreen R32UI framebuffer: face index + 1 per pixel, for picking.

#include <epoxy/gl.h>

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <vector>

#include "app/gl_program.hpp"
#include "app/vertex_color_cache.hpp"
#include "model/document.hpp"
#include "model/huge_allocator.hpp"

namespace sm::app {

namespace flag {
inline constexpr std::uint8_t hidden = 1, hovered = 2, selected = 4, preview = 8;  // preview: APP-35
}

struct DrawRequest {
  Eigen::Matrix4f view_projection = Eigen::Matrix4f::Identity();
  Eigen::Vector3f light_direction = Eigen::Vector3f::UnitZ();  // towards the light, world
  int width = 1, height = 1;                                   // framebuffer pixels
  bool wireframe = false;
  bool coarse = false;  // draw the coarse level (when there is one)
};

// The CPU half of SceneRenderer::set_mesh — normals when the mesh has none, the coarse level —
// computed apart from any OpenGL context, so that it can run on another thread while the
// window and the context start (app/document_preload.hpp).
struct MeshUpload {
  const model::Mesh* mesh = nullptr;
  // Huge-page arrays: on these machines the first touch of fresh pages costs more than filling them.
  model::HugeVector<Eigen::Vector3f> normals;  // empty: the mesh's own
  model::HugeVector<std::uint32_t> coarse;     // coarse level faces; empty: the mesh is small enough
};
MeshUpload prepare_mesh_upload(const model::Mesh& mesh, std::size_t coarse_faces_target = 150'000);

class SceneRenderer {
 public:
  SceneRenderer() = default;
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;
  ~SceneRenderer();

  // Compiles the shaders; needs a current OpenGL 3.3 core context.
  Status init();

  // New mesh: uploads positions, normals (area-weighted when the mesh has none), faces, and the
  // coarse level (built here when the mesh has more than `coarse_above` faces).
  void set_mesh(const model::Mesh& mesh, std::size_t coarse_faces_target = 150'000) {
    set_mesh(prepare_mesh_upload(mesh, coarse_faces_target));
  }
  void set_mesh(const MeshUpload& upload);
  // Supervertex of every vertex (null: unsegmented, everything is supervertex 0). Must follow
  // every set_mesh.
  void set_segmentation(const model::Segmentation* segmentation, std::size_t vertex_count);
  void upload_colors(const std::vector<model::Rgb8>& colors, const std::vector<VertexRange>& runs);
  void upload_flags(const std::vector<std::uint8_t>& flags);
  // Line segments (pairs of points, world) drawn over the scene: the current frame's camera.
  void set_lines(const std::vector<Eigen::Vector3f>& segment_points);

  void draw(const DrawRequest& request);
  // Face index + 1 under every pixel (0: background), rows top to bottom.
  std::vector<std::uint32_t> draw_ids(const DrawRequest& request);
  // The default framebuffer's back buffer as RGB, rows top to bottom (call right after draw).
  std::vector<std::uint8_t> read_rgb(int width, int height);

  bool has_mesh() const { return full_index_count_ > 0; }
  bool has_supervertices() const { return supervertex_vbo_ != 0; }
  std::size_t full_faces() const { return full_index_count_ / 3; }
  std::size_t coarse_faces() const { return coarse_index_count_ / 3; }

 private:
  void draw_mesh(const DrawRequest& request, const GlProgram& program, bool coarse);
  void ensure_id_framebuffer(int width, int height);

  GlProgram shade_, ids_, lines_;
  GLuint vao_ = 0, line_vao_ = 0;
  GLuint position_vbo_ = 0, normal_vbo_ = 0, color_vbo_ = 0, supervertex_vbo_ = 0, line_vbo_ = 0;
  GLuint full_ibo_ = 0, coarse_ibo_ = 0;
  GLuint flag_buffer_ = 0, flag_texture_ = 0;
  GLuint id_fbo_ = 0, id_color_ = 0, id_depth_ = 0;
  int id_width_ = 0, id_height_ = 0;
  std::size_t full_index_count_ = 0, coarse_index_count_ = 0, vertex_count_ = 0, line_points_ = 0;
};

}  // namespace sm::app
