#include "algorithms/rigid_alignment.hpp"

#include <Eigen/Eigenvalues>

#include <random>
#include <vector>

namespace sm::algo {

std::optional<Eigen::Isometry3d> horn_alignment(std::span<const Eigen::Vector3d> source,
                                                std::span<const Eigen::Vector3d> target) {
  const std::size_t n = source.size();
  if (n < 3 || target.size() != n) return std::nullopt;
  Eigen::Vector3d source_mean = Eigen::Vector3d::Zero(), target_mean = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    source_mean += source[i];
    target_mean += target[i];
  }
  source_mean /= static_cast<double>(n);
  target_mean /= static_cast<double>(n);
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();  // cross-covariance Σ s'·t'ᵀ
  double spread = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d s = source[i] - source_mean;
    m += s * (target[i] - target_mean).transpose();
    spread += s.squaredNorm();
  }
  // Horn's symmetric 4 × 4 matrix; the eigenvector of its largest eigenvalue is the rotation.
  const double sxx = m(0, 0), sxy = m(0, 1), sxz = m(0, 2), syx = m(1, 0), syy = m(1, 1), syz = m(1, 2),
               szx = m(2, 0), szy = m(2, 1), szz = m(2, 2);
  Eigen::Matrix4d nm;
  nm << sxx + syy + szz, syz - szy, szx - sxz, sxy - syx,  //
      syz - szy, sxx - syy - szz, sxy + syx, szx + sxz,    //
      szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy,   //
      sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> solver(nm);
  if (solver.info() != Eigen::Success) return std::nullopt;
  // A rank-deficient configuration (collinear points) leaves the top eigenvalue repeated: the
  // rotation about that line is then undetermined.
  const auto& values = solver.eigenvalues();
  if (!(spread > 0) || values(3) - values(2) <= 1e-9 * spread) return std::nullopt;
  const Eigen::Vector4d q = solver.eigenvectors().col(3);
  const Eigen::Quaterniond rotation(q(0), q(1), q(2), q(3));
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rotation.normalized().toRotationMatrix();
  t.translation() = target_mean - t.linear() * source_mean;
  return t;
}

RansacAlignment ransac_alignment(std::span<const Eigen::Vector3d> source, std::span<const Eigen::Vector3d> target,
                                 const RansacOptions& options) {
  RansacAlignment best;
  const std::size_t n = std::min(source.size(), target.size());
  if (n < 3) return best;
  std::mt19937_64 random(options.seed);
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  const double inlier2 = options.inlier_distance * options.inlier_distance;
  auto inliers_of = [&](const Eigen::Isometry3d& t, std::vector<std::size_t>* out) {
    std::size_t count = 0;
    for (std::size_t i = 0; i < n; ++i)
      if ((target[i] - t * source[i]).squaredNorm() <= inlier2) {
        ++count;
        if (out) out->push_back(i);
      }
    return count;
  };
  for (int it = 0; it < options.iterations; ++it) {
    const std::size_t a = pick(random), b = pick(random), c = pick(random);
    if (a == b || b == c || a == c) continue;
    const Eigen::Vector3d s[3] = {source[a], source[b], source[c]}, d[3] = {target[a], target[b], target[c]};
    const auto t = horn_alignment(s, d);
    if (!t) continue;
    const std::size_t count = inliers_of(*t, nullptr);
    if (count > best.inliers) {
      best.inliers = count;
      best.transform = *t;
      best.found = true;
    }
  }
  if (!best.found) return best;
  std::vector<std::size_t> chosen;
  inliers_of(best.transform, &chosen);
  std::vector<Eigen::Vector3d> s, d;
  for (const std::size_t i : chosen) {
    s.push_back(source[i]);
    d.push_back(target[i]);
  }
  if (const auto refit = horn_alignment(s, d)) {
    const std::size_t count = inliers_of(*refit, nullptr);
    if (count >= best.inliers) {
      best.transform = *refit;
      best.inliers = count;
    }
  }
  return best;
}

}  // namespace sm::algo
