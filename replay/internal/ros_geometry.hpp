#pragma once

// Conversions from ROS geometry fields to Eigen shared by the pose, tf and path decoders.
// Only replay/ .cpp files include this header.

#include <string>

#include <Eigen/Geometry>

namespace pccbf::replay::internal {

/// Builds the pose with translation (x, y, z) and rotation quaternion (qx, qy, qz, qw).
/// A quaternion whose norm is within 0.01 of 1 is normalised. Returns the failure text (a
/// non-finite value, a quaternion far from unit norm) or empty.
std::string MakeIsometry(double x, double y, double z, double qx, double qy, double qz, double qw,
                         Eigen::Isometry3d* pose);

/// MakeIsometry from any geometry_msgs point/vector3 and quaternion.
template <typename Translation, typename Quaternion>
std::string ToIsometry(const Translation& p, const Quaternion& q, Eigen::Isometry3d* pose) {
  return MakeIsometry(p.x, p.y, p.z, q.x, q.y, q.z, q.w, pose);
}

/// The yaw (rotation about z, radians in (-pi, pi]) of a pose's x axis projected on the xy plane.
double YawOf(const Eigen::Isometry3d& pose);

}  // namespace pccbf::replay::internal
