#include "analysis/truth_clearance.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace pccbf::analysis {
namespace {

// A rectangle in the ground plane: centre, heading of its x edge and half edge lengths.
struct Rectangle {
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
  Eigen::Vector2d half_m = Eigen::Vector2d::Zero();
};

Eigen::Matrix2d Rotation(double yaw_rad) { return Eigen::Rotation2Dd(yaw_rad).toRotationMatrix(); }

double DistanceToRectangle(const Eigen::Vector2d& p_m, const Rectangle& r) {
  const Eigen::Vector2d q = Rotation(r.yaw_rad).transpose() * (p_m - r.centre_m);
  return (q.cwiseAbs() - r.half_m).cwiseMax(0.0).norm();
}

std::array<Eigen::Vector2d, 4> Corners(const Rectangle& r) {
  const Eigen::Matrix2d R = Rotation(r.yaw_rad);
  std::array<Eigen::Vector2d, 4> corners;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d sign((i & 1) ? 1.0 : -1.0, (i & 2) ? 1.0 : -1.0);
    corners[i] = r.centre_m + R * r.half_m.cwiseProduct(sign);
  }
  return corners;
}

// Separating axis test over the four edge normals.
bool Overlap(const Rectangle& a, const Rectangle& b) {
  const std::array<Eigen::Vector2d, 4> ca = Corners(a);
  const std::array<Eigen::Vector2d, 4> cb = Corners(b);
  for (const Rectangle* r : {&a, &b}) {
    const Eigen::Matrix2d R = Rotation(r->yaw_rad);
    for (int axis = 0; axis < 2; ++axis) {
      const Eigen::Vector2d n = R.col(axis);
      double a_min = n.dot(ca[0]), a_max = a_min, b_min = n.dot(cb[0]), b_max = b_min;
      for (int i = 1; i < 4; ++i) {
        a_min = std::min(a_min, n.dot(ca[i]));
        a_max = std::max(a_max, n.dot(ca[i]));
        b_min = std::min(b_min, n.dot(cb[i]));
        b_max = std::max(b_max, n.dot(cb[i]));
      }
      if (a_max < b_min || b_max < a_min) return false;
    }
  }
  return true;
}

// Two convex polygons apart are nearest at a corner of one against the other.
double RectangleDistance(const Rectangle& a, const Rectangle& b) {
  if (Overlap(a, b)) return 0.0;
  double d = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& c : Corners(a)) d = std::min(d, DistanceToRectangle(c, b));
  for (const Eigen::Vector2d& c : Corners(b)) d = std::min(d, DistanceToRectangle(c, a));
  return d;
}

Rectangle SolidRectangle(const replay::GroundTruthSolidShape& solid) {
  const Eigen::Vector3d x_axis = solid.X_WS.linear().col(0);
  return {solid.X_WS.translation().head<2>(), std::atan2(x_axis.y(), x_axis.x()), 0.5 * solid.size_m.head<2>()};
}

// The simulator's contact rule: a solid entirely above the robot or below the floor is passed.
bool InFootprintHeight(const replay::GroundTruthSolidShape& solid, const pipeline::RobotConfig& robot) {
  const double z = solid.X_WS.translation().z();
  const double half = 0.5 * solid.size_m.z();
  return z - half < robot.height_m && z + half > 0.0;
}

}  // namespace

double FootprintDistance(const pipeline::RobotConfig& robot, const Eigen::Vector2d& position_m, double yaw_rad,
                         const replay::GroundTruthSolidShape& solid) {
  const Rectangle footprint{position_m, yaw_rad, 0.5 * Eigen::Vector2d(robot.length_m, robot.width_m)};
  if (solid.kind == replay::SolidKind::kCylinder) {
    const double radius_m = 0.5 * solid.size_m.x();
    return std::max(0.0, DistanceToRectangle(solid.X_WS.translation().head<2>(), footprint) - radius_m);
  }
  return RectangleDistance(footprint, SolidRectangle(solid));
}

TruthClearance MeasureTruthClearance(const replay::GroundTruth& truth, const pipeline::RobotConfig& robot,
                                     const Eigen::Isometry3d& X_WB, TimeNs t_ns) {
  const Eigen::Vector2d position_m = X_WB.translation().head<2>();
  const Eigen::Vector3d x_axis = X_WB.linear().col(0);
  const double yaw_rad = std::atan2(x_axis.y(), x_axis.x());
  TruthClearance clearance;
  for (const replay::GroundTruthSolidShape& solid : truth.static_solids()) {
    if (!InFootprintHeight(solid, robot)) continue;
    const double d = FootprintDistance(robot, position_m, yaw_rad, solid);
    if (d < clearance.static_m) {
      clearance.static_m = d;
      clearance.static_name = solid.name;
    }
  }
  for (const replay::PedestrianTruthSample& pedestrian : truth.PedestriansAt(t_ns)) {
    replay::GroundTruthSolidShape body;
    body.kind = replay::SolidKind::kBox;
    body.X_WS =
        Eigen::Translation3d(pedestrian.position_m) * Eigen::AngleAxisd(pedestrian.yaw_rad, Eigen::Vector3d::UnitZ());
    body.size_m = truth.BodySizeOf(pedestrian.name);
    const double d = FootprintDistance(robot, position_m, yaw_rad, body);
    if (d < clearance.pedestrian_m) {
      clearance.pedestrian_m = d;
      clearance.pedestrian_name = pedestrian.name;
      clearance.pedestrian_position_m = pedestrian.position_m.head<2>();
    }
  }
  return clearance;
}

}  // namespace pccbf::analysis
