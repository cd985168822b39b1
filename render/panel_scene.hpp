#pragma once

/// @file
/// PanelScene: everything one composed panel (panel_renderer.hpp) draws for one planner tick,
/// as plain copies. It is the one input of the panel, so the replay run fills it from the
/// pipeline's outputs and a test builds it by hand:
/// - the robot: `X_WB` (odometry), the footprint and the safety radii delta_s, delta_d (eq. 12);
/// - the map: `static_voxels_W` from PerceptionStage::map().OccupiedCentres();
/// - dynamic obstacles: PerceptionOutput::dynamic_points_W (P_dyn,0), the predicted clouds
///   P_dyn,k of FtdMap::dynamic_cloud(k), and the tracks (box, velocity, id) of
///   PerceptionOutput::dynamic_obstacles;
/// - the plan: PlanResult's states x_0..x_N, risk points, status, iterations, solve time,
///   command and fallback; the previous tick's states;
/// - the camera: the colour frame, the camera model and the 2-D person boxes.
///
/// Frames are those of pipeline/inputs.hpp: everything 3-D is in the world frame W (z up, floor
/// at z = 0); trajectories and risk points live in the floor plane and are drawn at z = 0.
/// Empty vectors and NaN numbers mean "nothing to draw" / "unknown" ("-" in the text strip).

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "pipeline/inputs.hpp"
#include "pipeline/perception/perception_types.hpp"
#include "pipeline/planning/planning_types.hpp"

namespace pccbf::render {

/// One tracked dynamic obstacle as drawn: its box, its velocity arrow and its id.
struct TrackedObstacle {
  int track_id = -1;                                        ///< Drawn as "#id" above the box.
  pipeline::Box3 box;                                       ///< Axis-aligned box in W.
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();   ///< Arrow from the box centre: 1 s of motion.
  bool is_human = false;
};

/// Everything a panel draws. Owns its data; copy it from the pipeline's outputs.
struct PanelScene {
  TimeNs bag_time_ns = 0;          ///< Bag time of the tick (shown as seconds since the epoch).
  std::int64_t tick = 0;           ///< Planner tick index, from 0.

  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  ///< Robot base in W (odometry).
  double footprint_radius_m = 0.2;  ///< Radius of the robot's body, m, > 0.
  double delta_s_m = 0.271;         ///< Static safety distance delta_s (eq. 10), m; circle drawn if > 0.
  double delta_d_m = 0.271;         ///< Dynamic safety distance delta_d (eq. 12), m; circle drawn if > 0.
  std::optional<Eigen::Vector2d> goal_W;  ///< Goal (x, y) in W, if any.

  std::vector<Eigen::Vector3d> static_voxels_W;   ///< Centres of occupied static voxels.
  std::vector<Eigen::Vector3d> dynamic_points_W;  ///< P_dyn,0: current dynamic points.
  /// P_dyn,k for k = 0..N-1 (FtdMap::dynamic_cloud(k).points_m); cloud k fades with k.
  std::vector<std::vector<Eigen::Vector3d>> predicted_clouds_W;
  std::vector<TrackedObstacle> tracks;

  std::vector<pipeline::UnicycleState> trajectory;           ///< This tick's x_0..x_N.
  std::vector<pipeline::UnicycleState> previous_trajectory;  ///< The previous tick's x_0..x_N.
  std::vector<pipeline::RiskPoint> risk_points;              ///< Drawn at position_m.

  pipeline::SolveStatus status = pipeline::SolveStatus::kNotRun;
  int iterations = 0;
  double solve_wall_s = std::numeric_limits<double>::quiet_NaN();  ///< Solve wall time, s.
  bool fallback_used = false;
  pipeline::UnicycleInput command;                    ///< The replayed command (v, omega).
  std::optional<pipeline::UnicycleInput> field_command;  ///< The field planner's /cmd_vel, if recorded.
  /// Ground-plane distance from the robot centre to the nearest static / dynamic point of the
  /// FTD map, m; NaN if there is none.
  double nearest_static_m = std::numeric_limits<double>::quiet_NaN();
  double nearest_dynamic_m = std::numeric_limits<double>::quiet_NaN();

  /// The colour frame (BGR8, rectified); empty (width_px 0) draws "no colour frame".
  ColorFrame color;
  /// The camera that took `color`: its intrinsics (of the image size given there; a frame of
  /// another size is projected with the intrinsics scaled to it) and X_BC. Distortion is
  /// ignored: the ZED2i streams are rectified.
  CameraModel camera;
  Detections2D detections;  ///< 2-D person boxes in `color`'s pixels.
};

}  // namespace pccbf::render
