#include "algorithms/color_map_optimization.hpp"

#include <ceres/ceres.h>
#include <ceres/cubic_interpolation.h>
#include <ceres/rotation.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <tuple>

namespace sm::algo {

namespace {

using Grid = ceres::Grid2D<float, 1>;
using Interpolator = ceres::BiCubicInterpolator<Grid>;

// One image at one pyramid level, with its interpolator (which keeps pointers into `image`).
struct LevelImage {
  GreyImage image;
  Camera camera;  // intrinsics of this level; the pose is kept apart
  std::unique_ptr<Grid> grid;
  std::unique_ptr<Interpolator> interpolator;

  void bind() {
    grid = std::make_unique<Grid>(image.pixels.data(), 0, image.height, 0, image.width);
    interpolator = std::make_unique<Interpolator>(*grid);
  }
  double at(double u, double v) const {
    double value = 0;
    interpolator->Evaluate(v, u, &value);
    return value;
  }
};

GreyImage half(const GreyImage& in) {
  GreyImage out;
  out.width = std::max(1, in.width / 2);
  out.height = std::max(1, in.height / 2);
  out.pixels.resize(static_cast<std::size_t>(out.width) * out.height);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      float sum = 0;
      int n = 0;
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          const int sx = std::min(2 * x + dx, in.width - 1), sy = std::min(2 * y + dy, in.height - 1);
          sum += in.pixels[static_cast<std::size_t>(sy) * in.width + sx];
          ++n;
        }
      out.pixels[static_cast<std::size_t>(y) * out.width + x] = sum / static_cast<float>(n);
    }
  return out;
}

// Pixel centres: x at level 0 ↔ (x + 0.5) · s − 0.5 at scale s.
Camera scaled(const Camera& c, double sx, double sy, int width, int height) {
  Camera out = c;
  out.fx = c.fx * sx;
  out.fy = c.fy * sy;
  out.cx = (c.cx + 0.5) * sx - 0.5;
  out.cy = (c.cy + 0.5) * sy - 0.5;
  out.width = width;
  out.height = height;
  return out;
}

bool project(const Camera& c, const Eigen::Matrix4d& world_to_camera, const Eigen::Vector3d& p, double near,
             Eigen::Vector3d& camera_point, double& u, double& v) {
  camera_point = world_to_camera.topLeftCorner<3, 3>() * p + world_to_camera.topRightCorner<3, 1>();
  if (!(camera_point.z() > near)) return false;
  u = c.fx * camera_point.x() / camera_point.z() + c.cx;
  v = c.fy * camera_point.y() / camera_point.z() + c.cy;
  return u >= 0 && v >= 0 && u <= c.width - 1 && v <= c.height - 1;
}

// The vertices a frame sees (depth-tested against the mesh), evenly thinned to at most `limit`.
std::vector<std::uint32_t> visible_vertices(const PositionsView& positions, const FacesView& faces, const FaceChunks& chunks,
                                            const Camera& camera, const ColorMapOptions& options) {
  RasterOptions raster;
  raster.camera = camera;
  raster.near = options.near;
  raster.threads = 1;
  const RasterResult seen = rasterize(positions, faces, raster, &chunks);
  std::vector<std::uint32_t> out;
  for (Eigen::Index i = 0; i < positions.rows(); ++i) {
    Eigen::Vector3d c;
    double u = 0, v = 0;
    if (!project(camera, camera.world_to_camera, positions.row(i).transpose().cast<double>(), options.near, c, u, v)) continue;
    const std::size_t p = static_cast<std::size_t>(std::lround(v)) * camera.width + static_cast<std::size_t>(std::lround(u));
    if (seen.face[p] < 0) continue;
    if (std::abs(seen.depth[p] - c.z()) > options.depth_tolerance + 0.01 * c.z()) continue;
    out.push_back(static_cast<std::uint32_t>(i));
  }
  if (out.size() > options.max_vertices_per_frame) {
    std::vector<std::uint32_t> thin;
    const double step = static_cast<double>(out.size()) / static_cast<double>(options.max_vertices_per_frame);
    for (std::size_t k = 0; k < options.max_vertices_per_frame; ++k) thin.push_back(out[static_cast<std::size_t>(k * step)]);
    out.swap(thin);
  }
  return out;
}

