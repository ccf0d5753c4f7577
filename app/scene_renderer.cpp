#include "app/scene_renderer.hpp"

#include <Eigen/Geometry>

#include <algorithm>

#include "app/mesh_lod.hpp"

namespace sm::app {

namespace {

// Attribute locations shared by both mesh programs.
constexpr GLuint kPosition = 0, kNormal = 1, kColor = 2, kSupervertex = 3;

constexpr const char* kMeshVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec3 color;
layout(location = 3) in uint supervertex;
uniform mat4 view_projection;
uniform usamplerBuffer flags;
out vec3 v_color;
out vec3 v_normal;
flat out uint v_flags;
void main() {
  gl_Position = view_projection * vec4(position, 1.0);
  v_color = color;
  v_normal = normal;
  v_flags = texelFetch(flags, int(supervertex)).r;
}
)";

// Shading is a pure factor on the colour (no additive highlight unless hovered or selected), so
// a screenshot keeps each region's hue: the screenshot test relies on it.
constexpr const char* kShadeFragment = R"(#version 330 core
in vec3 v_color;
in vec3 v_normal;
flat in uint v_flags;
uniform vec3 light_direction;
out vec4 frag;
void main() {
  if ((v_flags & 1u) != 0u) discard;
  float n = length(v_normal) > 0.0 ? abs(dot(normalize(v_normal), light_direction)) : 1.0;
  vec3 c = v_color * (0.55 + 0.45 * n);
  // Selected (APP-33): thin white diagonal hatching over the region's own colour, never a tint
  // that would shift its hue (a blue chair must stay blue, not turn green under yellow).
  if ((v_flags & 4u) != 0u && mod(gl_FragCoord.x + gl_FragCoord.y, 9.0) < 2.0) c = vec3(1.0);
  if ((v_flags & 2u) != 0u) c = mix(c, vec3(1.0), 0.35);
  // What the stroke being drawn will touch (APP-35): bright cyan and near-black stripes, a
  // pattern no region colour resembles (a cyan wall stays distinguishable).
  if ((v_flags & 8u) != 0u)
    c = mod(gl_FragCoord.x - gl_FragCoord.y, 8.0) < 4.0 ? vec3(0.0, 1.0, 1.0) : vec3(0.05, 0.1, 0.12);
  frag = vec4(c, 1.0);
}
)";

constexpr const char* kIdFragment = R"(#version 330 core
flat in uint v_flags;
out uint id;
void main() {
  if ((v_flags & 1u) != 0u) discard;
  id = uint(gl_PrimitiveID) + 1u;
}
)";

constexpr const char* kLineVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
uniform mat4 view_projection;
void main() { gl_Position = view_projection * vec4(position, 1.0); }
)";

constexpr const char* kLineFragment = R"(#version 330 core
out vec4 frag;
void main() { frag = vec4(1.0, 0.35, 0.1, 1.0); }
)";

model::HugeVector<Eigen::Vector3f> area_weighted_normals(const model::Mesh& mesh) {
  const auto p = mesh.positions();
  model::HugeVector<Eigen::Vector3f> n(p.size(), Eigen::Vector3f::Zero());
  for (const auto& f : mesh.faces()) {
    const Eigen::Vector3f fn = (p[f[1]] - p[f[0]]).cross(p[f[2]] - p[f[0]]);  // length = 2 × area
    for (auto v : f) n[v] += fn;
  }
  for (auto& v : n) v.normalize();
  return n;
}

GLuint make_buffer(GLenum target, std::size_t bytes, const void* data, GLenum usage) {
  GLuint b = 0;
  glGenBuffers(1, &b);
  glBindBuffer(target, b);
  glBufferData(target, static_cast<GLsizeiptr>(bytes), data, usage);
  return b;
}

void delete_buffer(GLuint& b) {
  if (b) glDeleteBuffers(1, &b);
  b = 0;
}

}  // namespace

SceneRenderer::~SceneRenderer() {
  for (GLuint* b : {&position_vbo_, &normal_vbo_, &color_vbo_, &supervertex_vbo_, &line_vbo_, &full_ibo_, &coarse_ibo_,
                    &flag_buffer_})
    delete_buffer(*b);
  if (flag_texture_) glDeleteTextures(1, &flag_texture_);
  if (id_fbo_) glDeleteFramebuffers(1, &id_fbo_);
  if (id_color_) glDeleteRenderbuffers(1, &id_color_);
  if (id_depth_) glDeleteRenderbuffers(1, &id_depth_);
  if (vao_) glDeleteVertexArrays(1, &vao_);
  if (line_vao_) glDeleteVertexArrays(1, &line_vao_);
}

Status SceneRenderer::init() {
  SM_TRY(shade_.build(kMeshVertex, kShadeFragment));
  SM_TRY(ids_.build(kMeshVertex, kIdFragment));
  SM_TRY(lines_.build(kLineVertex, kLineFragment));
  glGenVertexArrays(1, &vao_);
  glGenVertexArrays(1, &line_vao_);
  glGenTextures(1, &flag_texture_);
  upload_flags({0});
  return {};
}

