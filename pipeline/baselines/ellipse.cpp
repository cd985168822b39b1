#include "pipeline/baselines/ellipse.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "common/error.hpp"

namespace pccbf::pipeline {

Ellipse FitEllipse(const std::vector<Eigen::Vector2d>& points_m, double pad_m) {
  PCCBF_DEMAND(!points_m.empty() && pad_m > 0.0);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : points_m) mean += p;
  mean /= static_cast<double>(points_m.size());
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& p : points_m) covariance += (p - mean) * (p - mean).transpose();
  covariance /= static_cast<double>(points_m.size());
  // Eigenvalues in increasing order: column 1 is the major axis.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(covariance);
  const Eigen::Vector2d major = eigen.eigenvectors().col(1);
  const Eigen::Vector2d minor(-major.y(), major.x());
  const double sigma_a = std::max(std::sqrt(std::max(eigen.eigenvalues()(1), 0.0)), pad_m);
  const double sigma_b = std::max(std::sqrt(std::max(eigen.eigenvalues()(0), 0.0)), pad_m);
  // The smallest scale s with every point inside the ellipse of semi-axes s sigma.
  double scale2 = 0.0;
  for (const Eigen::Vector2d& p : points_m) {
    const double u = (p - mean).dot(major) / sigma_a;
    const double v = (p - mean).dot(minor) / sigma_b;
    scale2 = std::max(scale2, u * u + v * v);
  }
  const double scale = std::sqrt(scale2);
  Ellipse e;
  e.centre_m = mean;
  e.semi_axes_m = {scale * sigma_a + pad_m, scale * sigma_b + pad_m};
  e.yaw_rad = std::atan2(major.y(), major.x());
  return e;
}

Ellipse EllipseAroundRectangle(const Eigen::Vector2d& centre_m, const Eigen::Vector2d& size_m, double pad_m) {
  PCCBF_DEMAND(pad_m > 0.0);
  const double sx = std::max(std::sqrt(0.5) * size_m.x(), pad_m);
  const double sy = std::max(std::sqrt(0.5) * size_m.y(), pad_m);
  Ellipse e;
  e.centre_m = centre_m;
  e.semi_axes_m = {std::max(sx, sy), std::min(sx, sy)};
  e.yaw_rad = sx >= sy ? 0.0 : 1.5707963267948966;
  return e;
}

Eigen::Matrix2d EllipseMetric(const Ellipse& ellipse, double inflation_m) {
  const double a = ellipse.semi_axes_m.x() + inflation_m;
  const double b = ellipse.semi_axes_m.y() + inflation_m;
  const double c = std::cos(ellipse.yaw_rad);
  const double s = std::sin(ellipse.yaw_rad);
  Eigen::Matrix2d R;
  R << c, -s, s, c;
  return R * Eigen::Vector2d(1.0 / (a * a), 1.0 / (b * b)).asDiagonal() * R.transpose();
}

}  // namespace pccbf::pipeline
