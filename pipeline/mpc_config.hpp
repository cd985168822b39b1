#pragma once

/// @file
/// Configuration of the NMPC (paper §III-D, eqs. 7-8; upstream-algorithms.md §6.1, §6.5-§6.6):
/// horizon, step, the weights of the cost (8a) and the goal. The input bounds U of (8c) are the
/// robot's limits (section `robot`); the CBF terms are in section `cbf`, Ipopt's in `solver`.
///
/// Cost (8a): sum_{k<N} |x_tar - x_k|^2_Q + |u_k|^2_R + |x_{k|t-1} - x_k|^2_W + |x_tar - x_N|^2_QN,
/// state x = (x, y, theta), input u = (v, omega). The paper gives no weights; these are upstream's.

#include "common/params/param_spec.hpp"

namespace pccbf::pipeline {

/// The command when a solve fails and an earlier one succeeded.
enum class FallbackRule {
  /// §III-D: the input the last success planned for now. It keeps driving the old plan, at
  /// full speed into whatever made the problem infeasible.
  kPreviousPlan,
  /// Ours: that input's turn rate with zero linear speed; the robot stops until a plan is found.
  kBrake,
};

/// Section `mpc`.
struct MpcConfig {
  static constexpr const char* kSection = "mpc";

  int horizon = 30;       ///< N, eq. (8), steps, [1, 200] (paper §IV: 30).
  double dt_s = 0.1;      ///< Delta t of the model (7), s (upstream 0.1: a 3 s horizon).
  double q_x = 1.0;       ///< Q, x weight (upstream diag(1, 1, 0.02)).
  double q_y = 1.0;       ///< Q, y weight.
  double q_theta = 0.02;  ///< Q, heading weight.
  double r_v = 1.2;       ///< R, linear speed weight (upstream diag(1.2, 0, 1.2)).
  double r_omega = 1.2;   ///< R, angular speed weight.
  double w_x = 1.0;       ///< W, x weight of the prediction-variation term.
  double w_y = 1.0;       ///< W, y weight.
  double qn_x = 2.0;      ///< Q_N, terminal x weight (upstream diag(2, 2, 0.04)).
  double qn_y = 2.0;      ///< Q_N, terminal y weight.
  double qn_theta = 0.04; ///< Q_N, terminal heading weight.
  double goal_x_m = 15.0;    ///< x_tar x in W, m (upstream and Table I: 15 m ahead).
  double goal_y_m = 0.0;     ///< x_tar y in W, m.
  double goal_yaw_rad = 0.0; ///< x_tar heading in W, rad.
  double goal_tolerance_m = 0.05;  ///< Within this of the goal (x and y) the command is zero, m.
  /// (8e) terminal set: the paper states one without defining it; upstream has none. When on,
  /// the last state must be within terminal_radius_m of the goal.
  bool use_terminal_set = false;
  double terminal_radius_m = 1.0;  ///< Radius of the terminal set, m.
  FallbackRule fallback = FallbackRule::kBrake;  ///< Command after a failed solve.

  template <typename Archive>
  void Serialize(Archive* a) {
    using params::Range;
    using params::Unit;
    const Range kWeight = Range(0, 1e6);
    const Range kPosition = Range(-1e5, 1e5);
    a->Visit("horizon", &horizon, Unit::kSteps, Range(1, 200), "Prediction horizon N, eq. (8)");
    a->Visit("dt_s", &dt_s, Unit::kSeconds, Range::AboveTo(0, 10), "Model step of eq. (7)");
    a->Visit("q_x", &q_x, Unit::kNone, kWeight, "Q weight on x, eq. (8a)");
    a->Visit("q_y", &q_y, Unit::kNone, kWeight, "Q weight on y, eq. (8a)");
    a->Visit("q_theta", &q_theta, Unit::kNone, kWeight, "Q weight on heading, eq. (8a)");
    a->Visit("r_v", &r_v, Unit::kNone, kWeight, "R weight on linear speed, eq. (8a)");
    a->Visit("r_omega", &r_omega, Unit::kNone, kWeight, "R weight on angular speed, eq. (8a)");
    a->Visit("w_x", &w_x, Unit::kNone, kWeight, "W weight on x prediction variation, eq. (8a)");
    a->Visit("w_y", &w_y, Unit::kNone, kWeight, "W weight on y prediction variation, eq. (8a)");
    a->Visit("qn_x", &qn_x, Unit::kNone, kWeight, "Q_N terminal weight on x, eq. (8a)");
    a->Visit("qn_y", &qn_y, Unit::kNone, kWeight, "Q_N terminal weight on y, eq. (8a)");
    a->Visit("qn_theta", &qn_theta, Unit::kNone, kWeight, "Q_N terminal weight on heading, eq. (8a)");
    a->Visit("goal_x_m", &goal_x_m, Unit::kMeters, kPosition, "Goal x_tar: x in the world frame");
    a->Visit("goal_y_m", &goal_y_m, Unit::kMeters, kPosition, "Goal x_tar: y in the world frame");
    a->Visit("goal_yaw_rad", &goal_yaw_rad, Unit::kRadians, Range(-3.141592653589793, 3.141592653589793), "Goal x_tar: heading");
    a->Visit("goal_tolerance_m", &goal_tolerance_m, Unit::kMeters, Range(0, 100), "Zero command within this of the goal");
    a->Visit("use_terminal_set", &use_terminal_set, "Terminal set (8e): last state within terminal_radius_m of the goal");
    a->Visit("terminal_radius_m", &terminal_radius_m, Unit::kMeters, Range::AboveTo(0, 1e5), "Terminal set radius");
    a->Visit("fallback", &fallback, {{"previous_plan", FallbackRule::kPreviousPlan}, {"brake", FallbackRule::kBrake}},
             "After a failed solve: the last plan's input (III-D) or its turn rate at zero speed (ours)");
  }

  /// No cross-field rule of its own (bounds live in `robot`; ftd.num_steps >= horizon is
  /// checked by the tree).
  void Validate() const {}
};

}  // namespace pccbf::pipeline
