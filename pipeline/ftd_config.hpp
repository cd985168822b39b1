#pragma once

/// @file
/// Configuration of the forward-time-domain map (paper §III-B, eq. 1; upstream-algorithms.md
/// §4): how dynamic obstacles are predicted over the horizon, giving P_dyn,k for k = 0..N-1.

#include "common/params/param_spec.hpp"
#include "pipeline/tracker_config.hpp"

namespace pccbf::pipeline {

/// How dynamic obstacles are predicted.
enum class PredictionModel {
  /// Paper: a constant-velocity Kalman filter per dynamic obstacle; every obstacle's points
  /// move along its own predicted track.
  kConstantVelocity,
  /// Upstream obs_kf (§4.1): a 9-state CV filter per incoming id; only the last obstacle in a
  /// message survives and all dynamic points move along its track.
  kObsKf,
};

/// Section `ftd`.
struct FtdConfig {
  static constexpr const char* kSection = "ftd";

  int num_steps = 30;        ///< Predicted steps, >= mpc.horizon (upstream 30).
  double step_s = 0.1;       ///< Time between predicted steps, s (the MPC dt; obs_kf T = 0.1).
  PredictionModel model = PredictionModel::kConstantVelocity;
  /// The prediction filter's step: real message stamps (paper) or fixed_dt_s (upstream obs_kf,
  /// which assumes 0.1 s while fed at ~30 Hz, §7.2.2).
  KalmanTimeBase time_base = KalmanTimeBase::kStamps;
  double fixed_dt_s = 0.1;   ///< Filter step when time_base is fixed, s.
  double p0 = 0.025;         ///< obs_kf initial covariance P0 = p0 I.
  double q = 8e-5;           ///< obs_kf process noise Q = q I.
  double r_pos = 8e-4;       ///< obs_kf measurement noise, position.
  double r_shape = 8e-3;     ///< obs_kf measurement noise, ellipse axes a, b.
  double r_theta = 8e-12;    ///< obs_kf measurement noise, ellipse angle.
  /// Upstream hack (§4.1): any obstacle with x beyond slot_hack_x_m is forced into one filter.
  bool use_slot_hack = false;
  double slot_hack_x_m = 10.0;  ///< The slot hack's x threshold, m.

  template <typename Archive>
  void Serialize(Archive* a) {
    using params::Range;
    using params::Unit;
    const Range kVariance = Range::AboveTo(0, 1e6);
    a->Visit("num_steps", &num_steps, Unit::kSteps, Range(1, 1000), "Predicted steps of P_dyn,k (>= mpc.horizon)");
    a->Visit("step_s", &step_s, Unit::kSeconds, Range::AboveTo(0, 10), "Time between predicted steps");
    a->Visit("model", &model, {{"constant_velocity", PredictionModel::kConstantVelocity}, {"obs_kf", PredictionModel::kObsKf}},
             "Prediction: per-obstacle CV Kalman (paper) or upstream obs_kf");
    a->Visit("time_base", &time_base, {{"stamps", KalmanTimeBase::kStamps}, {"fixed", KalmanTimeBase::kFixed}},
             "Prediction filter step: real stamps or fixed_dt_s (upstream)");
    a->Visit("fixed_dt_s", &fixed_dt_s, Unit::kSeconds, Range::AboveTo(0, 10), "Prediction filter step when fixed");
    a->Visit("p0", &p0, Unit::kNone, kVariance, "Prediction filter initial covariance P0 = p0 I");
    a->Visit("q", &q, Unit::kNone, kVariance, "Prediction filter process noise Q = q I");
    a->Visit("r_pos", &r_pos, Unit::kNone, kVariance, "Prediction filter measurement noise, position");
    a->Visit("r_shape", &r_shape, Unit::kNone, kVariance, "obs_kf measurement noise, ellipse axes");
    a->Visit("r_theta", &r_theta, Unit::kNone, kVariance, "obs_kf measurement noise, ellipse angle");
    a->Visit("use_slot_hack", &use_slot_hack, "Upstream hack: obstacles beyond slot_hack_x_m share one filter");
    a->Visit("slot_hack_x_m", &slot_hack_x_m, Unit::kMeters, Range(-1000, 1000), "x threshold of the slot hack");
  }

  /// No cross-field rule of its own (ftd.num_steps >= mpc.horizon is checked by the tree).
  void Validate() const {}
};

}  // namespace pccbf::pipeline
