#include "ops/reconstruct.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>

#include <Eigen/SVD>

namespace sm::ops {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kMaxPosition = 1.0e5;  // metres: keeps voxel coordinates far inside int range
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

algo::Camera camera_of(const model::Intrinsics& k, const Eigen::Matrix4d& camera_to_world) {
  return {k.fx, k.fy, k.cx, k.cy, static_cast<int>(k.width), static_cast<int>(k.height), camera_to_world.inverse()};
}

const model::Intrinsics& depth_intrinsics(const ReconstructFrame& f) {
  return f.depth_intrinsics ? *f.depth_intrinsics : f.frame.intrinsics;
}

// The depth camera's pose: colour pose · (colour → depth)⁻¹.
Eigen::Matrix4d depth_to_world(const ReconstructFrame& f) {
  Eigen::Matrix4d depth_to_color = Eigen::Matrix4d::Identity();
  const Eigen::Matrix3d R = f.color_to_depth.topLeftCorner<3, 3>();
  depth_to_color.topLeftCorner<3, 3>() = R.transpose();
  depth_to_color.topRightCorner<3, 1>() = -R.transpose() * f.color_to_depth.topRightCorner<3, 1>();
  return f.frame.camera_to_world * depth_to_color;
}

Status check_intrinsics(const model::Intrinsics& k, const std::string& which, const std::string& source) {
  if (!model::is_valid(k)) return Error(ErrorCode::invalid_argument, "the " + which + " intrinsics of " + source + " are not usable");
  return {};
}

Status check_frame(const ReconstructFrame& f) {
  if (!model::is_rigid(f.color_to_depth))
    return Error(ErrorCode::invalid_argument, "the colour-to-depth transform of " + f.depth_source + " is not rigid");
  if (!model::is_rigid(f.frame.camera_to_world))
    return Error(ErrorCode::invalid_argument, "the pose of " + f.depth_source + " is not a finite rigid transform");
  if (f.frame.camera_to_world.topRightCorner<3, 1>().cwiseAbs().maxCoeff() > kMaxPosition)
    return Error(ErrorCode::invalid_argument, "the pose of " + f.depth_source + " lies more than 100 km from the origin");
  SM_TRY(check_intrinsics(f.frame.intrinsics, "colour", f.color_source));
  return check_intrinsics(depth_intrinsics(f), "depth", f.depth_source);
}

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

Status check_images(const ReconstructFrame& f, const RgbdImages& images) {
  const auto& dk = depth_intrinsics(f);
  const int dw = static_cast<int>(dk.width), dh = static_cast<int>(dk.height);
  const std::string which = f.depth_intrinsics ? "the depth intrinsics say " : "the intrinsics say ";
  if (images.depth_width != dw || images.depth_height != dh ||
      images.depth.size() != static_cast<std::size_t>(dw) * static_cast<std::size_t>(dh))
    return Error(ErrorCode::invalid_argument,
                 f.depth_source + " is " + size_text(images.depth_width, images.depth_height) + ", " + which + size_text(dw, dh));
  const auto& k = f.frame.intrinsics;
  const int w = static_cast<int>(k.width), h = static_cast<int>(k.height);
  if (images.color.width != w || images.color.height != h ||
      images.color.pixels.size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3)
    return Error(ErrorCode::invalid_argument, f.color_source + " is " + size_text(images.color.width, images.color.height) +
                                                  (f.depth_intrinsics ? ", the colour intrinsics say " : ", the intrinsics and depth say ") +
                                                  size_text(w, h));
  return {};
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

using Metadata = std::vector<std::pair<std::string, std::string>>;
using ColorOf = std::function<Result<algo::RgbImage>(std::size_t)>;

// The stage a fused mesh and an imported one share: colours as the median over the frames that
// see each vertex (REC-5), normals, and the document with the frames (REC-10). A vertex no frame
// sees keeps the colour the mesh came with, if any, else options.colors.unseen.
Result<Reconstruction> colour_and_record(model::MeshData data, std::vector<ReconstructFrame> frames,
                                         const ColorOf& color_of, const ReconstructOptions& options,
                                         const ChangeMeta& meta, const ReconstructProgress& progress,
                                         ReconstructStats stats, Metadata metadata) {
  const auto report = [&](const char* stage, std::size_t done) {
    if (progress) progress(stage, done, frames.size());
  };
  const auto start = Clock::now();
  const auto nv = data.positions.size();
  const Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>> positions(
      data.positions.empty() ? nullptr : data.positions[0].data(), static_cast<Eigen::Index>(nv), 3);
  const Eigen::Map<const Eigen::Matrix<std::uint32_t, Eigen::Dynamic, 3, Eigen::RowMajor>> faces(
      data.faces.empty() ? nullptr : data.faces[0].data(), static_cast<Eigen::Index>(data.faces.size()), 3);
  for (const auto& f : data.faces)
    for (const auto v : f)
      if (v >= nv) return Error(ErrorCode::invalid_argument, "a face refers to vertex " + std::to_string(v) + " of " + std::to_string(nv));
  if (options.refine_poses) {
    // REC-30: the colour cameras' poses, refined before the colours are taken from them.
    const auto refine_start = Clock::now();
    std::vector<algo::GreyImage> grey;
    std::vector<algo::Camera> cameras;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      report("refining", i);
      auto image = color_of(i);
      if (!image) return image.error();
      grey.push_back(algo::grey_of(image->pixels.data(), image->width, image->height));
      cameras.push_back(camera_of(frames[i].frame.intrinsics, frames[i].frame.camera_to_world));
    }
    // A mesh that came with colours anchors the photometric frame (REC-30).
    std::vector<float> anchor;
    if (data.colors.size() == nv)
      for (const auto& c : data.colors) anchor.push_back(algo::grey_level(c.data()));
    const auto refined = algo::optimize_color_map(positions, faces, grey, cameras, options.refine, anchor);
    for (std::size_t i = 0; i < frames.size() && !refined.rejected; ++i) {
      Eigen::Matrix4d pose = refined.world_to_camera[i].inverse();
      // Re-orthonormalise: the stored pose must stay a rigid transform to the last bit.
      const Eigen::JacobiSVD<Eigen::Matrix3d> svd(pose.topLeftCorner<3, 3>(), Eigen::ComputeFullU | Eigen::ComputeFullV);
      pose.topLeftCorner<3, 3>() = svd.matrixU() * svd.matrixV().transpose();
      pose.row(3) = Eigen::RowVector4d(0, 0, 0, 1);
      frames[i].frame.camera_to_world = pose;
    }
    stats.refine_initial_cost = refined.initial_cost;
    stats.refine_final_cost = refined.final_cost;
    stats.refine_kept_frames = refined.kept_frames;
    stats.refine_observations = refined.observations;
    stats.refine_rejected = refined.rejected;
    stats.refine_seconds = seconds_since(refine_start);
  }
  std::vector<std::array<std::uint8_t, 3>> vertex_colors;
  std::vector<bool> seen;
  {
    algo::MedianVertexColors colors(positions, faces, options.colors);
    for (std::size_t i = 0; i < frames.size(); ++i) {
      report("colouring", i);
      auto image = color_of(i);
      if (!image) return image.error();
      colors.add_frame(*image, camera_of(frames[i].frame.intrinsics, frames[i].frame.camera_to_world));
    }
    report("colouring", frames.size());
    vertex_colors = colors.finish();
    seen = colors.seen_vertices();
  }
  stats.unseen_vertices = static_cast<std::size_t>(std::count(seen.begin(), seen.end(), false));
  const bool had_colors = data.colors.size() == nv;
  data.colors.resize(nv);
  for (std::size_t v = 0; v < nv; ++v)
    if (seen[v] || !had_colors) data.colors[v] = vertex_colors[v];
  if (data.normals.size() != nv) {
    const auto normals = algo::vertex_normals(positions, faces, options.normals);
    data.normals.resize(nv);
    for (std::size_t v = 0; v < nv; ++v) data.normals[v] = normals.normals.row(static_cast<Eigen::Index>(v)).transpose();
  }
  stats.color_seconds = seconds_since(start);
  stats.vertices = nv;
  stats.faces = data.faces.size();
  auto mesh = model::Mesh::create(std::move(data));
  if (!mesh) return mesh.error();

  History history{model::Document(*mesh)};
  auto done = history.edit(meta, [&](ChangeBuilder& b) -> Status {
    for (const auto& [key, value] : metadata) SM_TRY(b.set_metadata(key, value));
    if (const auto& first = frames.front(); first.depth_intrinsics) {
      // The frames hold the colour camera; the depth camera is the sensor's, the same for all.
      const auto& d = *first.depth_intrinsics;
      SM_TRY(b.set_metadata("depth_intrinsics", number(d.fx) + " " + number(d.fy) + " " + number(d.cx) + " " +
                                                    number(d.cy) + " " + std::to_string(d.width) + " " +
                                                    std::to_string(d.height)));
      std::string m;
      for (int i = 0; i < 16; ++i) m += (i ? " " : "") + number(first.color_to_depth(i / 4, i % 4));
      SM_TRY(b.set_metadata("color_to_depth", m));
    }
    for (const auto& f : frames) {
      auto id = b.add_frame(f.frame);
      if (!id) return id.error().within(f.depth_source);
    }
    return {};
  });
  if (!done) return done.error();
  return Reconstruction{std::move(history), stats};
}

}  // namespace

