#pragma once

// Inputs for planner tests (pipeline/planning/planner.hpp): an odometry sample at a planar
// state.

#include <Eigen/Geometry>
#include <cmath>

#include "pipeline/inputs.hpp"
#include "pipeline/planning/planning_types.hpp"

namespace pccbf::testing {

// The odometry of a robot at `x` (on the floor, yawed by theta) stamped `t_ns`.
inline OdometrySample OdometryAt(TimeNs t_ns, const pipeline::UnicycleState& x) {
  OdometrySample odom;
  odom.stamp_ns = t_ns;
  odom.X_WB = Eigen::Translation3d(x.x_m, x.y_m, 0.0) * Eigen::AngleAxisd(x.theta_rad, Eigen::Vector3d::UnitZ());
  return odom;
}

// `x` moved by the unicycle model (7) under `u` for `dt_s` (one explicit Euler step).
inline pipeline::UnicycleState EulerStep(const pipeline::UnicycleState& x, const pipeline::UnicycleInput& u,
                                         double dt_s) {
  return {x.x_m + dt_s * u.v_mps * std::cos(x.theta_rad), x.y_m + dt_s * u.v_mps * std::sin(x.theta_rad),
          x.theta_rad + dt_s * u.omega_radps};
}

}  // namespace pccbf::testing
