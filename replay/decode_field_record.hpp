#pragma once

/// @file
/// What the field planner published, kept to compare the replay against.
///
/// - `/cmd_vel` `geometry_msgs/Twist` into VelocityCommand: linear.x and angular.z; a Twist
///   has no header, so the stamp is the receive time. `geometry_msgs/TwistStamped` is read
///   too, stamped by its header.
/// - `/path_predict` `nav_msgs/Path` into PlannedPath: each pose's x, y and yaw in W (the
///   path's frame); the stamp is the path header's, or the receive time when that is zero
///   (upstream publishes unstamped paths). When every pose's quaternion is all zero (upstream
///   publishes positions only), each yaw is the direction to the next pose instead.
///
/// Failures ("<topic> at <receive time> s: <what>"): a wrong datatype or MD5, bytes that do not
/// hold the type, a non-finite velocity, a path pose with a non-finite position or a quaternion
/// far from unit norm.

#include "pipeline/inputs.hpp"
#include "replay/decode_result.hpp"
#include "replay/raw_message.hpp"

namespace pccbf::replay {

/// Decodes a `geometry_msgs/Twist` or `geometry_msgs/TwistStamped`.
DecodeResult<VelocityCommand> DecodeVelocityCommand(const RawMessage& message);

/// Decodes a `nav_msgs/Path`.
DecodeResult<PlannedPath> DecodePlannedPath(const RawMessage& message);

}  // namespace pccbf::replay
