#include "ops/generate.hpp"

#include <map>
#include <random>

#include "algorithms/camera_path.hpp"
#include "algorithms/rasterize.hpp"
#include "algorithms/shade.hpp"
#include "ops/scannet_categories.hpp"

namespace sm::ops {

namespace {

ChangeMeta generator_meta(const GenerateRequest& r, std::string title) {
  return {"scenemark generate", 0, std::move(title) + " (seed " + std::to_string(r.scene.seed) + ")", ""};
}

algo::Camera camera_of(const model::Intrinsics& k, const Eigen::Matrix4d& camera_to_world) {
  return {k.fx, k.fy, k.cx, k.cy, static_cast<int>(k.width), static_cast<int>(k.height), camera_to_world.inverse()};
}

}  // namespace

std::string frame_file_name(std::size_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06zu.png", index);
  return buf;
}

std::string FrameOptions::validate() const {
  if (count > 100000) return "at most 100,000 frames";
  if (width < 16 || height < 16 || width > 8192 || height > 8192) return "frame size must be 16 … 8192 pixels a side";
  if (!(depth_noise >= 0 && depth_noise <= 20)) return "depth noise must be 0 … 20";
  if (!(pose_drift >= 0 && pose_drift <= 5)) return "pose drift must be 0 … 5 degrees per frame";
  if (!(misregistration >= 0 && misregistration <= 50)) return "misregistration must be 0 … 50 pixels";
  return {};
}

Result<GeneratedScene> generate(const GenerateRequest& request) {
  if (auto problem = request.scene.validate(); !problem.empty()) return Error(ErrorCode::invalid_argument, problem);
  if (auto problem = request.frames.validate(); !problem.empty()) return Error(ErrorCode::invalid_argument, problem);
  GeneratedScene out;
  out.scene = algo::generate_scene(request.scene);
  const auto& s = out.scene;
  model::MeshData data;
  const auto nv = static_cast<std::size_t>(s.positions.rows());
  data.positions.resize(nv);
  data.colors.resize(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    const auto i = static_cast<Eigen::Index>(v);
    data.positions[v] = s.positions.row(i).transpose();
    data.colors[v] = {s.colors(i, 0), s.colors(i, 1), s.colors(i, 2)};
  }
  data.faces.resize(static_cast<std::size_t>(s.faces.rows()));
  for (std::size_t f = 0; f < data.faces.size(); ++f) {
    const auto i = static_cast<Eigen::Index>(f);
    data.faces[f] = {s.faces(i, 0), s.faces(i, 1), s.faces(i, 2)};
  }
  auto mesh = model::Mesh::create(std::move(data));
  if (!mesh) return mesh.error().within("generated mesh");
  out.mesh = *mesh;

  const auto& f = request.frames;
  const double scale = f.width / 640.0;
  out.intrinsics = {525.0 * scale, 525.0 * scale, 0.5 * f.width - 0.5, 0.5 * f.height - 0.5,
                    static_cast<std::uint32_t>(f.width), static_cast<std::uint32_t>(f.height)};
  if (f.count > 0) {
    algo::CameraPathOptions path;
    path.room_min = s.room_bounds.min();
    path.room_max = s.room_bounds.max();
    path.frames = f.count;
    path.seed = request.scene.seed;
    path.wall_margin = std::min(0.8, 0.2 * std::min(path.room_max.x() - path.room_min.x(), path.room_max.y() - path.room_min.y()));
    if (auto problem = path.validate(); !problem.empty()) return Error(ErrorCode::invalid_argument, problem);
    out.true_poses = algo::camera_path(path);
    out.recorded_poses = f.pose_drift > 0 ? algo::drifted(out.true_poses, f.pose_drift, 0.001 * f.pose_drift / 0.05,
                                                           request.scene.seed + 17)
                                          : out.true_poses;
  }
  return out;
}

History scene_document(const GeneratedScene& scene, const GenerateRequest& request) {
  // Change ids from the seed too: the same seed must give byte-identical documents.
  History h{model::Document(scene.mesh), UuidGenerator(request.scene.seed * 0x9E3779B97F4A7C15ull + 1)};
  auto done = h.edit(generator_meta(request, "Generate scene"), [&](ChangeBuilder& b) -> Status {
    SM_TRY(b.set_metadata("source", "scenemark generate"));
    SM_TRY(b.set_metadata("seed", std::to_string(request.scene.seed)));
    for (std::size_t i = 0; i < scene.recorded_poses.size(); ++i) {
      model::Frame frame;
      frame.intrinsics = scene.intrinsics;
      frame.camera_to_world = scene.recorded_poses[i];
      frame.color_image = "color/" + frame_file_name(i);
      frame.depth_image = "depth/" + frame_file_name(i);
      frame.timestamp = static_cast<double>(i) / 30.0;
      auto id = b.add_frame(frame);
      if (!id) return id.error();
    }
    return {};
  });
  SM_ASSERT(done.has_value(), done.has_value() ? "" : done.error().what());
  return h;
}

History ground_truth_document(const GeneratedScene& scene, const GenerateRequest& request) {
  History h = scene_document(scene, request);
  const auto& s = scene.scene;
  model::HugeVector<model::SupervertexIndex> sv(static_cast<std::size_t>(s.instance_of_vertex.size()));
  for (std::size_t v = 0; v < sv.size(); ++v) sv[v] = static_cast<model::SupervertexIndex>(s.instance_of_vertex(static_cast<Eigen::Index>(v)));
  auto segmentation = model::Segmentation::create(std::move(sv));
  SM_ASSERT(segmentation.has_value(), segmentation.has_value() ? "" : segmentation.error().what());
  auto done = h.edit(generator_meta(request, "Ground truth"), [&](ChangeBuilder& b) -> Status {
    std::map<std::string, LabelId> labels;
    for (const auto& instance : s.instances) {
      if (labels.contains(instance.category)) continue;
      const auto c = scannet_category(instance.category);
      const auto nyu40 = c ? std::optional<int>(c->nyu40_id) : std::nullopt;
      const auto color = nyu40_color(nyu40.value_or(40));
      auto id = b.create_label(instance.category, {color[0], color[1], color[2]}, nyu40,
                               c ? std::optional<int>(c->scannet_id) : std::nullopt);
      if (!id) return id.error();
      labels[instance.category] = *id;
    }
    std::vector<std::uint32_t> region_of(s.instances.size());
    std::vector<model::RegionAnnotation> regions;
    for (std::size_t i = 0; i < s.instances.size(); ++i) {
      region_of[i] = static_cast<std::uint32_t>(i);
      regions.push_back({labels.at(s.instances[i].category), s.instances[i].model});
    }
    return b.replace_segmentation(*segmentation, region_of, regions);
  });
  SM_ASSERT(done.has_value(), done.has_value() ? "" : done.error().what());
  return h;
}

std::vector<algo::ClutterSurface> clutter_surfaces(const algo::SceneResult& scene) {
  std::vector<algo::ClutterSurface> surfaces;
  for (const auto& instance : scene.instances)
    surfaces.push_back(instance.category == "floor"                                               ? algo::ClutterSurface::floor
                       : instance.category == "wall"                                              ? algo::ClutterSurface::wall
                       : instance.category == "bookshelf" || instance.category.starts_with("book") ? algo::ClutterSurface::books
                                                                                                  : algo::ClutterSurface::plain);
  return surfaces;
}

Status render_frames(const GeneratedScene& scene, const FrameOptions& options,
                     const std::function<Status(const GeneratedFrame&)>& sink) {
  const auto positions = scene.mesh->position_matrix();
  const auto faces = scene.mesh->face_matrix();
  std::vector<std::array<std::uint8_t, 3>> colors(scene.mesh->colors().begin(), scene.mesh->colors().end());
  const auto& k = scene.intrinsics;
  const std::size_t pixels = std::size_t{k.width} * k.height;
  const auto chunks = algo::chunk_faces(positions, faces);  // once for all the frames
  const auto surfaces = clutter_surfaces(scene.scene);
  for (std::size_t i = 0; i < scene.true_poses.size(); ++i) {
    GeneratedFrame frame;
    frame.index = i;
    frame.true_pose = scene.true_poses[i];
    frame.recorded_pose = scene.recorded_poses[i];
    algo::RasterOptions raster_options;
    raster_options.camera = camera_of(k, frame.true_pose);
    raster_options.far = 20;
    const auto raster = algo::rasterize(positions, faces, raster_options, &chunks);

    // Depth with axial noise, in millimetres.
    std::mt19937_64 rng(scene.scene.instances.size() * 7919 + i);
    std::normal_distribution<double> gauss(0.0, 1.0);
    frame.depth_mm.assign(pixels, 0);
    for (std::size_t p = 0; p < pixels; ++p) {
      if (raster.face[p] < 0) continue;
      const double z = raster.depth[p];
      const double sigma = 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4);
      const double noisy = z + (options.depth_noise > 0 ? options.depth_noise * sigma * gauss(rng) : 0.0);
      frame.depth_mm[p] = static_cast<std::uint16_t>(std::clamp(std::lround(noisy * 1000.0), 0l, 65535l));
    }
    // Colour, from a camera shifted by the misregistration (the colour sensor's own view).
    algo::ShadeOptions shading;
    shading.lighting = 0.0;  // the vertex colours carry their shading already
    shading.background = {0, 0, 0};
    algo::RasterOptions color_options = raster_options;
    color_options.camera.cx += options.misregistration;
    color_options.camera.cy += options.misregistration;
    algo::RasterResult shifted;
    if (options.misregistration > 0) shifted = algo::rasterize(positions, faces, color_options, &chunks);
    const algo::RasterResult& color_raster = options.misregistration > 0 ? shifted : raster;
    frame.color = algo::shade(color_raster, positions, faces, colors, color_options.camera, shading);
    // Ground-truth instances label the colour image, as an annotator labels what it shows
    // (GEN-F3): the instance of the vertex nearest each pixel's surface point, seen by the
    // colour camera.
    const auto vertex = algo::vertex_at_pixels(color_raster, positions, faces, color_options.camera);
    frame.instance.assign(pixels, 0);
    for (std::size_t p = 0; p < pixels; ++p)
      if (vertex[p] >= 0) frame.instance[p] = static_cast<std::uint16_t>(scene.scene.instance_of_vertex(vertex[p]) + 1);
    if (options.clutter) {
      std::vector<std::int32_t> seen(pixels);
      for (std::size_t p = 0; p < pixels; ++p) seen[p] = static_cast<std::int32_t>(frame.instance[p]) - 1;
      algo::PhotoClutterOptions clutter = options.clutter_options;
      clutter.seed ^= scene.scene.instances.size() * 0x2545f4914f6cdd1dull;
      algo::add_photo_clutter(frame.color, seen, color_raster.depth, surfaces, color_options.camera, scene.scene.room_bounds, i, clutter);
    }
    SM_TRY(sink(frame));
  }
  return {};
}

}  // namespace sm::ops
