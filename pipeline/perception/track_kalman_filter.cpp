#include "pipeline/perception/track_kalman_filter.hpp"

#include <algorithm>

#include <Eigen/Cholesky>

#include "common/error.hpp"

namespace pccbf::pipeline {

double KalmanStep(TimeNs previous_ns, TimeNs current_ns, const TrackerConfig& config) {
  if (config.time_base == KalmanTimeBase::kFixed) return config.fixed_dt_s;
  return std::max(1e-3, static_cast<double>(current_ns - previous_ns) * 1e-9);
}

Vector6d TrackPseudoMeasurement(const Eigen::Vector2d& center_m, TimeNs stamp_ns,
                                const std::vector<TrackSample>& previous,
                                const TrackerConfig& config) {
  Vector6d z = Vector6d::Zero();
  z.head<2>() = center_m;
  const int k = std::min<int>(config.averaging_frames, static_cast<int>(previous.size()));
  if (k < 1) return z;
  const TrackSample& old = previous[k - 1];  // k frames back.
  double interval_s = 0.0;
  if (config.time_base == KalmanTimeBase::kFixed) {
    interval_s = config.fixed_dt_s * k;
  } else {
    interval_s = std::max(1e-3, static_cast<double>(stamp_ns - old.stamp_ns) * 1e-9);
  }
  const Eigen::Vector2d v = (center_m - old.center_m) / interval_s;
  z.segment<2>(2) = v;
  z.segment<2>(4) = (v - old.velocity_mps) / interval_s;
  return z;
}

double VelocityNoiseScale(std::size_t num_previous, const TrackerConfig& config) {
  if (!config.velocity_noise_by_window) return 1.0;
  const double k = static_cast<double>(std::min<std::size_t>(config.averaging_frames, num_previous));
  const double window = static_cast<double>(config.averaging_frames) / std::max(1.0, k);
  return window * window;
}

TrackKalmanFilter::TrackKalmanFilter(const TrackerConfig& config,
                                     const Eigen::Vector2d& position_m)
    : model_(config.motion_model) {
  x_ = Vector6d::Zero();
  x_.head<2>() = position_m;
  P_ = config.p0 * Matrix6d::Identity();
  Vector6d q, r;
  q << config.q_pos, config.q_pos, config.q_vel, config.q_vel, config.q_acc, config.q_acc;
  r << config.r_pos, config.r_pos, config.r_vel, config.r_vel, config.r_acc, config.r_acc;
  Q_ = q.asDiagonal();
  R_ = r.asDiagonal();
}

void TrackKalmanFilter::SetVelocity(const Eigen::Vector2d& velocity_mps) {
  x_.segment<2>(2) = velocity_mps;
  x_.segment<2>(4).setZero();
}

void TrackKalmanFilter::Predict(double dt_s) {
  PCCBF_DEMAND(dt_s > 0.0);
  Matrix6d F = Matrix6d::Identity();
  for (int i = 0; i < 2; ++i) {
    F(i, 2 + i) = dt_s;
    if (model_ == TrackMotionModel::kConstantAcceleration) {
      F(i, 4 + i) = 0.5 * dt_s * dt_s;
      F(2 + i, 4 + i) = dt_s;
    } else {
      F(4 + i, 4 + i) = 0.0;  // No acceleration state: with P's rows zero, its measurement is ignored.
    }
  }
  x_ = F * x_;
  P_ = F * P_ * F.transpose() + Q_;
  if (model_ == TrackMotionModel::kConstantVelocity) P_.bottomRightCorner<2, 2>().setZero();
}

void TrackKalmanFilter::Step(double dt_s, const Vector6d& z, double velocity_noise_scale) {
  PCCBF_DEMAND(velocity_noise_scale >= 1.0);
  Predict(dt_s);
  // H = I: S = P + R, K = P S^-1.
  Matrix6d S = P_ + R_;
  S.bottomRightCorner<4, 4>() += (velocity_noise_scale - 1.0) * R_.bottomRightCorner<4, 4>();
  const Matrix6d K = S.ldlt().solve(P_).transpose();  // P symmetric: (S^-1 P)^T = P S^-1.
  x_ += K * (z - x_);
  P_ = (Matrix6d::Identity() - K) * P_;
  P_ = 0.5 * (P_ + P_.transpose());
}

}  // namespace pccbf::pipeline
