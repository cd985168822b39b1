#include "replay/decode_pose.hpp"

#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Odometry.h>

#include "common/error.hpp"
#include "replay/internal/ros_decode.hpp"
#include "replay/internal/ros_geometry.hpp"

namespace pccbf::replay {
namespace {

// The sample of a pose with its header; the failure text, or empty.
std::string FillPose(const std_msgs::Header& header, const geometry_msgs::Pose& pose,
                     OdometrySample* sample) {
  sample->stamp_ns = internal::ToTimeNs(header.stamp);
  return internal::ToIsometry(pose.position, pose.orientation, &sample->X_WB);
}

Eigen::Vector3d ToVector(const geometry_msgs::Vector3& v) { return {v.x, v.y, v.z}; }

}  // namespace

DecodeResult<OdometrySample> DecodeOdometry(const RawMessage& message) {
  auto ros = internal::DeserializeRos<nav_msgs::Odometry>(message);
  if (!ros.ok()) return DecodeResult<OdometrySample>::FailureOf(ros);
  const nav_msgs::Odometry& odometry = ros.value();
  OdometrySample sample;
  std::string error = FillPose(odometry.header, odometry.pose.pose, &sample);
  sample.v_B_mps = ToVector(odometry.twist.twist.linear);
  sample.w_B_radps = ToVector(odometry.twist.twist.angular);
  sample.has_twist = true;
  if (error.empty() && !(sample.v_B_mps.allFinite() && sample.w_B_radps.allFinite())) {
    error = "twist is not finite";
  }
  if (!error.empty()) return internal::FailAt<OdometrySample>(message, DecodeFailure::kInvalid, error);
  return DecodeResult<OdometrySample>::Success(sample);
}

DecodeResult<OdometrySample> DecodePoseStamped(const RawMessage& message) {
  auto ros = internal::DeserializeRos<geometry_msgs::PoseStamped>(message);
  if (!ros.ok()) return DecodeResult<OdometrySample>::FailureOf(ros);
  OdometrySample sample;
  const std::string error = FillPose(ros.value().header, ros.value().pose, &sample);
  if (!error.empty()) return internal::FailAt<OdometrySample>(message, DecodeFailure::kInvalid, error);
  return DecodeResult<OdometrySample>::Success(sample);
}

DecodeResult<OdometrySample> DecodePose(const RawMessage& message) {
  return internal::DecodeByType<OdometrySample>(
      message, {{"nav_msgs/Odometry", DecodeOdometry},
                {"geometry_msgs/PoseStamped", DecodePoseStamped}});
}

void RequirePoseSamples(std::size_t num_pose_samples, const std::string& topics) {
  PCCBF_THROW_UNLESS(num_pose_samples > 0, kInput,
                     "no odometry: " + topics +
                         " hold no usable nav_msgs/Odometry or geometry_msgs/PoseStamped "
                         "message; the pipeline needs the robot pose");
}

}  // namespace pccbf::replay
