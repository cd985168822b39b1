#include "replay/decode_field_record.hpp"

#include <cmath>

#include <geometry_msgs/Twist.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Path.h>

#include "replay/internal/ros_decode.hpp"
#include "replay/internal/ros_geometry.hpp"

namespace pccbf::replay {
namespace {

DecodeResult<VelocityCommand> FromTwist(const RawMessage& message, TimeNs stamp_ns,
                                        const geometry_msgs::Twist& twist) {
  VelocityCommand command;
  command.stamp_ns = stamp_ns;
  command.linear_mps = twist.linear.x;
  command.angular_radps = twist.angular.z;
  if (!std::isfinite(command.linear_mps) || !std::isfinite(command.angular_radps)) {
    return internal::FailAt<VelocityCommand>(message, DecodeFailure::kInvalid,
                                             "velocity command is not finite");
  }
  return DecodeResult<VelocityCommand>::Success(command);
}

DecodeResult<VelocityCommand> DecodeTwist(const RawMessage& message) {
  auto ros = internal::DeserializeRos<geometry_msgs::Twist>(message);
  if (!ros.ok()) return DecodeResult<VelocityCommand>::FailureOf(ros);
  return FromTwist(message, message.receive_ns, ros.value());
}

DecodeResult<VelocityCommand> DecodeTwistStamped(const RawMessage& message) {
  auto ros = internal::DeserializeRos<geometry_msgs::TwistStamped>(message);
  if (!ros.ok()) return DecodeResult<VelocityCommand>::FailureOf(ros);
  return FromTwist(message, internal::ToTimeNs(ros.value().header.stamp), ros.value().twist);
}

// For paths without orientations: each pose heads towards the next one (the last keeps the
// heading of the step before it; a single pose heads along x).
void FillHeadingsFromPositions(std::vector<Pose2D>* poses) {
  const std::size_t n = poses->size();
  for (std::size_t i = 0; i < n; ++i) {
    if (n < 2) {
      (*poses)[i].yaw_rad = 0.0;
      continue;
    }
    const Pose2D& from = (*poses)[i + 1 < n ? i : i - 1];
    const Pose2D& to = (*poses)[i + 1 < n ? i + 1 : i];
    (*poses)[i].yaw_rad = std::atan2(to.y_m - from.y_m, to.x_m - from.x_m);
  }
}

}  // namespace

DecodeResult<VelocityCommand> DecodeVelocityCommand(const RawMessage& message) {
  return internal::DecodeByType<VelocityCommand>(
      message, {{"geometry_msgs/Twist", DecodeTwist}, {"geometry_msgs/TwistStamped", DecodeTwistStamped}});
}

DecodeResult<PlannedPath> DecodePlannedPath(const RawMessage& message) {
  auto ros = internal::DeserializeRos<nav_msgs::Path>(message);
  if (!ros.ok()) return DecodeResult<PlannedPath>::FailureOf(ros);
  const nav_msgs::Path& path = ros.value();
  PlannedPath planned;
  const TimeNs header_ns = internal::ToTimeNs(path.header.stamp);
  planned.stamp_ns = header_ns != 0 ? header_ns : message.receive_ns;
  planned.poses.reserve(path.poses.size());
  bool has_orientation = true;
  for (std::size_t i = 0; i < path.poses.size(); ++i) {
    const geometry_msgs::Pose& pose = path.poses[i].pose;
    const geometry_msgs::Quaternion& q = pose.orientation;
    const bool unset = q.x == 0.0 && q.y == 0.0 && q.z == 0.0 && q.w == 0.0;
    geometry_msgs::Quaternion orientation = q;
    if (unset) orientation.w = 1.0;  // Positions only, as upstream publishes; yaw set below.
    has_orientation = has_orientation && !unset;
    Eigen::Isometry3d X_WP;
    const std::string error = internal::ToIsometry(pose.position, orientation, &X_WP);
    if (!error.empty()) {
      return internal::FailAt<PlannedPath>(message, DecodeFailure::kInvalid,
                                           "pose " + std::to_string(i) + ": " + error);
    }
    planned.poses.push_back(Pose2D{pose.position.x, pose.position.y, internal::YawOf(X_WP)});
  }
  if (!has_orientation) FillHeadingsFromPositions(&planned.poses);
  return DecodeResult<PlannedPath>::Success(std::move(planned));
}

}  // namespace pccbf::replay