struct PhotometricResidual {
  Eigen::Vector3d point;  // the vertex in the camera's coordinates before this solve
  double target;          // C(v)
  double fx, fy, cx, cy;
  int width, height;
  const Interpolator* image;

  template <typename T>
  bool operator()(const T* rotation, const T* translation, T* residual) const {
    const T p[3] = {T(point.x()), T(point.y()), T(point.z())};
    T q[3];
    ceres::AngleAxisRotatePoint(rotation, p, q);
    for (int k = 0; k < 3; ++k) q[k] += translation[k];
    if (!(q[2] > T(1e-3))) {
      residual[0] = T(0);
      return true;
    }
    const T u = T(fx) * q[0] / q[2] + T(cx), v = T(fy) * q[1] / q[2] + T(cy);
    // Outside the image the interpolator extends the border: no information, and a false pull.
    if (!(u >= T(0) && v >= T(0) && u <= T(width - 1) && v <= T(height - 1))) {
      residual[0] = T(0);
      return true;
    }
    T value;
    image->Evaluate(v, u, &value);
    residual[0] = value - T(target);
    return true;
  }
};

struct Observations {
  std::vector<std::vector<std::uint32_t>> visible;  // per frame
  std::vector<double> intensity;                    // C(v), per vertex
  std::vector<std::uint32_t> count;                 // frames observing v
  std::uint32_t min_count = 2;                      // observations that constrain a pose: of vertices seen this often
};

void take_intensities(Observations& o, const PositionsView& positions, const std::vector<LevelImage>& level,
                      const std::vector<Eigen::Matrix4d>& poses, const ColorMapOptions& options, std::span<const float> anchor);

// The vertices each frame sees under the current poses, and C(v): the mean of v's observations
// at this level.
Observations observe(const PositionsView& positions, const FacesView& faces, const FaceChunks& chunks,
                     std::span<const Camera> full, const std::vector<LevelImage>& level,
                     const std::vector<Eigen::Matrix4d>& poses, const ColorMapOptions& options, tbb::task_arena& arena,
                     std::span<const float> anchor) {
  Observations o;
  const std::size_t n = full.size();
  o.visible.resize(n);
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
      Camera c = full[i];
      c.world_to_camera = poses[i];
      o.visible[i] = visible_vertices(positions, faces, chunks, c, options);
    });
  });
  take_intensities(o, positions, level, poses, options, anchor);
  return o;
}

// C(v) and the observation counts of `o`'s visible sets under `poses`: the objective's best C for
// these poses (the mean of each vertex's observations), or the anchor.
void take_intensities(Observations& o, const PositionsView& positions, const std::vector<LevelImage>& level,
                      const std::vector<Eigen::Matrix4d>& poses, const ColorMapOptions& options, std::span<const float> anchor) {
  const std::size_t n = o.visible.size();
  const auto nv = static_cast<std::size_t>(positions.rows());
  o.intensity.assign(nv, 0.0);
  o.count.assign(nv, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (const std::uint32_t v : o.visible[i]) {
      Eigen::Vector3d c;
      double u = 0, w = 0;
      if (!project(level[i].camera, poses[i], positions.row(v).transpose().cast<double>(), options.near, c, u, w)) continue;
      o.intensity[v] += level[i].at(u, w);
      ++o.count[v];
    }
  for (std::size_t v = 0; v < nv; ++v)
    if (o.count[v]) o.intensity[v] /= o.count[v];
  if (!anchor.empty()) {  // the mesh's colours: fixed, and one observation is information enough
    for (std::size_t v = 0; v < nv; ++v) o.intensity[v] = anchor[v];
    o.min_count = 1;
  }
}

// Mean squared residual over the observations of vertices seen at least twice.
std::pair<double, std::size_t> cost(const PositionsView& positions, const Observations& o,
                                    const std::vector<LevelImage>& level, const std::vector<Eigen::Matrix4d>& poses,
                                    const ColorMapOptions& options) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < o.visible.size(); ++i)
    for (const std::uint32_t v : o.visible[i]) {
      if (o.count[v] < o.min_count) continue;
      Eigen::Vector3d c;
      double u = 0, w = 0;
      if (!project(level[i].camera, poses[i], positions.row(v).transpose().cast<double>(), options.near, c, u, w)) continue;
      const double r = level[i].at(u, w) - o.intensity[v];
      sum += r * r;
      ++n;
    }
  return {n ? sum / static_cast<double>(n) : 0.0, n};
}