MeshUpload prepare_mesh_upload(const model::Mesh& mesh, std::size_t coarse_faces_target) {
  MeshUpload u;
  u.mesh = &mesh;
  if (!mesh.has_normals()) u.normals = area_weighted_normals(mesh);
  u.coarse = app::coarse_faces(mesh, coarse_faces_target);
  return u;
}

void SceneRenderer::set_mesh(const MeshUpload& upload) {
  const model::Mesh& mesh = *upload.mesh;
  for (GLuint* b : {&position_vbo_, &normal_vbo_, &color_vbo_, &supervertex_vbo_, &full_ibo_, &coarse_ibo_})
    delete_buffer(*b);
  vertex_count_ = mesh.vertex_count();
  glBindVertexArray(vao_);
  const auto positions = mesh.positions();
  position_vbo_ = make_buffer(GL_ARRAY_BUFFER, positions.size_bytes(), positions.data(), GL_STATIC_DRAW);
  glVertexAttribPointer(kPosition, 3, GL_FLOAT, GL_FALSE, sizeof(model::Vec3f), nullptr);
  glEnableVertexAttribArray(kPosition);
  if (upload.normals.empty())
    normal_vbo_ = make_buffer(GL_ARRAY_BUFFER, mesh.normals().size_bytes(), mesh.normals().data(), GL_STATIC_DRAW);
  else
    normal_vbo_ = make_buffer(GL_ARRAY_BUFFER, upload.normals.size() * sizeof(Eigen::Vector3f), upload.normals.data(),
                              GL_STATIC_DRAW);
  glVertexAttribPointer(kNormal, 3, GL_FLOAT, GL_FALSE, sizeof(model::Vec3f), nullptr);
  glEnableVertexAttribArray(kNormal);
  color_vbo_ = make_buffer(GL_ARRAY_BUFFER, vertex_count_ * sizeof(model::Rgb8), nullptr, GL_DYNAMIC_DRAW);
  glVertexAttribPointer(kColor, 3, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(model::Rgb8), nullptr);
  glEnableVertexAttribArray(kColor);
  const auto faces = mesh.faces();
  full_ibo_ = make_buffer(GL_ELEMENT_ARRAY_BUFFER, faces.size_bytes(), faces.data(), GL_STATIC_DRAW);
  full_index_count_ = faces.size() * 3;
  glBindVertexArray(0);
  coarse_index_count_ = upload.coarse.size();
  if (!upload.coarse.empty())
    coarse_ibo_ = make_buffer(GL_ELEMENT_ARRAY_BUFFER, upload.coarse.size() * sizeof(std::uint32_t), upload.coarse.data(),
                              GL_STATIC_DRAW);
  // The supervertex buffer comes with set_segmentation, which must follow (SceneView does): an
  // upload of zeros here first would cost a pass over the vertices for nothing.
}

void SceneRenderer::set_segmentation(const model::Segmentation* segmentation, std::size_t vertex_count) {
  delete_buffer(supervertex_vbo_);
  glBindVertexArray(vao_);
  if (segmentation) {
    const auto sv = segmentation->supervertex_of_vertex();
    supervertex_vbo_ = make_buffer(GL_ARRAY_BUFFER, sv.size_bytes(), sv.data(), GL_STATIC_DRAW);
  } else {
    const std::vector<std::uint32_t> zeros(vertex_count, 0);
    supervertex_vbo_ = make_buffer(GL_ARRAY_BUFFER, zeros.size() * 4, zeros.data(), GL_STATIC_DRAW);
  }
  static_assert(sizeof(model::SupervertexIndex) == 4);
  glVertexAttribIPointer(kSupervertex, 1, GL_UNSIGNED_INT, 4, nullptr);
  glEnableVertexAttribArray(kSupervertex);
  glBindVertexArray(0);
}

void SceneRenderer::upload_colors(const std::vector<model::Rgb8>& colors, const std::vector<VertexRange>& runs) {
  if (!color_vbo_ || colors.size() != vertex_count_) return;
  glBindBuffer(GL_ARRAY_BUFFER, color_vbo_);
  for (const auto& r : runs)
    glBufferSubData(GL_ARRAY_BUFFER, static_cast<GLintptr>(r.first * sizeof(model::Rgb8)),
                    static_cast<GLsizeiptr>(r.count * sizeof(model::Rgb8)), colors.data() + r.first);
}

void SceneRenderer::upload_flags(const std::vector<std::uint8_t>& flags) {
  if (!flag_buffer_) glGenBuffers(1, &flag_buffer_);
  glBindBuffer(GL_TEXTURE_BUFFER, flag_buffer_);
  const std::uint8_t none = 0;
  glBufferData(GL_TEXTURE_BUFFER, static_cast<GLsizeiptr>(std::max<std::size_t>(flags.size(), 1)),
               flags.empty() ? &none : flags.data(), GL_DYNAMIC_DRAW);
  glBindTexture(GL_TEXTURE_BUFFER, flag_texture_);
  glTexBuffer(GL_TEXTURE_BUFFER, GL_R8UI, flag_buffer_);
}

