#include "algorithms/principal_frame.hpp"

#include <Eigen/Eigenvalues>

namespace sm::algo {

Eigen::Isometry3d principal_frame(std::span<const Eigen::Vector3f> points) {
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  if (points.size() < 2) return frame;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p.cast<double>();
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto& p : points) {
    const Eigen::Vector3d d = p.cast<double>() - mean;
    covariance += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  // Eigen sorts eigenvalues ascending: the principal axes are the columns 2, 1, 0.
  Eigen::Matrix3d axes;
  axes.col(0) = solver.eigenvectors().col(2);
  axes.col(1) = solver.eigenvectors().col(1);
  for (int a = 0; a < 2; ++a) {
    double third_moment = 0;
    for (const auto& p : points) third_moment += std::pow((p.cast<double>() - mean).dot(axes.col(a)), 3);
    if (third_moment < 0) axes.col(a) = -axes.col(a);
  }
  axes.col(2) = axes.col(0).cross(axes.col(1));
  frame.linear() = axes.transpose();
  frame.translation() = -(axes.transpose() * mean);
  return frame;
}

}  // namespace sm::algo