std::string ReconstructOptions::validate() const {
  if (auto e = tsdf.validate(); !e.empty()) return e;
  if (!(depth_scale > 0) || !std::isfinite(depth_scale)) return "depth scale must be a positive number of units per metre";
  if (auto e = normals.validate(); !e.empty()) return e;
  if (auto e = colors.validate(); !e.empty()) return e;
  return refine.validate();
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
    const auto camera = camera_of(depth_intrinsics(frames[i]), depth_to_world(frames[i]));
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

  model::MeshData data;
  const auto nv = static_cast<std::size_t>(mc.positions.rows()), nf = static_cast<std::size_t>(mc.faces.rows());
  data.positions.resize(nv);
  for (std::size_t v = 0; v < nv; ++v) data.positions[v] = mc.positions.row(static_cast<Eigen::Index>(v)).transpose();
  data.faces.resize(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    const auto r = static_cast<Eigen::Index>(f);
    data.faces[f] = {mc.faces(r, 0), mc.faces(r, 1), mc.faces(r, 2)};
  }
  const auto color_of = [&](std::size_t i) -> Result<algo::RgbImage> {
    auto images = load(i);
    if (!images) return images.error();
    SM_TRY(check_images(frames[i], *images));  // the files may have changed since the first pass
    return std::move(images->color);
  };
  Metadata metadata = {{"source", "scenemark reconstruct"},
                       {"voxel_size", number(options.tsdf.voxel_size)},
                       {"truncation", number(options.tsdf.truncation)},
                       {"depth_range", number(options.tsdf.min_depth) + " " + number(options.tsdf.max_depth)},
                       {"depth_scale", number(options.depth_scale)}};
  return colour_and_record(std::move(data), frames, color_of, options, meta, progress, stats, std::move(metadata));
}

