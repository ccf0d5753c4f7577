// The reconstruction command on generated scenes with exact ground truth, and on bad input
// (spec/reconstruction.md).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include <Eigen/Geometry>

#include "algorithms/rasterize.hpp"
#include "algorithms/shade.hpp"
#include "ops/generate.hpp"
#include "ops/reconstruct.hpp"
#include "tests/support/surface_distance.hpp"

using namespace sm;

namespace {

struct Sequence {
  ops::GeneratedScene scene;
  std::vector<ops::GeneratedFrame> frames;
  std::vector<ops::ReconstructFrame> inputs;
};

const Sequence& generated_sequence() {
  static const Sequence s = [] {
    ops::GenerateRequest r;
    r.scene.seed = 1;
    r.scene.target_vertices = 100000;
    r.frames.count = 30;
    r.frames.width = 320;
    r.frames.height = 240;
    Sequence out;
    auto scene = ops::generate(r);
    REQUIRE(scene.has_value());
    out.scene = std::move(*scene);
    REQUIRE(ops::render_frames(out.scene, r.frames, [&](const ops::GeneratedFrame& f) -> Status {
              out.frames.push_back(f);
              return {};
            }).ok());
    for (const auto& f : out.frames) {
      ops::ReconstructFrame in;
      in.frame.intrinsics = out.scene.intrinsics;
      in.frame.camera_to_world = f.recorded_pose;
      in.frame.color_image = "color/" + ops::frame_file_name(f.index);
      in.frame.depth_image = "depth/" + ops::frame_file_name(f.index);
      in.color_source = in.frame.color_image;
      in.depth_source = in.frame.depth_image;
      out.inputs.push_back(in);
    }
    return out;
  }();
  return s;
}

ops::RgbdLoader memory_loader(const std::vector<ops::GeneratedFrame>& frames) {
  return [&frames](std::size_t i) -> Result<ops::RgbdImages> {
    const auto& f = frames[i];
    return ops::RgbdImages{f.color, f.color.width, f.color.height, f.depth_mm};
  };
}

ops::ReconstructOptions options_at(double voxel) {
  ops::ReconstructOptions o;
  o.tsdf.voxel_size = voxel;
  o.tsdf.truncation = 4 * voxel;
  o.tsdf.max_depth = 4.0;
  return o;
}

const ops::ChangeMeta meta{"test", 0, "Reconstruct", ""};

}  // namespace

