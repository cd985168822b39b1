#pragma once

/// @file
/// Configuration of the depth camera model: the intrinsics and the extrinsic X_BC used when
/// the bag does not provide them, and the depth range and quantisation every consumer applies.
/// Defaults are the real ZED2i at 640x360 (HD720 grab, downscale 2) mounted like the
/// upstream Jackal's (upstream-algorithms.md §1.2): optical frame at base + (0, 0.06, 0.30) m.

#include <string>

#include "common/params/param_spec.hpp"

namespace pccbf::pipeline {

/// Camera optical frame C in robot base B as a translation and fixed-axis roll-pitch-yaw
/// (R_BC = Rz(yaw) Ry(pitch) Rx(roll)). The optical frame (z forward, x right, y down) of a
/// level, forward-looking camera has roll = -pi/2, pitch = 0, yaw = -pi/2.
struct CameraExtrinsicConfig {
  double x_m = 0.0;    ///< p_BC x (forward), m.
  double y_m = 0.06;   ///< p_BC y (left), m: the ZED2i left lens is 6 cm left of camera_link.
  double z_m = 0.30;   ///< p_BC z (up), m.
  double roll_rad = -1.5707963267948966;  ///< rad, [-pi, pi].
  double pitch_rad = 0.0;                 ///< rad, [-pi, pi].
  double yaw_rad = -1.5707963267948966;   ///< rad, [-pi, pi].

  template <typename Archive>
  void Serialize(Archive* a) {
    using params::Range;
    using params::Unit;
    constexpr double kPi = 3.141592653589793;
    a->Visit("x_m", &x_m, Unit::kMeters, Range(-5, 5), "Camera optical frame in base: x (forward)");
    a->Visit("y_m", &y_m, Unit::kMeters, Range(-5, 5), "Camera optical frame in base: y (left)");
    a->Visit("z_m", &z_m, Unit::kMeters, Range(-5, 5), "Camera optical frame in base: z (up)");
    a->Visit("roll_rad", &roll_rad, Unit::kRadians, Range(-kPi, kPi), "Optical frame roll about base x (fixed axes)");
    a->Visit("pitch_rad", &pitch_rad, Unit::kRadians, Range(-kPi, kPi), "Optical frame pitch about base y (fixed axes)");
    a->Visit("yaw_rad", &yaw_rad, Unit::kRadians, Range(-kPi, kPi), "Optical frame yaw about base z (fixed axes)");
  }
};

/// The camera model's configuration (section `camera`).
struct CameraConfig {
  static constexpr const char* kSection = "camera";

  /// Use the bag's camera_info when it has one; otherwise (or when false) the values below.
  bool use_bag_camera_info = true;
  int width_px = 640;       ///< Image width, px, [1, 8192].
  int height_px = 360;      ///< Image height, px, [1, 8192].
  double fx_px = 264.0;     ///< Focal length u, px (ZED2i at 640x360 ~ 264).
  double fy_px = 264.0;     ///< Focal length v, px.
  double cx_px = 320.0;     ///< Principal point u, px, [0, width].
  double cy_px = 180.0;     ///< Principal point v, px, [0, height].
  /// Use X_BC from /tf_static or /tf when the bag has it; otherwise (or when false) `extrinsic`.
  bool use_bag_tf = true;
  /// The robot base frame in the bag's tf tree; X_BC is looked up from it to the depth
  /// image's frame_id at the depth frame's stamp.
  std::string base_frame = "base_link";
  /// How long after the first depth frame's receive time a replay waits for the bag's
  /// camera_info and tf chain before it falls back to the values below, s, [0, 10]. Drivers
  /// record camera_info and the latched /tf_static a few ms after the first frame; stage ticks
  /// wait (and are counted) meanwhile. Only sources the bag has are waited for.
  double model_wait_s = 1.0;
  /// How far the depth stamp may lie before the first or after the last sample of a /tf edge
  /// and still take that sample, s, [0, 1] (tf2 extrapolates no further than its message
  /// filter's tolerance; /tf stamps precede their receive times).
  double tf_tolerance_s = 0.1;
  CameraExtrinsicConfig extrinsic;
  double min_depth_m = 0.3;   ///< Nearest valid return, m (ZED2i / upstream 0.3).
  double max_depth_m = 5.0;   ///< Farthest valid return, m (upstream depth_max_value 5.0).
  /// Depth quantisation before the occupancy map, counts per metre; 0 = none (paper). Upstream
  /// converts 32FC1 metres to uint16 with scale 10, i.e. 0.1 m steps (upstream §1.2).
  double map_depth_scale = 0.0;
  /// Depth quantisation before the detector, counts per metre; 0 = none (paper); upstream 100.
  double detector_depth_scale = 0.0;

  template <typename Archive>
  void Serialize(Archive* a) {
    using params::Range;
    using params::Unit;
    a->Visit("use_bag_camera_info", &use_bag_camera_info, "Use the bag's camera_info intrinsics when present");
    a->Visit("width_px", &width_px, Unit::kPixels, Range(1, 8192), "Image width when the bag has no camera_info");
    a->Visit("height_px", &height_px, Unit::kPixels, Range(1, 8192), "Image height when the bag has no camera_info");
    a->Visit("fx_px", &fx_px, Unit::kPixels, Range::AboveTo(0, 1e5), "Focal length along u (fx)");
    a->Visit("fy_px", &fy_px, Unit::kPixels, Range::AboveTo(0, 1e5), "Focal length along v (fy)");
    a->Visit("cx_px", &cx_px, Unit::kPixels, Range(0, 1e5), "Principal point u (cx)");
    a->Visit("cy_px", &cy_px, Unit::kPixels, Range(0, 1e5), "Principal point v (cy)");
    a->Visit("use_bag_tf", &use_bag_tf, "Use the camera extrinsic X_BC from the bag's tf when present");
    a->Visit("base_frame", &base_frame, "Robot base frame in the bag's tf tree (X_BC is looked up from it)");
    a->Visit("model_wait_s", &model_wait_s, Unit::kSeconds, Range(0, 10),
             "Wait this long after the first depth frame for the bag's camera_info and tf");
    a->Visit("tf_tolerance_s", &tf_tolerance_s, Unit::kSeconds, Range(0, 1),
             "A /tf edge's nearest sample serves a depth stamp up to this far outside its samples");
    a->Section("extrinsic", &extrinsic);
    a->Visit("min_depth_m", &min_depth_m, Unit::kMeters, Range(0, 100), "Nearest valid depth return");
    a->Visit("max_depth_m", &max_depth_m, Unit::kMeters, Range::AboveTo(0, 100), "Farthest valid depth return");
    a->Visit("map_depth_scale", &map_depth_scale, Unit::kPerMeter, Range(0, 1e4),
             "Depth quantisation for the map, counts per metre; 0 = none (upstream 10)");
    a->Visit("detector_depth_scale", &detector_depth_scale, Unit::kPerMeter, Range(0, 1e4),
             "Depth quantisation for the detector, counts per metre; 0 = none (upstream 100)");
  }

  /// Cross-field rules: min_depth_m < max_depth_m; cx_px <= width_px; cy_px <= height_px.
  /// @throws pccbf::Error (kConfig) naming the keys and values.
  void Validate() const;
};

}  // namespace pccbf::pipeline