Result<Reconstruction> colorize_mesh(model::MeshData mesh, const std::vector<ReconstructFrame>& frames,
                                     const ColorLoader& load, const ReconstructOptions& options, const ChangeMeta& meta,
                                     const ReconstructProgress& progress) {
  if (auto e = options.validate(); !e.empty()) return Error(ErrorCode::invalid_argument, e);
  if (frames.empty()) return Error(ErrorCode::invalid_argument, "no frames to colour the mesh from");
  for (const auto& f : frames) SM_TRY(check_frame(f));
  if (mesh.faces.empty()) return Error(ErrorCode::invalid_argument, "the mesh has no faces to see in the frames");
  const auto color_of = [&](std::size_t i) -> Result<algo::RgbImage> {
    auto image = load(i);
    if (!image) return image.error();
    const auto& k = frames[i].frame.intrinsics;
    if (image->width != static_cast<int>(k.width) || image->height != static_cast<int>(k.height) ||
        image->pixels.size() != static_cast<std::size_t>(image->width) * static_cast<std::size_t>(image->height) * 3)
      return Error(ErrorCode::invalid_argument, frames[i].color_source + " is " + size_text(image->width, image->height) +
                                                    ", the intrinsics say " + size_text(static_cast<int>(k.width), static_cast<int>(k.height)));
    return std::move(*image);
  };
  ReconstructStats stats;
  stats.frames = frames.size();
  return colour_and_record(std::move(mesh), frames, color_of, options, meta, progress, stats,
                           {{"source", "scenemark reconstruct --mesh"}});
}


}  // namespace sm::ops