Eigen::Matrix4d solve_frame(const PositionsView& positions, const Observations& o, std::size_t i, const LevelImage& image,
                            const Eigen::Matrix4d& pose, const ColorMapOptions& options) {
  double rotation[3] = {0, 0, 0}, translation[3] = {0, 0, 0};
  ceres::HuberLoss loss(options.huber);  // one for all residuals, owned here
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  const Camera& k = image.camera;
  std::size_t residuals = 0;
  for (const std::uint32_t v : o.visible[i]) {
    if (o.count[v] < o.min_count) continue;  // without an anchor, a vertex only this frame sees says nothing
    const Eigen::Vector3d p = pose.topLeftCorner<3, 3>() * positions.row(v).transpose().cast<double>() + pose.topRightCorner<3, 1>();
    auto* f = new ceres::AutoDiffCostFunction<PhotometricResidual, 1, 3, 3>(
        new PhotometricResidual{p, o.intensity[v], k.fx, k.fy, k.cx, k.cy, k.width, k.height, image.interpolator.get()});
    problem.AddResidualBlock(f, &loss, rotation, translation);
    ++residuals;
  }
  if (residuals < 6) return pose;
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options.solver_iterations;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  if (!summary.IsSolutionUsable()) return pose;
  Eigen::Matrix4d delta = Eigen::Matrix4d::Identity();
  const Eigen::Vector3d axis(rotation[0], rotation[1], rotation[2]);
  if (axis.norm() > 0) delta.topLeftCorner<3, 3>() = Eigen::AngleAxisd(axis.norm(), axis.normalized()).toRotationMatrix();
  delta.topRightCorner<3, 1>() = Eigen::Vector3d(translation[0], translation[1], translation[2]);
  return delta * pose;
}

}  // namespace

std::string ColorMapOptions::validate() const {
  if (outer_iterations < 0 || outer_iterations > 100) return "outer iterations must lie in 0..100";
  if (pyramid_levels < 1 || pyramid_levels > 6) return "pyramid levels must lie in 1..6";
  if (solver_iterations < 1 || solver_iterations > 1000) return "solver iterations must lie in 1..1000";
  if (max_vertices_per_frame < 6) return "at least 6 vertices a frame are needed";
  if (!(huber > 0) || !std::isfinite(huber)) return "the Huber scale must be positive";
  if (!(depth_tolerance >= 0) || !std::isfinite(depth_tolerance)) return "depth tolerance must be >= 0";
  if (!(near > 0) || !std::isfinite(near)) return "near must be positive";
  if (!(max_rotation_degrees > 0) || !(max_translation > 0) || !std::isfinite(max_translation))
    return "the pose bound must be positive";
  if (threads < 0) return "threads must be >= 0";
  return {};
}

GreyImage grey_of(const std::uint8_t* rgb, int width, int height) {
  GreyImage g{width, height, std::vector<float>(static_cast<std::size_t>(width) * height)};
  for (std::size_t p = 0; p < g.pixels.size(); ++p)
    g.pixels[p] = grey_level(rgb + 3 * p);
  return g;
}

