#pragma once

/// @file
/// Ellipses in the ground plane, the obstacle model of the DCBF-NMPC baseline (dcbf_nmpc.hpp;
/// Zeng, Zhang, Sreenath, ACC 2021, which constrains the distance to ellipses and polytopes).
///
/// An ellipse has a centre c, semi-axes a >= b > 0 and the heading phi of its a axis in W. Its
/// metric M = R(phi) diag(1/a^2, 1/b^2) R(phi)^T makes (p - c)^T M (p - c) = 1 on the curve,
/// < 1 inside. Inflated by r, the semi-axes become a + r and b + r (which contains every point
/// within r of the ellipse), so a robot centre outside the inflated ellipse keeps at least r.
///
/// Usage:
///   Ellipse e = FitEllipse(cluster_points_m, 0.05);
///   CbfRow row; row.point_m = e.centre_m; row.metric = EllipseMetric(e, delta_s_m); row.delta_m = 1;

#include <Eigen/Core>
#include <vector>

namespace pccbf::pipeline {

/// One ellipse in W's ground plane.
struct Ellipse {
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d semi_axes_m = Eigen::Vector2d::Ones();  ///< (a, b), a >= b > 0, m.
  double yaw_rad = 0.0;                                   ///< Heading of the a axis in W, rad.
};

/// The ellipse around a cluster: centred on its mean, axes along the eigenvectors of its 2x2
/// covariance, semi-axes proportional to the square roots of the eigenvalues (each at least
/// `pad_m`, > 0) and scaled so that every point lies inside, then `pad_m` added to both for the
/// extent of the points themselves (voxel centres: half a voxel). One point gives a circle of
/// radius pad_m. `points_m` must not be empty (demanded).
Ellipse FitEllipse(const std::vector<Eigen::Vector2d>& points_m, double pad_m);

/// The ellipse through the corners of an axis-aligned rectangle of full sides `size_m` (x, y)
/// centred at `centre_m`, with the rectangle's aspect: semi-axes sqrt(2) times the half sides,
/// each at least `pad_m` (> 0).
Ellipse EllipseAroundRectangle(const Eigen::Vector2d& centre_m, const Eigen::Vector2d& size_m, double pad_m);

/// M of `ellipse` inflated by `inflation_m` (>= 0): (p - c)^T M (p - c) >= 1 outside.
Eigen::Matrix2d EllipseMetric(const Ellipse& ellipse, double inflation_m);

}  // namespace pccbf::pipeline