void SceneRenderer::set_lines(const std::vector<Eigen::Vector3f>& points) {
  delete_buffer(line_vbo_);
  line_points_ = points.size();
  if (points.empty()) return;
  glBindVertexArray(line_vao_);
  line_vbo_ = make_buffer(GL_ARRAY_BUFFER, points.size() * sizeof(Eigen::Vector3f), points.data(), GL_STATIC_DRAW);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Eigen::Vector3f), nullptr);
  glEnableVertexAttribArray(0);
  glBindVertexArray(0);
}

void SceneRenderer::draw_mesh(const DrawRequest& request, const GlProgram& program, bool coarse) {
  // Back faces are culled, as in ops::render's overviews: from outside, a room is seen through
  // the backs of its near walls. The id pass culls the same, so a pick sees what is drawn.
  glEnable(GL_CULL_FACE);
  glFrontFace(GL_CCW);
  glCullFace(GL_BACK);
  program.use();
  glUniformMatrix4fv(program.uniform("view_projection"), 1, GL_FALSE, request.view_projection.data());
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_BUFFER, flag_texture_);
  glUniform1i(program.uniform("flags"), 0);
  glBindVertexArray(vao_);
  const bool use_coarse = coarse && coarse_index_count_ > 0;
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, use_coarse ? coarse_ibo_ : full_ibo_);
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(use_coarse ? coarse_index_count_ : full_index_count_),
                 GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
}

void SceneRenderer::draw(const DrawRequest& request) {
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, request.width, request.height);
  glClearColor(0.13f, 0.14f, 0.16f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (!has_mesh()) return;
  glEnable(GL_DEPTH_TEST);
  glPolygonMode(GL_FRONT_AND_BACK, request.wireframe ? GL_LINE : GL_FILL);
  shade_.use();
  glUniform3fv(shade_.uniform("light_direction"), 1, request.light_direction.data());
  draw_mesh(request, shade_, request.coarse);
  glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  if (line_points_ > 0) {
    lines_.use();
    glUniformMatrix4fv(lines_.uniform("view_projection"), 1, GL_FALSE, request.view_projection.data());
    glBindVertexArray(line_vao_);
    glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(line_points_));
    glBindVertexArray(0);
  }
}

void SceneRenderer::ensure_id_framebuffer(int width, int height) {
  if (id_fbo_ && id_width_ == width && id_height_ == height) return;
  if (!id_fbo_) {
    glGenFramebuffers(1, &id_fbo_);
    glGenRenderbuffers(1, &id_color_);
    glGenRenderbuffers(1, &id_depth_);
  }
  glBindRenderbuffer(GL_RENDERBUFFER, id_color_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_R32UI, width, height);
  glBindRenderbuffer(GL_RENDERBUFFER, id_depth_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, id_fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, id_color_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, id_depth_);
  id_width_ = width;
  id_height_ = height;
}

std::vector<std::uint32_t> SceneRenderer::draw_ids(const DrawRequest& request) {
  const int w = request.width, h = request.height;
  std::vector<std::uint32_t> ids(static_cast<std::size_t>(w) * h, 0);
  if (!has_mesh()) return ids;
  ensure_id_framebuffer(w, h);
  glBindFramebuffer(GL_FRAMEBUFFER, id_fbo_);
  glViewport(0, 0, w, h);
  const GLuint zero[4] = {0, 0, 0, 0};
  glClearBufferuiv(GL_COLOR, 0, zero);
  glClear(GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  draw_mesh(request, ids_, /*coarse=*/false);  // picking always sees every face
  std::vector<std::uint32_t> bottom_up(ids.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, w, h, GL_RED_INTEGER, GL_UNSIGNED_INT, bottom_up.data());
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  for (int y = 0; y < h; ++y)
    std::copy_n(bottom_up.begin() + static_cast<std::ptrdiff_t>(h - 1 - y) * w, w,
                ids.begin() + static_cast<std::ptrdiff_t>(y) * w);
  return ids;
}

std::vector<std::uint8_t> SceneRenderer::read_rgb(int width, int height) {
  std::vector<std::uint8_t> bottom_up(static_cast<std::size_t>(width) * height * 3), out(bottom_up.size());
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, bottom_up.data());
  const std::size_t row = static_cast<std::size_t>(width) * 3;
  for (int y = 0; y < height; ++y)
    std::copy_n(bottom_up.begin() + static_cast<std::ptrdiff_t>((height - 1 - y) * row), row,
                out.begin() + static_cast<std::ptrdiff_t>(y * row));
  return out;
}

}  // namespace sm::app