TEST_CASE("REC-9: a generated scene reconstructs from its exact frames within one voxel, both ways, for 95 % of points") {
  const auto& s = generated_sequence();
  const double voxel = 0.02;
  auto result = ops::reconstruct(s.inputs, memory_loader(s.frames), options_at(voxel), meta);
  REQUIRE_MESSAGE(result.has_value(), (result.has_value() ? "" : result.error().what()));
  const auto& mesh = *result->history.current().mesh_ptr();
  REQUIRE(mesh.vertex_count() > 10000);

  // Reconstruction → truth: every reconstructed vertex lies on the true surface.
  const auto& truth = *s.scene.mesh;
  const testing::SurfaceDistance to_truth(truth.positions(), truth.faces(), voxel);
  std::size_t near = 0, color_close = 0;
  std::vector<double> color_error;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const auto hit = to_truth.nearest(mesh.positions()[v].cast<double>());
    if (hit.distance > voxel) continue;
    ++near;
    // Colour against the true surface colour at the nearest point, interpolated as the renderer does.
    const auto& f = truth.faces()[hit.face];
    double err = 0;
    for (int k = 0; k < 3; ++k) {
      double expected = 0;
      for (int c = 0; c < 3; ++c) expected += hit.bary[c] * truth.colors()[f[static_cast<std::size_t>(c)]][static_cast<std::size_t>(k)];
      err = std::max(err, std::abs(expected - mesh.colors()[v][static_cast<std::size_t>(k)]));
    }
    color_error.push_back(err);
    if (err <= 16) ++color_close;
  }
  const double precision = static_cast<double>(near) / mesh.vertex_count();
  MESSAGE("reconstructed vertices within one voxel of the truth: ", precision);
  CHECK(precision >= 0.95);

  // Truth → reconstruction: every true vertex some frame sees (within the depth range) lies
  // within one voxel of the reconstructed surface.
  std::set<std::int32_t> seen;
  const auto positions = truth.position_matrix();
  const auto faces = truth.face_matrix();
  for (const auto& f : s.frames) {
    algo::RasterOptions ro;
    ro.camera = {s.scene.intrinsics.fx, s.scene.intrinsics.fy, s.scene.intrinsics.cx, s.scene.intrinsics.cy,
                 static_cast<int>(s.scene.intrinsics.width), static_cast<int>(s.scene.intrinsics.height), f.true_pose.inverse()};
    const auto raster = algo::rasterize(positions, faces, ro);
    const auto vertex = algo::vertex_at_pixels(raster, positions, faces, ro.camera);
    for (std::size_t p = 0; p < vertex.size(); ++p)
      if (vertex[p] >= 0 && raster.depth[p] < 3.9) seen.insert(vertex[p]);
  }
  REQUIRE(seen.size() > 1000);
  const testing::SurfaceDistance to_mesh(mesh.positions(), mesh.faces(), voxel);
  std::size_t covered = 0;
  for (auto v : seen) covered += to_mesh.nearest(truth.positions()[static_cast<std::size_t>(v)].cast<double>()).distance <= voxel;
  const double recall = static_cast<double>(covered) / seen.size();
  MESSAGE("seen true vertices within one voxel of the reconstruction: ", recall);
  CHECK(recall >= 0.95);

  // Colours: the median of exact renderings matches the true surface colour.
  REQUIRE(!color_error.empty());
  std::sort(color_error.begin(), color_error.end());
  const double median_error = color_error[color_error.size() / 2];
  MESSAGE("colour: median max-channel error ", median_error, ", within 16 levels: ",
          static_cast<double>(color_close) / color_error.size());
  CHECK(median_error <= 8);
  CHECK(static_cast<double>(color_close) / color_error.size() >= 0.8);
  CHECK(result->stats.unseen_vertices < mesh.vertex_count() / 50);
}

TEST_CASE("REC-10: the document holds the frames: intrinsics, poses and image paths as given") {
  const auto& s = generated_sequence();
  std::vector<ops::ReconstructFrame> few(s.inputs.begin(), s.inputs.begin() + 3);
  auto result = ops::reconstruct(few, memory_loader(s.frames), options_at(0.04), meta);
  REQUIRE(result.has_value());
  const auto& frames = result->history.current().frames();
  REQUIRE(frames.size() == 3);
  std::size_t i = 0;
  for (const auto& frame : frames) {
    CHECK(frame.intrinsics == s.scene.intrinsics);
    CHECK(frame.camera_to_world == s.frames[i].recorded_pose);
    CHECK(frame.color_image == "color/" + ops::frame_file_name(i));
    CHECK(frame.depth_image == "depth/" + ops::frame_file_name(i));
    ++i;
  }
  CHECK(result->history.current().mesh_ptr()->has_normals());
  CHECK(result->history.current().mesh_ptr()->has_colors());
}

TEST_CASE("REC-6: a frame whose pose is not a finite rigid transform is an error naming its file") {
  const auto& s = generated_sequence();
  std::vector<ops::ReconstructFrame> few(s.inputs.begin(), s.inputs.begin() + 3);
  few[1].frame.camera_to_world(0, 3) = std::nan("");
  int loads = 0;
  auto result = ops::reconstruct(few, [&](std::size_t i) { ++loads; return memory_loader(s.frames)(i); }, options_at(0.04), meta);
  REQUIRE(!result.has_value());
  CHECK(std::string(result.error().what()).find(few[1].depth_source) != std::string::npos);
  CHECK(loads == 0);  // checked before any image is read
}

