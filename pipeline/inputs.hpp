#pragma once

/// @file
/// The pipeline's plain input types: what `replay/` decodes a bag into, what the simulator in
/// `samples/` produces, and what tests build by hand. No ROS, OpenCV or PCL type appears here,
/// so the pipeline is driven the same way by a bag, the simulator or a test.
///
/// Units are SI: metres, seconds, radians; times are bag time in integer nanoseconds.
///
/// Frames (monogram notation, `X_AB` is the pose of frame B in frame A, `p_AQ` point Q in A):
/// | letter | frame |
/// |---|---|
/// | W | world: the odometry frame of the run (`odom`/`map`; z up, floor at z = 0) |
/// | B | robot base (`base_link`): x forward, y left, z up, on the floor |
/// | C | depth camera optical frame: z forward, x right, y down (REP 103 optical) |
/// | K | colour camera optical frame (the ZED2i registers depth to the left colour camera, so K = C unless a bag says otherwise) |
///
/// Images are row-major and own their pixels; a stage that wants a cv::Mat wraps `data()`
/// without copying.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace pccbf {

/// Bag time in nanoseconds since the Unix epoch (ROS time).
using TimeNs = std::int64_t;

/// Pinhole intrinsics of one image stream (sensor_msgs/CameraInfo K, D and size).
struct CameraIntrinsics {
  int width_px = 0;
  int height_px = 0;
  double fx_px = 0.0;  ///< Focal length along u.
  double fy_px = 0.0;  ///< Focal length along v.
  double cx_px = 0.0;  ///< Principal point, u.
  double cy_px = 0.0;  ///< Principal point, v.
  std::string distortion_model;      ///< "plumb_bob", "rational_polynomial", or empty.
  std::vector<double> distortion;    ///< D as recorded (rectified ZED2i streams: all zero).
};

/// The depth camera as the pipeline sees it.
struct CameraModel {
  CameraIntrinsics intrinsics;
  Eigen::Isometry3d X_BC = Eigen::Isometry3d::Identity();  ///< Camera optical frame in base.
  std::string frame_id;             ///< The optical frame's name in the bag's tf tree.
  bool extrinsic_from_tf = false;   ///< True if X_BC came from /tf_static or /tf, false if from the config.
};

/// One depth image in metres. A pixel without a return holds NaN; +inf means "farther than
/// the sensor's range" (free space up to it) and -inf "nearer than its minimum range" (an
/// obstacle right in front), as the ZED wrapper publishes them.
struct DepthFrame {
  TimeNs stamp_ns = 0;               ///< Header stamp (exposure time).
  int width_px = 0;
  int height_px = 0;
  std::vector<float> depth_m;        ///< width_px * height_px values, row-major.
  std::string frame_id;

  float at(int u, int v) const { return depth_m[static_cast<std::size_t>(v) * width_px + u]; }
};

/// One colour image, 8-bit BGR (3 bytes per pixel).
struct ColorFrame {
  TimeNs stamp_ns = 0;
  int width_px = 0;
  int height_px = 0;
  std::vector<std::uint8_t> bgr;     ///< width_px * height_px * 3 bytes, row-major, B G R.
  std::string frame_id;
};

/// Robot pose and velocity from odometry (nav_msgs/Odometry or geometry_msgs/PoseStamped).
struct OdometrySample {
  TimeNs stamp_ns = 0;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  Eigen::Vector3d v_B_mps = Eigen::Vector3d::Zero();      ///< Linear velocity in base (zero for a pose).
  Eigen::Vector3d w_B_radps = Eigen::Vector3d::Zero();    ///< Angular velocity in base.
  bool has_twist = false;                                  ///< False for PoseStamped input.
};

/// Planar robot state used by the planner: position in W and heading (yaw of B in W).
struct Pose2D {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

/// One 2-D person detection in colour-image pixels, as a top-left corner and a size.
struct Detection2D {
  double x_min_px = 0.0;
  double y_min_px = 0.0;
  double width_px = 0.0;
  double height_px = 0.0;
  double score = 1.0;      ///< Confidence in [0, 1]; 1 when the source records none.
  int class_id = 0;        ///< COCO index; 0 is "person".
};

/// The 2-D detections of one colour frame.
struct Detections2D {
  TimeNs stamp_ns = 0;
  std::vector<Detection2D> boxes;
};

/// A velocity command the field planner published (geometry_msgs/Twist on /cmd_vel).
struct VelocityCommand {
  TimeNs stamp_ns = 0;          ///< Receive time: a Twist has no header.
  double linear_mps = 0.0;      ///< linear.x
  double angular_radps = 0.0;   ///< angular.z
};

/// A predicted path the field planner published (nav_msgs/Path on /path_predict).
struct PlannedPath {
  TimeNs stamp_ns = 0;
  std::vector<Pose2D> poses;    ///< In W.
};

}  // namespace pccbf
