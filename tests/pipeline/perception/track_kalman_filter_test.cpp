#include "pipeline/perception/track_kalman_filter.hpp"

#include <algorithm>

#include <gtest/gtest.h>

namespace pccbf::pipeline {
namespace {

// Feeds a target moving at constant velocity through the filter the way the tracker does:
// pseudo-measurements from the history, dt from the stamps.
// *peak_speed_mps, when given, gets the highest speed the filter estimated on the way.
TrackKalmanFilter Follow(const Eigen::Vector2d& start, const Eigen::Vector2d& velocity,
                         TimeNs period_ns, int frames, const TrackerConfig& config,
                         double* peak_speed_mps = nullptr) {
  TrackKalmanFilter kf(config, start);
  std::vector<TrackSample> previous;  // newest first
  previous.push_back({0, start, Eigen::Vector2d::Zero()});
  for (int f = 1; f < frames; ++f) {
    const TimeNs t = f * period_ns;
    const Eigen::Vector2d c = start + velocity * (t * 1e-9);
    const Vector6d z = TrackPseudoMeasurement(c, t, previous, config);
    kf.Step(KalmanStep(previous.front().stamp_ns, t, config), z, VelocityNoiseScale(previous.size(), config));
    previous.insert(previous.begin(), {t, c, kf.velocity_mps()});
    if (peak_speed_mps != nullptr) *peak_speed_mps = std::max(*peak_speed_mps, kf.velocity_mps().norm());
  }
  return kf;
}

TEST(TrackKalmanFilter, AYoungTracksShiftingCentreIsNotReadAsSpeed) {
  // A walker emerging from behind a pillar: his second box's centre is 0.14 m from his first,
  // 1/15 s later, because more of him is in view, and then it stays. Taken at face value the
  // one-frame difference reads 2.1 m/s; scaled by the window it is trusted 81 times less.
  for (const bool by_window : {true, false}) {
    TrackerConfig config;
    config.averaging_frames = 9;
    config.velocity_noise_by_window = by_window;
    EXPECT_DOUBLE_EQ(VelocityNoiseScale(1, config), by_window ? 81.0 : 1.0);
    EXPECT_DOUBLE_EQ(VelocityNoiseScale(3, config), by_window ? 9.0 : 1.0);
    EXPECT_DOUBLE_EQ(VelocityNoiseScale(20, config), 1.0);
    const Eigen::Vector2d first(10.35, -0.56), second(10.21, -0.56);
    TrackKalmanFilter kf(config, first);
    const std::vector<TrackSample> previous = {{0, first, Eigen::Vector2d::Zero()}};
    const TimeNs t = 66'666'667;
    kf.Step(KalmanStep(0, t, config), TrackPseudoMeasurement(second, t, previous, config),
            VelocityNoiseScale(previous.size(), config));
    if (by_window) {
      EXPECT_LT(kf.velocity_mps().norm(), 0.5);
    } else {
      EXPECT_GT(kf.velocity_mps().norm(), 1.0);
    }
  }
}

TEST(TrackKalmanFilter, ConstantVelocityTargetGivesItsVelocity) {
  // 1.0 m/s along x and -0.4 m/s along y, frames every 1/15 s (a ZED2i at 15 Hz), 60 frames.
  const TrackerConfig config;  // paper: stamps
  const Eigen::Vector2d v(1.0, -0.4);
  const TrackKalmanFilter kf = Follow({2.0, 1.0}, v, 66'666'667, 60, config);
  EXPECT_NEAR(kf.velocity_mps().x(), 1.0, 0.02);
  EXPECT_NEAR(kf.velocity_mps().y(), -0.4, 0.02);
  EXPECT_NEAR(kf.position_m().x(), 2.0 + 59 / 15.0, 0.02);
  EXPECT_NEAR(kf.state()[4], 0.0, 0.05);  // no acceleration
  EXPECT_GT(kf.velocity_covariance()(0, 0), 0.0);
  EXPECT_LT(kf.velocity_covariance()(0, 0), 0.3);
}

TEST(TrackKalmanFilter, ConstantVelocityDoesNotOvershootAWalkerItPicksUp) {
  // A track starts at rest on a walker at 1 m/s. The acceleration pseudo-measurement of the
  // constant-acceleration model (upstream) drives the estimate well past 1 m/s; the paper's
  // constant-velocity model approaches it from below.
  TrackerConfig config;
  ASSERT_EQ(config.motion_model, TrackMotionModel::kConstantVelocity);
  double cv_peak = 0.0;
  const TrackKalmanFilter cv = Follow({0.0, 0.0}, {1.0, 0.0}, 66'666'667, 45, config, &cv_peak);
  EXPECT_LE(cv_peak, 1.05);
  EXPECT_NEAR(cv.velocity_mps().x(), 1.0, 0.02);
  EXPECT_EQ(cv.state().tail<2>(), Eigen::Vector2d::Zero());
  config.motion_model = TrackMotionModel::kConstantAcceleration;
  config.velocity_noise_by_window = false;  // Upstream's filter.
  double ca_peak = 0.0;
  Follow({0.0, 0.0}, {1.0, 0.0}, 66'666'667, 45, config, &ca_peak);
  EXPECT_GT(ca_peak, 1.2);
}

TEST(TrackKalmanFilter, FixedStepMisjudgesSpeedAtOtherFrameRates) {
  // upstream assumes 0.033 s per frame; at 15 Hz the pseudo-measurement reads 10 frames of
  // motion over 10 x 0.033 s: (10 / 15 m) / 0.33 s = 2.02 m/s for 1 m/s.
  TrackerConfig config;
  config.time_base = KalmanTimeBase::kFixed;
  const TrackKalmanFilter kf = Follow({0.0, 0.0}, {1.0, 0.0}, 66'666'667, 80, config);
  EXPECT_NEAR(kf.velocity_mps().x(), (10.0 / 15.0) / (10 * 0.033), 0.05);
}

TEST(TrackKalmanFilter, FixedStepReadsTheTrueSpeedAtItsOwnRateFromTheSecondFrame) {
  // Frames every 0.033 s of a 1 m/s walker: k frames of motion over k steps, from k = 1 on
  // (not 0.50, 0.67, ... 0.90 m/s, which k - 1 frames over k steps would read).
  TrackerConfig config;
  config.time_base = KalmanTimeBase::kFixed;
  std::vector<TrackSample> previous;
  for (int f = 0; f < 12; ++f) {
    const TimeNs t = f * 33'000'000;
    const Eigen::Vector2d c(0.033 * f, 0.0);
    if (f > 0) {
      EXPECT_NEAR(TrackPseudoMeasurement(c, t, previous, config)[2], 1.0, 1e-9) << f;
    }
    previous.insert(previous.begin(), {t, c, {1.0, 0.0}});
  }
}

TEST(TrackKalmanFilter, PseudoMeasurementUsesTheAveragingWindow) {
  TrackerConfig config;
  config.averaging_frames = 3;
  // Samples 1, 2, 3 frames back at 0.1 s steps; k = 3 reaches the sample 3 frames back.
  const std::vector<TrackSample> previous = {{200'000'000, {0.2, 0.0}, {1.0, 0.0}},
                                             {100'000'000, {0.1, 0.0}, {0.5, 0.0}},
                                             {0, {0.0, 0.0}, {0.0, 0.0}}};
  const Vector6d z = TrackPseudoMeasurement({0.5, 0.1}, 300'000'000, previous, config);
  EXPECT_NEAR(z[2], 0.5 / 0.3, 1e-9);
  EXPECT_NEAR(z[3], 0.1 / 0.3, 1e-9);
  EXPECT_NEAR(z[4], (0.5 / 0.3 - 0.0) / 0.3, 1e-9);
  const Vector6d first = TrackPseudoMeasurement({0.5, 0.1}, 0, {}, config);
  EXPECT_EQ(first.tail<4>(), Eigen::Vector4d::Zero());
  EXPECT_DOUBLE_EQ(KalmanStep(0, 50'000'000, config), 0.05);
}

}  // namespace
}  // namespace pccbf::pipeline