TEST_CASE("REC-7: an image of the wrong size is an error naming the file") {
  const auto& s = generated_sequence();
  std::vector<ops::ReconstructFrame> few(s.inputs.begin(), s.inputs.begin() + 2);
  auto wrong_depth = [&](std::size_t i) -> Result<ops::RgbdImages> {
    auto images = memory_loader(s.frames)(i);
    if (i == 1) images->depth_width /= 2;
    return images;
  };
  auto result = ops::reconstruct(few, wrong_depth, options_at(0.04), meta);
  REQUIRE(!result.has_value());
  CHECK(std::string(result.error().what()).find(few[1].depth_source) != std::string::npos);
  auto wrong_color = [&](std::size_t i) -> Result<ops::RgbdImages> {
    auto images = memory_loader(s.frames)(i);
    if (i == 0) images->color = algo::RgbImage(10, 10);
    return images;
  };
  result = ops::reconstruct(few, wrong_color, options_at(0.04), meta);
  REQUIRE(!result.has_value());
  CHECK(std::string(result.error().what()).find(few[0].color_source) != std::string::npos);
}

TEST_CASE("REC-8: depth that is zero everywhere (or all out of range) is an error, not an empty document") {
  const auto& s = generated_sequence();
  std::vector<ops::ReconstructFrame> few(s.inputs.begin(), s.inputs.begin() + 2);
  auto zero = [&](std::size_t i) -> Result<ops::RgbdImages> {
    auto images = memory_loader(s.frames)(i);
    std::fill(images->depth.begin(), images->depth.end(), 0);
    return images;
  };
  auto result = ops::reconstruct(few, zero, options_at(0.04), meta);
  REQUIRE(!result.has_value());
  CHECK(std::string(result.error().what()).find("no frame has a depth") != std::string::npos);
  auto options = options_at(0.04);
  options.depth_scale = 1.0;  // millimetres read as metres: everything beyond the range
  result = ops::reconstruct(few, memory_loader(s.frames), options, meta);
  CHECK(!result.has_value());
}

TEST_CASE("REC-6: no frames, or invalid options, are errors") {
  static const std::vector<ops::GeneratedFrame> none;
  CHECK(!ops::reconstruct({}, memory_loader(none), options_at(0.04), meta).has_value());
  const auto& s = generated_sequence();
  auto options = options_at(0.04);
  options.depth_scale = 0;
  CHECK(!ops::reconstruct(s.inputs, memory_loader(s.frames), options, meta).has_value());
}

namespace {

// Per vertex, the largest channel difference between two colourings of one mesh: its quantile q.
double color_difference(const model::Mesh& a, const model::Mesh& b, double q) {
  REQUIRE(a.vertex_count() == b.vertex_count());
  std::vector<int> d(a.vertex_count());
  for (std::size_t v = 0; v < d.size(); ++v)
    for (std::size_t k = 0; k < 3; ++k) d[v] = std::max(d[v], std::abs(int{a.colors()[v][k]} - int{b.colors()[v][k]}));
  const auto k = static_cast<std::size_t>(q * static_cast<double>(d.size() - 1));
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(k), d.end());
  return d[k];
}

// The colour image of the generated scene seen by a colour camera at `color_to_world`.
algo::RgbImage render_color(const ops::GeneratedScene& scene, const model::Intrinsics& k, const Eigen::Matrix4d& color_to_world) {
  algo::RasterOptions ro;
  ro.camera = {k.fx, k.fy, k.cx, k.cy, static_cast<int>(k.width), static_cast<int>(k.height), color_to_world.inverse()};
  const auto positions = scene.mesh->position_matrix();
  const auto faces = scene.mesh->face_matrix();
  const auto raster = algo::rasterize(positions, faces, ro);
  algo::ShadeOptions shading;
  shading.lighting = 0.0;
  shading.background = {0, 0, 0};
  return algo::shade(raster, positions, faces, scene.mesh->colors(), ro.camera, shading);
}

}  // namespace

