#include "replay/internal/ros_geometry.hpp"

#include <cmath>

namespace pccbf::replay::internal {

std::string MakeIsometry(double x, double y, double z, double qx, double qy, double qz, double qw,
                         Eigen::Isometry3d* pose) {
  if (!(std::isfinite(x) && std::isfinite(y) && std::isfinite(z))) {
    return "position (" + std::to_string(x) + ", " + std::to_string(y) + ", " +
           std::to_string(z) + ") is not finite";
  }
  const Eigen::Quaterniond q(qw, qx, qy, qz);
  const double norm = q.norm();
  if (!std::isfinite(norm) || std::abs(norm - 1.0) > 0.01) {
    return "orientation quaternion (x " + std::to_string(qx) + ", y " + std::to_string(qy) +
           ", z " + std::to_string(qz) + ", w " + std::to_string(qw) + ") has norm " +
           std::to_string(norm) + ", expected 1";
  }
  pose->setIdentity();
  pose->linear() = q.normalized().toRotationMatrix();
  pose->translation() = Eigen::Vector3d(x, y, z);
  return "";
}

double YawOf(const Eigen::Isometry3d& pose) {
  const Eigen::Matrix3d& r = pose.linear();
  return std::atan2(r(1, 0), r(0, 0));
}

}  // namespace pccbf::replay::internal
