#pragma once

/// @file
/// Configuration of the Depth-CBF-QP baseline (pipeline/baselines/depth_cbf_qp.hpp): a
/// go-to-goal nominal controller filtered each tick by a one-step CBF quadratic programme whose
/// barriers are the nearest points of the current depth frame. Its safe distance is
/// cbf.delta_s_m and its speed limits are section `robot`, as for the paper's method.
///
/// Barrier of point o at the look-ahead point p_l = p + l (cos theta, sin theta):
/// h = |p_l - o|^2 - delta_s^2, constraint dh/dt >= -alpha h (continuous-time CBF).

#include "common/params/param_spec.hpp"

namespace pccbf::pipeline {

/// Section `depth_cbf_qp`.
struct DepthCbfQpConfig {
  static constexpr const char* kSection = "depth_cbf_qp";

  double alpha_hz = 1.0;  ///< alpha of dh/dt >= -alpha h, 1/s, (0, 100].
  /// l, m, (0, 2]: the look-ahead point makes both inputs appear in dh/dt (the unicycle's
  /// position alone is moved by v only).
  double lookahead_m = 0.1;
  int num_points = 20;        ///< Barriers per tick: the nearest frame points, [1, 200].
  double max_range_m = 4.0;   ///< Frame points farther from the robot are ignored, m, (0, 100].
  double k_v_hz = 1.0;        ///< Nominal v = min(v_max, k_v d) max(0, cos e), 1/s, (0, 100].
  double k_omega_hz = 1.5;    ///< Nominal omega = k_omega e (e: heading error to the goal), 1/s, (0, 100].
  double weight_omega = 0.1;  ///< QP weight of (omega - omega_nom)^2 against (v - v_nom)^2, (0, 1000].

  template <typename Archive>
  void Serialize(Archive* a) {
    using params::Range;
    using params::Unit;
    a->Visit("alpha_hz", &alpha_hz, Unit::kHz, Range::AboveTo(0, 100), "CBF class-K gain: dh/dt >= -alpha h");
    a->Visit("lookahead_m", &lookahead_m, Unit::kMeters, Range::AboveTo(0, 2),
             "Look-ahead point ahead of the base the barriers act on");
    a->Visit("num_points", &num_points, Unit::kCount, Range(1, 200), "Barriers per tick: the nearest depth points");
    a->Visit("max_range_m", &max_range_m, Unit::kMeters, Range::AboveTo(0, 100),
             "Depth points beyond this range are ignored");
    a->Visit("k_v_hz", &k_v_hz, Unit::kHz, Range::AboveTo(0, 100),
             "Nominal controller: speed gain on the goal distance");
    a->Visit("k_omega_hz", &k_omega_hz, Unit::kHz, Range::AboveTo(0, 100),
             "Nominal controller: turn-rate gain on the heading error");
    a->Visit("weight_omega", &weight_omega, Unit::kNone, Range::AboveTo(0, 1000),
             "QP weight of the turn-rate deviation");
  }

  /// No cross-field rule.
  void Validate() const {}
};

}  // namespace pccbf::pipeline