TEST_CASE("REC-14: colour of twice the depth's size, with its own intrinsics, colours the mesh as registered colour does") {
  const auto& s = generated_sequence();
  std::vector<ops::ReconstructFrame> few(s.inputs.begin(), s.inputs.begin() + 8);
  const auto registered = ops::reconstruct(few, memory_loader(s.frames), options_at(0.03), meta);
  REQUIRE(registered.has_value());

  // Colour at 640×480 (each pixel doubled: pixel centres x' = 2x + 0.5), depth at 320×240.
  const auto& d = s.scene.intrinsics;
  const model::Intrinsics color{2 * d.fx, 2 * d.fy, 2 * d.cx + 0.5, 2 * d.cy + 0.5, 2 * d.width, 2 * d.height};
  for (auto& f : few) {
    f.depth_intrinsics = d;
    f.frame.intrinsics = color;
  }
  const auto big = [&](std::size_t i) -> Result<ops::RgbdImages> {
    const auto& f = s.frames[i];
    algo::RgbImage c(f.color.width * 2, f.color.height * 2);
    for (int y = 0; y < c.height; ++y)
      for (int x = 0; x < c.width; ++x) std::copy_n(f.color.at(x / 2, y / 2), 3, c.at(x, y));
    return ops::RgbdImages{std::move(c), f.color.width, f.color.height, f.depth_mm};
  };
  const auto sized = ops::reconstruct(few, big, options_at(0.03), meta);
  REQUIRE_MESSAGE(sized.has_value(), (sized.has_value() ? "" : sized.error().what()));
  const auto& a = *registered->history.current().mesh_ptr();
  const auto& b = *sized->history.current().mesh_ptr();
  CHECK(a.vertex_count() == b.vertex_count());  // fusion saw the same depth
  CHECK(color_difference(a, b, 0.5) <= 4);
  CHECK(color_difference(a, b, 0.9) <= 16);
  CHECK(sized->history.current().frames().front().intrinsics == color);
  CHECK(sized->history.current().metadata().count("depth_intrinsics") == 1);

  // The colour image must have the colour intrinsics' size, the depth the depth's.
  auto wrong = ops::reconstruct(few, memory_loader(s.frames), options_at(0.03), meta);
  REQUIRE(!wrong.has_value());
  CHECK(std::string(wrong.error().what()).find("the colour intrinsics say 640x480") != std::string::npos);
}

