#pragma once

/// @file
/// `sensor_msgs/CameraInfo` into CameraIntrinsics, and the choice of the camera model for a
/// run: intrinsics from camera_info, else from the config; the extrinsic X_BC from the tf tree
/// (base frame to the depth image's optical frame), else from the config. Each fallback comes
/// with a warning for the run's log.
///
/// Usage:
/// @code
///   CameraModelChoice choice = ChooseCameraModel(
///       info.ok() ? &info.value() : nullptr, config_intrinsics, tf, "base_link",
///       depth.frame_id, depth.stamp_ns, config_X_BC, "/zed2i/zed_node/depth/camera_info");
///   for (const std::string& w : choice.warnings) log(w);
/// @endcode

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "pipeline/inputs.hpp"
#include "replay/decode_result.hpp"
#include "replay/raw_message.hpp"

namespace pccbf::replay {

class TfTree;

/// One decoded camera_info message.
struct CameraInfoSample {
  TimeNs stamp_ns = 0;        ///< Header stamp.
  std::string frame_id;       ///< The optical frame the intrinsics belong to.
  CameraIntrinsics intrinsics;
};

/// Decodes a `sensor_msgs/CameraInfo`: size, K (fx = K[0], cx = K[2], fy = K[4], cy = K[5]),
/// distortion model and D. Failures ("<topic> at <receive time> s: <what>"): a wrong datatype
/// or MD5, bytes that do not hold the type, a size of 0 or over 16384 per side, an all-zero K
/// (an uncalibrated camera), fx or fy not positive, a non-finite K entry.
DecodeResult<CameraInfoSample> DecodeCameraInfo(const RawMessage& message);

/// Why `info` cannot serve a projection of rectified depth, or "" when it can: a non-zero
/// distortion vector D (any model) means the image is not rectified, and pccbf does not
/// undistort. The text names the model and D and says what is expected.
std::string DistortionProblem(const CameraInfoSample& info);

/// The camera model of a run and how it was found.
struct CameraModelChoice {
  CameraModel model;                  ///< model.extrinsic_from_tf says where X_BC came from.
  bool intrinsics_from_camera_info = false;
  std::vector<std::string> warnings;  ///< One line per fallback taken, empty when none.
};

/// Chooses the camera model.
/// @param recorded the bag's camera_info, or nullptr when the bag has none.
/// @param configured_intrinsics used (with a warning) when `recorded` is null.
/// @param tf the run's tf tree; X_BC = tf.Lookup(base_frame, optical_frame, time_ns), with
///   time_ns the depth frame's stamp.
/// @param optical_frame the depth image's frame_id; it becomes model.frame_id.
/// @param configured_X_BC used (with a warning giving the lookup's failure) when tf has no
///   path from `base_frame` to `optical_frame` at `time_ns`.
/// @param camera_info_topic named in the warning about missing camera_info.
CameraModelChoice ChooseCameraModel(const CameraInfoSample* recorded,
                                    const CameraIntrinsics& configured_intrinsics,
                                    const TfTree& tf, const std::string& base_frame,
                                    const std::string& optical_frame, TimeNs time_ns,
                                    const Eigen::Isometry3d& configured_X_BC,
                                    const std::string& camera_info_topic);

}  // namespace pccbf::replay
