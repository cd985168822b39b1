#pragma once

// Overlap tests between discs and rotated rectangles in the floor plane, for the scene's
// footprint collision check.

#include <Eigen/Core>

namespace pccbf::samples::internal {

// A disc (radius_m) or a rectangle (half_size_m, turned by yaw_rad) centred at centre_m.
struct PlanarShape {
  bool is_disc = true;
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
  double radius_m = 0.0;
  Eigen::Vector2d half_size_m = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
};

// True if the closed shapes share a point of positive area (touching edges do not count).
bool ShapesOverlap(const PlanarShape& a, const PlanarShape& b);

}  // namespace pccbf::samples::internal
