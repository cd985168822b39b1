#pragma once

/// @file
/// Plain data shared by the perception stages (paper §III-A) and handed to the FTD map:
/// axis-aligned 3-D boxes in the world frame W, dynamic obstacles, and one tick's output.
/// No algorithm lives here.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "pipeline/inputs.hpp"

namespace pccbf::pipeline {

/// An axis-aligned box in W: centre and full side lengths, metres.
struct Box3 {
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();  ///< Full widths along x, y, z; >= 0.

  Eigen::Vector3d min_m() const { return center_m - 0.5 * size_m; }
  Eigen::Vector3d max_m() const { return center_m + 0.5 * size_m; }
  /// True if p lies inside or on the box.
  bool Contains(const Eigen::Vector3d& p) const {
    return ((p - center_m).cwiseAbs().array() <= 0.5 * size_m.array()).all();
  }
};

/// A dynamic obstacle's box with its velocity, as the map's free regions take it.
struct MovingBox {
  Box3 box;                                                ///< In W.
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();  ///< Planar velocity (x, y) in W, m/s.
};

/// Makes a box from its corners (min <= max per axis).
inline Box3 BoxFromCorners(const Eigen::Vector3d& min_m, const Eigen::Vector3d& max_m) {
  Box3 box;
  box.center_m = 0.5 * (min_m + max_m);
  box.size_m = max_m - min_m;
  return box;
}

/// Which detectors saw an obstacle, as bit flags.
enum DetectorFlags : std::uint8_t {
  kDetectorNone = 0,
  kDetectorUDepth = 1 << 0,   ///< U-depth map detector (§3.4 of upstream-algorithms.md).
  kDetectorDbscan = 1 << 1,   ///< DBSCAN on voxel-filtered points (§3.3).
  kDetectorYolo = 1 << 2,     ///< YOLO-Fusion, a 2-D person box lifted to 3-D (§3.5).
};

/// One detected obstacle of the current frame, before tracking.
struct DetectedBox {
  Box3 box;
  std::vector<Eigen::Vector3d> points_W;   ///< Supporting points in W (may be empty for YOLO-only boxes).
  Eigen::Vector3d point_mean_m = Eigen::Vector3d::Zero();  ///< Mean of points_W (box centre if none).
  Eigen::Vector3d point_std_m = Eigen::Vector3d::Zero();   ///< Per-axis std of points_W.
  std::uint8_t detectors = kDetectorNone;  ///< DetectorFlags that produced it.
  bool is_human = false;                   ///< Confirmed by a YOLO person box this frame.
  /// Kept only because it continues a dynamic track (detector.movers_confirm_single_depth_box).
  bool continues_mover = false;
};

/// A dynamic obstacle as the FTD map and planner see it.
struct DynamicObstacle {
  int track_id = -1;                       ///< Stable id of the track, >= 0.
  Box3 box;                                ///< Current box in W.
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();    ///< Kalman position (x, y) in W.
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();  ///< Kalman velocity (x, y) in W.
  Eigen::Matrix2d velocity_covariance = Eigen::Matrix2d::Zero();  ///< Of velocity_mps, (m/s)^2.
  std::uint8_t detectors = kDetectorNone;  ///< DetectorFlags that saw it this frame.
  bool is_human = false;
  /// Out of view and predicted (tracker.coast_out_of_view_s): box and points are the last
  /// ones seen, moved with the Kalman filter.
  bool coasting = false;
  std::vector<Eigen::Vector3d> points_W;   ///< Its share of P_dyn,0, in W.
};

/// What the perception stages hand on per tick.
struct PerceptionOutput {
  TimeNs stamp_ns = 0;
  std::vector<Eigen::Vector3d> static_occupied_W;   ///< Centres of occupied static voxels (P_static).
  std::vector<DynamicObstacle> dynamic_obstacles;
  std::vector<Eigen::Vector3d> dynamic_points_W;    ///< P_dyn,0: all dynamic obstacles' points.
  /// The frame's own points, as the detectors saw them (after the voxel filter: within
  /// detector.range_half_m, floor removed), in W: the Depth-CBF-QP baseline's barriers.
  std::vector<Eigen::Vector3d> frame_points_W;
};

}  // namespace pccbf::pipeline
