#pragma once

/// @file
/// Ground-truth clearance of the robot at a pose (issue 13): how far its footprint is from the
/// nearest static obstacle and the nearest pedestrian of a bag's `/sim/` ground truth
/// (replay/decode_ground_truth.hpp), as `pccbf sample` wrote it.
///
/// Geometry, in the ground plane of W:
/// - the footprint is the rectangle robot.length_m x robot.width_m centred on the base origin
///   B and turned by the pose's yaw, from the floor up to robot.height_m (the `jackal` robot of
///   the simulator is exactly this box; the simulator's `turtlebot4` is a disc of radius
///   0.171 m inside the profile's 0.342 x 0.339 m rectangle, so there the clearance can be up
///   to 0.07 m smaller than the simulator's, towards the rectangle's corners);
/// - a static solid (a /sim/objects part that is no pedestrian) counts when its height span
///   overlaps the footprint's, (0, robot.height_m), as the simulator's contact test rules: a
///   table top above the robot does not, its legs do. Boxes are taken as turned about z only,
///   cylinders as upright discs;
/// - a pedestrian is its /sim/objects body box (GroundTruth::BodySizeOf) at its interpolated
///   ground-truth pose at t (GroundTruth::PedestriansAt); a pedestrian whose samples do not
///   span t is not there.
/// Clearance is the planar distance between the footprint and the shape, 0 when they overlap.
///
/// The robot's pose is the bag's own (its odometry): in a `pccbf sample` bag that is the
/// simulator's true pose, so the figures are ground truth there.

#include <Eigen/Geometry>
#include <limits>
#include <string>

#include "pipeline/inputs.hpp"
#include "pipeline/robot_config.hpp"
#include "replay/decode_ground_truth.hpp"

namespace pccbf::analysis {

/// The ground-truth clearances at one pose and time. +infinity where there is no such object.
struct TruthClearance {
  double static_m = std::numeric_limits<double>::infinity();      ///< To the nearest static solid, m.
  std::string static_name;                                        ///< That solid ("table 0"), or "".
  double pedestrian_m = std::numeric_limits<double>::infinity();  ///< To the nearest pedestrian, m.
  std::string pedestrian_name;                                    ///< That pedestrian, or "".
  /// That pedestrian's body centre in the ground plane of W, m (zero when there is none).
  Eigen::Vector2d pedestrian_position_m = Eigen::Vector2d::Zero();
};

/// Planar distance between the footprint of `robot` at (x, y, yaw) and `solid` seen from
/// above (a turned rectangle or a disc), m; 0 when they overlap. Ignores heights.
double FootprintDistance(const pipeline::RobotConfig& robot, const Eigen::Vector2d& position_m, double yaw_rad,
                         const replay::GroundTruthSolidShape& solid);

/// The clearances of the footprint of `robot` with its base at X_WB, at bag time t_ns.
TruthClearance MeasureTruthClearance(const replay::GroundTruth& truth, const pipeline::RobotConfig& robot,
                                     const Eigen::Isometry3d& X_WB, TimeNs t_ns);

}  // namespace pccbf::analysis