ColorMapResult optimize_color_map(const PositionsView& positions, const FacesView& faces, std::span<const GreyImage> images,
                                  std::span<const Camera> cameras, const ColorMapOptions& options,
                                  std::span<const float> anchor) {
  if (auto e = options.validate(); !e.empty()) throw std::invalid_argument("ColorMapOptions: " + e);
  if (!anchor.empty() && anchor.size() != static_cast<std::size_t>(positions.rows()))
    throw std::invalid_argument("optimize_color_map: the anchor needs one grey level per vertex");
  if (images.size() != cameras.size()) throw std::invalid_argument("optimize_color_map: one image per camera");
  for (std::size_t i = 0; i < images.size(); ++i)
    if (images[i].width != cameras[i].width || images[i].height != cameras[i].height ||
        images[i].pixels.size() != static_cast<std::size_t>(images[i].width) * images[i].height)
      throw std::invalid_argument("optimize_color_map: image " + std::to_string(i) + " disagrees with its camera");
  const int threads = options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);
  const FaceChunks chunks = chunk_faces(positions, faces);
  const std::size_t n = images.size();
  ColorMapResult result;
  for (const auto& c : cameras) result.world_to_camera.push_back(c.world_to_camera);
  if (n == 0) return result;

  // The pyramid, finest first.
  std::vector<std::vector<LevelImage>> pyramid(static_cast<std::size_t>(options.pyramid_levels));
  for (std::size_t i = 0; i < n; ++i) {
    GreyImage g = images[i];
    for (int l = 0; l < options.pyramid_levels; ++l) {
      if (l > 0) g = half(g);
      LevelImage level;
      level.camera = scaled(cameras[i], static_cast<double>(g.width) / images[i].width,
                            static_cast<double>(g.height) / images[i].height, g.width, g.height);
      level.image = g;
      pyramid[static_cast<std::size_t>(l)].push_back(std::move(level));
    }
  }
  for (auto& level : pyramid)
    for (auto& image : level) image.bind();

  auto& poses = result.world_to_camera;
  // REC-32: both costs are taken over the same observations — what each frame sees under the
  // recorded poses — each with its poses' own best C(v), so they compare like with like.
  Observations reference = observe(positions, faces, chunks, cameras, pyramid[0], poses, options, arena, anchor);
  std::tie(result.initial_cost, result.observations) = cost(positions, reference, pyramid[0], poses, options);
  const std::vector<Eigen::Matrix4d> recorded = poses;
  for (int l = options.pyramid_levels - 1; l >= 0; --l) {
    const auto& level = pyramid[static_cast<std::size_t>(l)];
    for (int it = 0; it < options.outer_iterations; ++it) {
      const auto o = observe(positions, faces, chunks, cameras, level, poses, options, arena, anchor);
      std::vector<Eigen::Matrix4d> next(poses);
      arena.execute([&] {
        // Without an anchor the first frame holds the world frame still (the gauge).
        tbb::parallel_for(anchor.empty() ? std::size_t{1} : std::size_t{0}, n,
                          [&](std::size_t i) { next[i] = solve_frame(positions, o, i, level[i], poses[i], options); });
      });
      poses.swap(next);
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Matrix4d change = poses[i] * cameras[i].world_to_camera.inverse();
    const double angle = Eigen::AngleAxisd(Eigen::Matrix3d(change.topLeftCorner<3, 3>())).angle() * 180.0 / 3.14159265358979323846;
    // The camera centre's move: −Rᵀt of each pose.
    const Eigen::Vector3d before = -cameras[i].world_to_camera.topLeftCorner<3, 3>().transpose() * cameras[i].world_to_camera.topRightCorner<3, 1>();
    const Eigen::Vector3d after = -poses[i].topLeftCorner<3, 3>().transpose() * poses[i].topRightCorner<3, 1>();
    if (angle > options.max_rotation_degrees || (after - before).norm() > options.max_translation) {
      poses[i] = cameras[i].world_to_camera;
      ++result.kept_frames;
    }
  }
  take_intensities(reference, positions, pyramid[0], poses, options, anchor);
  result.final_cost = cost(positions, reference, pyramid[0], poses, options).first;
  if (result.final_cost > result.initial_cost) {  // worse than the recorded poses: not kept
    poses = recorded;
    result.rejected = true;
  }
  return result;
}

}  // namespace sm::algo
