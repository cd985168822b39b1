#pragma once

/// @file
/// Robot pose messages into OdometrySample (X_WB: the base B in the world/odometry frame W).
///
/// - `nav_msgs/Odometry`: the pose (in header.frame_id, taken as W) and the twist, which
///   nav_msgs defines in child_frame_id, i.e. in B: v_B_mps = twist.linear, w_B_radps =
///   twist.angular; has_twist = true.
/// - `geometry_msgs/PoseStamped`: the pose only; zero velocities, has_twist = false.
/// The stamp is the header stamp. A quaternion within 0.01 of unit norm is normalised.
///
/// Failures ("<topic> at <receive time> s: <what>"): a wrong datatype or MD5, bytes that do not
/// hold the type, a non-finite position or velocity, a quaternion far from unit norm (an
/// all-zero one included).

#include <cstddef>
#include <string>

#include "pipeline/inputs.hpp"
#include "replay/decode_result.hpp"
#include "replay/raw_message.hpp"

namespace pccbf::replay {

/// Decodes a `nav_msgs/Odometry`.
DecodeResult<OdometrySample> DecodeOdometry(const RawMessage& message);

/// Decodes a `geometry_msgs/PoseStamped`.
DecodeResult<OdometrySample> DecodePoseStamped(const RawMessage& message);

/// Picks DecodeOdometry or DecodePoseStamped by the connection's datatype; any other datatype
/// fails as kWrongType.
DecodeResult<OdometrySample> DecodePose(const RawMessage& message);

/// The run cannot go on without a pose: throws when no pose message was decoded.
/// @param num_pose_samples how many pose messages decoded successfully.
/// @param topics the pose topics looked at, for the message (e.g. "/zed2i/zed_node/odom").
/// @throws Error (kInput) "no odometry: <topics> hold no usable nav_msgs/Odometry or
///   geometry_msgs/PoseStamped message; the pipeline needs the robot pose" when
///   num_pose_samples is 0.
void RequirePoseSamples(std::size_t num_pose_samples, const std::string& topics);

}  // namespace pccbf::replay
