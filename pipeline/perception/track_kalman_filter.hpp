#pragma once

/// @file
/// The per-track Kalman filter of the obstacle tracker (upstream-algorithms.md §3.8).
///
/// State s = (x, y, vx, vy, ax, ay) in W (m, m/s, m/s^2) with tracker.motion_model: constant
/// velocity, p += v dt and a = 0 (paper), or constant acceleration, p += v dt + a dt^2 / 2,
/// v += a dt (upstream). The measurement is the full state (H = I): the detected
/// box centre and velocity/acceleration pseudo-measurements from the track's history
/// (TrackPseudoMeasurement). P0 = p0 I, Q = diag(q_pos, q_pos, q_vel, q_vel, q_acc, q_acc),
/// R = diag(r_pos, r_pos, r_vel, r_vel, r_acc, r_acc) (tracker.* keys), its velocity and
/// acceleration entries scaled up for a track younger than its averaging window
/// (VelocityNoiseScale).
///
/// dt: the `paper` profile uses the difference of the frames' stamps, `upstream` a fixed
/// 0.033 s (tracker.time_base); KalmanStep() picks it.

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "pipeline/inputs.hpp"
#include "pipeline/tracker_config.hpp"

namespace pccbf::pipeline {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// One past entry of a track, as the pseudo-measurement needs it.
struct TrackSample {
  TimeNs stamp_ns = 0;
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();      ///< Detected box centre (x, y) in W.
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();  ///< Filter velocity after that frame.
};

/// The filter step between two frames: the stamp difference (kStamps, at least 1 ms) or
/// tracker.fixed_dt_s (kFixed).
double KalmanStep(TimeNs previous_ns, TimeNs current_ns, const TrackerConfig& config);

/// The measurement z = (x, y, vx, vy, ax, ay) for a detection centred at `center_m` at
/// `stamp_ns`, given the track's previous samples, newest first. With k = min(averaging_frames,
/// previous.size()) and `old` the sample k frames back (upstream takes its observation before
/// the current box enters the history, so its entry k - 1 is k frames back):
/// - kStamps (paper): v = (c - c_old) / (t - t_old), a = (v - v_old) / (t - t_old);
/// - kFixed (upstream): the same differences divided by fixed_dt_s * k.
/// With no previous sample, v = a = 0.
Vector6d TrackPseudoMeasurement(const Eigen::Vector2d& center_m, TimeNs stamp_ns,
                                const std::vector<TrackSample>& previous,
                                const TrackerConfig& config);

/// The factor on r_vel and r_acc for a pseudo-measurement over min(averaging_frames,
/// num_previous) frames: (averaging_frames / k)^2, averaging_frames^2 for k = 0; 1 without
/// tracker.velocity_noise_by_window.
double VelocityNoiseScale(std::size_t num_previous, const TrackerConfig& config);

/// The filter. Copyable.
class TrackKalmanFilter {
 public:
  /// Starts at `position_m` with zero velocity and acceleration, P = p0 I.
  TrackKalmanFilter(const TrackerConfig& config, const Eigen::Vector2d& position_m);

  /// Predicts over dt_s (> 0) and updates with measurement z, whose velocity and acceleration
  /// noise is R's times velocity_noise_scale (>= 1, VelocityNoiseScale).
  void Step(double dt_s, const Vector6d& z, double velocity_noise_scale = 1.0);
  /// Predicts over dt_s without a measurement (for look-ahead; the filter changes).
  void Predict(double dt_s);
  /// Sets the velocity, and the acceleration to zero: the motion a coasting track keeps.
  void SetVelocity(const Eigen::Vector2d& velocity_mps);

  const Vector6d& state() const { return x_; }
  const Matrix6d& covariance() const { return P_; }
  Eigen::Vector2d position_m() const { return x_.head<2>(); }
  Eigen::Vector2d velocity_mps() const { return x_.segment<2>(2); }
  Eigen::Matrix2d velocity_covariance() const { return P_.block<2, 2>(2, 2); }

 private:
  TrackMotionModel model_;
  Vector6d x_;
  Matrix6d P_;
  Matrix6d Q_;
  Matrix6d R_;
};

}  // namespace pccbf::pipeline
