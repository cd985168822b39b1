#include "replay/decode_camera_info.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <sensor_msgs/CameraInfo.h>

#include "replay/internal/image_checks.hpp"
#include "replay/internal/ros_decode.hpp"
#include "replay/tf_tree.hpp"

namespace pccbf::replay {
namespace {

// The failure text for an unusable K, or empty.
std::string CheckK(const boost::array<double, 9>& k) {
  bool all_zero = true;
  for (double value : k) {
    if (!std::isfinite(value)) return "K holds a non-finite value";
    all_zero = all_zero && value == 0.0;
  }
  if (all_zero) return "K is all zero (an uncalibrated camera), expected fx > 0 and fy > 0";
  if (!(k[0] > 0.0 && k[4] > 0.0)) {
    return "K has fx = " + std::to_string(k[0]) + " px and fy = " + std::to_string(k[4]) +
           " px, expected both > 0";
  }
  return "";
}

// A coefficient in the shortest form that keeps it ("0.1", "-0.05", "0").
std::string ShortNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", value);
  return text;
}

}  // namespace

DecodeResult<CameraInfoSample> DecodeCameraInfo(const RawMessage& message) {
  auto ros = internal::DeserializeRos<sensor_msgs::CameraInfo>(message);
  if (!ros.ok()) return DecodeResult<CameraInfoSample>::FailureOf(ros);
  const sensor_msgs::CameraInfo& info = ros.value();
  std::string error = internal::CheckImageSize(info.width, info.height);
  if (error.empty()) error = CheckK(info.K);
  if (error.empty()) {
    for (double d : info.D) {
      if (!std::isfinite(d)) error = "D holds a non-finite value";
    }
  }
  if (!error.empty()) {
    return internal::FailAt<CameraInfoSample>(message, DecodeFailure::kInvalid, error);
  }
  CameraInfoSample sample;
  sample.stamp_ns = internal::ToTimeNs(info.header.stamp);
  sample.frame_id = info.header.frame_id;
  CameraIntrinsics& k = sample.intrinsics;
  k.width_px = static_cast<int>(info.width);
  k.height_px = static_cast<int>(info.height);
  k.fx_px = info.K[0];
  k.cx_px = info.K[2];
  k.fy_px = info.K[4];
  k.cy_px = info.K[5];
  k.distortion_model = info.distortion_model;
  k.distortion.assign(info.D.begin(), info.D.end());
  return DecodeResult<CameraInfoSample>::Success(std::move(sample));
}

std::string DistortionProblem(const CameraInfoSample& info) {
  const std::vector<double>& d = info.intrinsics.distortion;
  if (std::all_of(d.begin(), d.end(), [](double k) { return k == 0.0; })) return "";
  std::string values;
  for (double k : d) values += (values.empty() ? "" : ", ") + ShortNumber(k);
  return "camera_info has " + (info.intrinsics.distortion_model.empty() ? std::string("unnamed")
                                                                         : info.intrinsics.distortion_model) +
         " distortion D = [" + values +
         "], but pccbf projects rectified depth only (expected D all zero: record the camera wrapper's "
         "rectified depth and its camera_info)";
}

CameraModelChoice ChooseCameraModel(const CameraInfoSample* recorded,
                                    const CameraIntrinsics& configured_intrinsics,
                                    const TfTree& tf, const std::string& base_frame,
                                    const std::string& optical_frame, TimeNs time_ns,
                                    const Eigen::Isometry3d& configured_X_BC,
                                    const std::string& camera_info_topic) {
  CameraModelChoice choice;
  choice.model.frame_id = optical_frame;
  if (recorded != nullptr) {
    choice.model.intrinsics = recorded->intrinsics;
    choice.intrinsics_from_camera_info = true;
  } else {
    choice.model.intrinsics = configured_intrinsics;
    choice.warnings.push_back("no camera_info on " + camera_info_topic +
                              ": using the configured intrinsics (fx " +
                              std::to_string(configured_intrinsics.fx_px) + " px, fy " +
                              std::to_string(configured_intrinsics.fy_px) + " px)");
  }
  auto X_BC = tf.Lookup(base_frame, optical_frame, time_ns);
  if (X_BC.ok()) {
    choice.model.X_BC = X_BC.value();
    choice.model.extrinsic_from_tf = true;
  } else {
    choice.model.X_BC = configured_X_BC;
    choice.warnings.push_back("no camera extrinsic in the bag (" + X_BC.message() +
                              "): using the configured X_BC");
  }
  return choice;
}

}  // namespace pccbf::replay
