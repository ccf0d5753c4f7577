#include "ops/reconstruct.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

namespace sm::ops {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kMaxPosition = 1.0e5;  // metres: keeps voxel coordinates far inside int range
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

algo::Camera camera_of(const model::Intrinsics& k, const Eigen::Matrix4d& camera_to_world) {
  return {k.fx, k.fy, k.cx, k.cy, static_cast<int>(k.width), static_cast<int>(k.height), camera_to_world.inverse()};
}

Status check_frame(const ReconstructFrame& f) {
  if (!model::is_rigid(f.frame.camera_to_world))
    return Error(ErrorCode::invalid_argument, "the pose of " + f.depth_source + " is not a finite rigid transform");
  if (f.frame.camera_to_world.topRightCorner<3, 1>().cwiseAbs().maxCoeff() > kMaxPosition)
    return Error(ErrorCode::invalid_argument, "the pose of " + f.depth_source + " lies more than 100 km from the origin");
  const auto& k = f.frame.intrinsics;
  const bool finite = std::isfinite(k.fx) && std::isfinite(k.fy) && std::isfinite(k.cx) && std::isfinite(k.cy);
  if (!finite || !(k.fx > 0) || !(k.fy > 0) || k.width == 0 || k.height == 0 || k.width > model::kMaxImageSide ||
      k.height > model::kMaxImageSide)
    return Error(ErrorCode::invalid_argument, "the intrinsics of " + f.depth_source + " are not usable");
  return {};
}

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

Status check_images(const ReconstructFrame& f, const RgbdImages& images) {
  const auto& k = f.frame.intrinsics;
  const int w = static_cast<int>(k.width), h = static_cast<int>(k.height);
  if (images.depth_width != w || images.depth_height != h ||
      images.depth.size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(h))
    return Error(ErrorCode::invalid_argument, f.depth_source + " is " + size_text(images.depth_width, images.depth_height) +
                                                  ", the intrinsics say " + size_text(w, h));
  if (images.color.width != w || images.color.height != h)
    return Error(ErrorCode::invalid_argument, f.color_source + " is " + size_text(images.color.width, images.color.height) +
                                                  ", the intrinsics and depth say " + size_text(w, h));
  return {};
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

std::string ReconstructOptions::validate() const {
  if (auto e = tsdf.validate(); !e.empty()) return e;
  if (!(depth_scale > 0) || !std::isfinite(depth_scale)) return "depth scale must be a positive number of units per metre";
  if (auto e = normals.validate(); !e.empty()) return e;
  return colors.validate();
}

Result<Reconstruction> reconstruct(const std::vector<ReconstructFrame>& frames, const RgbdLoader& load,
                                   const ReconstructOptions& options, const ChangeMeta& meta,
                                   const ReconstructProgress& progress) {
  if (auto e = options.validate(); !e.empty()) return Error(ErrorCode::invalid_argument, e);
  if (frames.empty()) return Error(ErrorCode::invalid_argument, "no frames to reconstruct from");
  for (const auto& f : frames) SM_TRY(check_frame(f));
  const auto report = [&](const char* stage, std::size_t done) {
    if (progress) progress(stage, done, frames.size());
  };
  ReconstructStats stats;
  stats.frames = frames.size();

  // 1. Fusion.
  auto start = Clock::now();
  algo::TsdfVolume volume(options.tsdf);
  std::size_t valid_pixels = 0;
  std::vector<float> metres;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    report("fusing", i);
    auto images = load(i);
    if (!images) return images.error();
    SM_TRY(check_images(frames[i], *images));
    metres.resize(images->depth.size());
    const float to_metres = static_cast<float>(1.0 / options.depth_scale);
    for (std::size_t p = 0; p < metres.size(); ++p) metres[p] = static_cast<float>(images->depth[p]) * to_metres;
    const auto camera = camera_of(frames[i].frame.intrinsics, frames[i].frame.camera_to_world);
    valid_pixels += volume.integrate({images->depth_width, images->depth_height, metres}, camera).valid_pixels;
  }
  report("fusing", frames.size());
  stats.fuse_seconds = seconds_since(start);
  if (valid_pixels == 0)
    return Error(ErrorCode::invalid_argument, "no frame has a depth within " + number(options.tsdf.min_depth) + " … " +
                                                  number(options.tsdf.max_depth) + " m (depth scale " +
                                                  number(options.depth_scale) + " units per metre)",
                 frames.front().depth_source);

  // 2. Meshing.
  start = Clock::now();
  report("meshing", 0);
  const auto mc = volume.extract_mesh();
  stats.blocks = volume.block_count();
  stats.mesh_seconds = seconds_since(start);
  if (mc.faces.rows() == 0) return Error(ErrorCode::invalid_argument, "the frames fuse into no surface");

  // 3. Colours: the median over the frames that see each vertex.
  start = Clock::now();
  algo::MedianVertexColors colors(mc.positions, mc.faces, options.colors);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    report("colouring", i);
    auto images = load(i);
    if (!images) return images.error();
    SM_TRY(check_images(frames[i], *images));  // the files may have changed since the first pass
    colors.add_frame(images->color, camera_of(frames[i].frame.intrinsics, frames[i].frame.camera_to_world));
  }
  report("colouring", frames.size());
  const auto vertex_colors = colors.finish();
  stats.unseen_vertices = colors.unseen_vertices();
  const auto normals = algo::vertex_normals(mc.positions, mc.faces, options.normals);
  stats.color_seconds = seconds_since(start);

  model::MeshData data;
  const auto nv = static_cast<std::size_t>(mc.positions.rows()), nf = static_cast<std::size_t>(mc.faces.rows());
  data.positions.resize(nv);
  data.normals.resize(nv);
  data.colors.resize(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    const auto r = static_cast<Eigen::Index>(v);
    data.positions[v] = mc.positions.row(r).transpose();
    data.normals[v] = normals.normals.row(r).transpose();
    data.colors[v] = vertex_colors[v];
  }
  data.faces.resize(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    const auto r = static_cast<Eigen::Index>(f);
    data.faces[f] = {mc.faces(r, 0), mc.faces(r, 1), mc.faces(r, 2)};
  }
  auto mesh = model::Mesh::create(std::move(data));
  if (!mesh) return mesh.error();
  stats.vertices = nv;
  stats.faces = nf;

  History history{model::Document(*mesh)};
  auto done = history.edit(meta, [&](ChangeBuilder& b) -> Status {
    SM_TRY(b.set_metadata("source", "scenemark reconstruct"));
    SM_TRY(b.set_metadata("voxel_size", number(options.tsdf.voxel_size)));
    SM_TRY(b.set_metadata("truncation", number(options.tsdf.truncation)));
    SM_TRY(b.set_metadata("depth_range", number(options.tsdf.min_depth) + " " + number(options.tsdf.max_depth)));
    SM_TRY(b.set_metadata("depth_scale", number(options.depth_scale)));
    for (const auto& f : frames) {
      auto id = b.add_frame(f.frame);
      if (!id) return id.error().within(f.depth_source);
    }
    return {};
  });
  if (!done) return done.error();
  return Reconstruction{std::move(history), stats};
}

}  // namespace sm::ops
