#pragma once

/// @file
/// Configuration of the control barrier functions (paper §III-C/E, eqs. 4, 6, 10, 12):
/// discrete CBF h(x_{k+1}) >= (1 - gamma) h(x_k) with
/// h = |p - o|^2 - delta^2 (squared, paper) or h = |p - o| - delta (linear, upstream §6.1).

#include "common/params/param_spec.hpp"

namespace pccbf::pipeline {

/// The barrier function's form.
enum class BarrierForm {
  kSquared,  ///< h = |p - o|^2 - delta^2 (paper eqs. 6, 10, 12).
  kLinear,   ///< h = |p - o| - delta (upstream).
};

/// Section `cbf`.
struct CbfConfig {
  static constexpr const char* kSection = "cbf";

  double gamma = 0.9;        ///< gamma of eq. (4), (0, 1] (paper §IV-A: 0.9; upstream 0.7).
  double delta_s_m = 0.271;  ///< delta_s, static safe distance, m (paper §IV-A: 0.271).
  double delta_d_m = 0.271;  ///< delta_d, dynamic safe distance, m, >= delta_s (eq. 12).
  BarrierForm barrier = BarrierForm::kSquared;
  /// Eq. (4) assumes x_0 is safe. When a point newly seen nearer than delta puts x_0 inside
  /// (h0 = h(x_0) < 0), its rows can be infeasible: the unicycle's first moves are along its
  /// current heading. With this on, each row's bound is lowered to what a robot held at x_0
  /// achieves, when that is below 0 (CbfRowLowerBound): for a static point the shifted barrier
  /// h - h0, so the robot may turn away and never gets closer than it is; for a pedestrian
  /// closing in, at least as well as stopping. Standing still is then always feasible.
  /// Upstream: off (its solves fail there and the fallback drives).
  bool use_inside_recovery = true;

  template <typename Archive>
  void Serialize(Archive* a) {
    using params::Range;
    using params::Unit;
    a->Visit("gamma", &gamma, Unit::kNone, Range::AboveTo(0, 1), "CBF decay gamma, eq. (4): h+ >= (1 - gamma) h");
    a->Visit("delta_s_m", &delta_s_m, Unit::kMeters, Range::AboveTo(0, 10), "Static safe distance delta_s, eqs. (9)-(10)");
    a->Visit("delta_d_m", &delta_d_m, Unit::kMeters, Range::AboveTo(0, 10), "Dynamic safe distance delta_d, eqs. (11)-(12)");
    a->Visit("barrier", &barrier, {{"squared", BarrierForm::kSquared}, {"linear", BarrierForm::kLinear}},
             "Barrier form: squared distance (paper) or linear distance (upstream)");
    a->Visit("use_inside_recovery", &use_inside_recovery,
             "Rows a robot held at x_0 would break are bounded by what it achieves: turn away, never closer");
  }

  /// Rule: delta_d_m >= delta_s_m (paper, after eq. 12).
  /// @throws pccbf::Error (kConfig).
  void Validate() const;
};

}  // namespace pccbf::pipeline