TEST_CASE("REC-15: a colour camera offset from the depth camera colours the mesh right only with its colour-to-depth transform") {
  const auto& s = generated_sequence();
  std::vector<ops::ReconstructFrame> few(s.inputs.begin(), s.inputs.begin() + 8);
  const auto registered = ops::reconstruct(few, memory_loader(s.frames), options_at(0.03), meta);
  REQUIRE(registered.has_value());
  // A Kinect-like baseline: the colour camera 5 cm to the depth camera's right, turned 2°.
  Eigen::Matrix4d color_to_depth = Eigen::Matrix4d::Identity();
  color_to_depth.topLeftCorner<3, 3>() = Eigen::AngleAxisd(2.0 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  color_to_depth(0, 3) = 0.05;
  std::vector<algo::RgbImage> colors;
  for (std::size_t i = 0; i < few.size(); ++i)
    colors.push_back(render_color(s.scene, s.scene.intrinsics, s.frames[i].true_pose * color_to_depth));
  const auto offset = [&](std::size_t i) -> Result<ops::RgbdImages> {
    const auto& f = s.frames[i];
    return ops::RgbdImages{colors[i], f.color.width, f.color.height, f.depth_mm};
  };
  auto with = few, without = few;
  for (std::size_t i = 0; i < few.size(); ++i) {
    with[i].color_to_depth = color_to_depth;
    with[i].frame.camera_to_world = s.frames[i].recorded_pose * color_to_depth;  // the colour camera
  }
  const auto right = ops::reconstruct(with, offset, options_at(0.03), meta);
  const auto wrong = ops::reconstruct(without, offset, options_at(0.03), meta);
  REQUIRE(right.has_value());
  REQUIRE(wrong.has_value());
  const auto& truth = *registered->history.current().mesh_ptr();
  // Walls are plain: the misregistration shows at colour edges, in the tail of the differences.
  const double with_error = color_difference(truth, *right->history.current().mesh_ptr(), 0.9);
  const double without_error = color_difference(truth, *wrong->history.current().mesh_ptr(), 0.9);
  MESSAGE("90th-percentile colour difference with the transform ", with_error, ", without ", without_error);
  CHECK(with_error <= 16);
  CHECK(without_error > 2 * with_error + 8);
  CHECK(right->history.current().frames().front().camera_to_world.isApprox(few[0].frame.camera_to_world * color_to_depth));

  auto bent = with;
  bent[0].color_to_depth(0, 0) = 2;  // not a rigid transform
  const auto rejected = ops::reconstruct(bent, offset, options_at(0.03), meta);
  REQUIRE(!rejected.has_value());
  CHECK(std::string(rejected.error().what()).find("colour-to-depth") != std::string::npos);
}

TEST_CASE("REC-22: a mesh made elsewhere gets median colours from the frames, without fusion") {
  const auto& s = generated_sequence();
  const auto& truth = *s.scene.mesh;
  model::MeshData grey;
  grey.positions.assign(truth.positions().begin(), truth.positions().end());
  grey.faces.assign(truth.faces().begin(), truth.faces().end());
  grey.colors.assign(truth.vertex_count(), model::Rgb8{7, 7, 7});
  std::vector<ops::ReconstructFrame> few(s.inputs.begin(), s.inputs.begin() + 10);
  const ops::ColorLoader color_only = [&](std::size_t i) -> Result<algo::RgbImage> { return s.frames[i].color; };
  auto result = ops::colorize_mesh(grey, few, color_only, options_at(0.02), meta);
  REQUIRE_MESSAGE(result.has_value(), (result.has_value() ? "" : result.error().what()));
  const auto& doc = result->history.current();
  const auto& mesh = *doc.mesh_ptr();
  REQUIRE(mesh.vertex_count() == truth.vertex_count());  // the mesh itself, untouched
  CHECK(mesh.has_normals());
  CHECK(doc.frames().size() == 10);
  CHECK(doc.metadata().at("source") == "scenemark reconstruct --mesh");
  std::vector<int> error;
  std::size_t kept = 0;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    if (mesh.colors()[v] == model::Rgb8{7, 7, 7}) {
      ++kept;  // no frame saw it: the mesh's own colour stays
      continue;
    }
    int e = 0;
    for (std::size_t k = 0; k < 3; ++k) e = std::max(e, std::abs(int{mesh.colors()[v][k]} - int{truth.colors()[v][k]}));
    error.push_back(e);
  }
  CHECK(kept == result->stats.unseen_vertices);
  REQUIRE(error.size() > truth.vertex_count() / 4);
  std::nth_element(error.begin(), error.begin() + static_cast<std::ptrdiff_t>(error.size() / 2), error.end());
  MESSAGE("median max-channel error of the seen vertices: ", error[error.size() / 2]);
  CHECK(error[error.size() / 2] <= 8);

  // Bad input: a colour image of the wrong size, no frames.
  const ops::ColorLoader small = [&](std::size_t) -> Result<algo::RgbImage> { return algo::RgbImage(8, 8); };
  auto wrong = ops::colorize_mesh(grey, few, small, options_at(0.02), meta);
  REQUIRE(!wrong.has_value());
  CHECK(std::string(wrong.error().what()).find(few[0].color_source) != std::string::npos);
  CHECK(!ops::colorize_mesh(grey, {}, color_only, options_at(0.02), meta).has_value());
  model::MeshData broken = grey;
  broken.faces[0][1] = 1u << 30;
  CHECK(!ops::colorize_mesh(broken, few, color_only, options_at(0.02), meta).has_value());
}
