#include "samples/internal/planar_overlap.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace pccbf::samples::internal {
namespace {

// The rectangle's axes as columns of a rotation.
Eigen::Matrix2d Axes(const PlanarShape& rect) {
  return Eigen::Rotation2Dd(rect.yaw_rad).toRotationMatrix();
}

bool DiscRectOverlap(const PlanarShape& disc, const PlanarShape& rect) {
  // The disc centre in the rectangle's frame, and the rectangle's point closest to it.
  const Eigen::Vector2d p = Axes(rect).transpose() * (disc.centre_m - rect.centre_m);
  const Eigen::Vector2d closest = p.cwiseMax(-rect.half_size_m).cwiseMin(rect.half_size_m);
  return (p - closest).norm() < disc.radius_m;
}

// Separating-axis test: the rectangles overlap unless one of their four axes separates them.
bool RectRectOverlap(const PlanarShape& a, const PlanarShape& b) {
  const Eigen::Matrix2d axes_a = Axes(a);
  const Eigen::Matrix2d axes_b = Axes(b);
  const Eigen::Vector2d d = b.centre_m - a.centre_m;
  for (const Eigen::Matrix2d* axes : {&axes_a, &axes_b}) {
    for (int i = 0; i < 2; ++i) {
      const Eigen::Vector2d axis = axes->col(i);
      const double reach_a = a.half_size_m.x() * std::abs(axis.dot(axes_a.col(0))) +
                             a.half_size_m.y() * std::abs(axis.dot(axes_a.col(1)));
      const double reach_b = b.half_size_m.x() * std::abs(axis.dot(axes_b.col(0))) +
                             b.half_size_m.y() * std::abs(axis.dot(axes_b.col(1)));
      if (std::abs(axis.dot(d)) >= reach_a + reach_b) return false;
    }
  }
  return true;
}

}  // namespace

bool ShapesOverlap(const PlanarShape& a, const PlanarShape& b) {
  if (a.is_disc && b.is_disc) return (a.centre_m - b.centre_m).norm() < a.radius_m + b.radius_m;
  if (a.is_disc) return DiscRectOverlap(a, b);
  if (b.is_disc) return DiscRectOverlap(b, a);
  return RectRectOverlap(a, b);
}

}  // namespace pccbf::samples::internal
