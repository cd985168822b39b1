#include "pipeline/planning/obstacle_predictor.hpp"

#include <algorithm>

namespace pccbf::pipeline {
namespace {

constexpr int kUpstreamHackSlot = 5;  // obs_kf.cpp: every obstacle beyond x = 10 m goes here.

}  // namespace

ObstaclePredictor::ObstaclePredictor(const FtdConfig& config) : config_(config) {}

int ObstaclePredictor::SlotOf(const DynamicObstacle& obstacle) const {
  if (config_.model == PredictionModel::kObsKf && config_.use_slot_hack &&
      obstacle.position_m.x() > config_.slot_hack_x_m) {
    return kUpstreamHackSlot;
  }
  return obstacle.track_id;
}

void ObstaclePredictor::Step(Filter* f, double dt_s, const Eigen::Vector2d& z) const {
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F(0, 2) = dt_s;
  F(1, 3) = dt_s;
  f->x = F * f->x;
  f->P = F * f->P * F.transpose() + config_.q * Eigen::Matrix4d::Identity();
  Eigen::Matrix<double, 2, 4> H = Eigen::Matrix<double, 2, 4>::Zero();
  H(0, 0) = 1.0;
  H(1, 1) = 1.0;
  const Eigen::Matrix2d S = H * f->P * H.transpose() + config_.r_pos * Eigen::Matrix2d::Identity();
  const Eigen::Matrix<double, 4, 2> K = f->P * H.transpose() * S.inverse();
  f->x += K * (z - H * f->x);
  f->P = (Eigen::Matrix4d::Identity() - K * H) * f->P;
}

std::vector<PredictedTrack> ObstaclePredictor::Update(TimeNs now_ns, TimeNs measured_ns,
                                                      const std::vector<DynamicObstacle>& obstacles) {
  const bool paper = config_.model == PredictionModel::kConstantVelocity;
  if (measured_ns > last_measured_ns_) {
    last_measured_ns_ = measured_ns;
    for (const DynamicObstacle& o : obstacles) {
      const auto [it, is_new] = filters_.try_emplace(SlotOf(o));
      Filter& f = it->second;
      if (is_new) {
        f.x << o.position_m, (paper ? o.velocity_mps : Eigen::Vector2d::Zero());
        f.P = config_.p0 * Eigen::Matrix4d::Identity();
      } else {
        const double dt_s = config_.time_base == KalmanTimeBase::kFixed
                                ? config_.fixed_dt_s
                                : std::max(1e-3, (measured_ns - f.stamp_ns) * 1e-9);
        Step(&f, dt_s, o.position_m);
      }
      f.stamp_ns = measured_ns;
      ++f.num_measurements;
    }
    if (paper) {
      // A track that is gone takes its filter along.
      for (auto it = filters_.begin(); it != filters_.end();) {
        const bool seen = std::any_of(obstacles.begin(), obstacles.end(),
                                      [&](const DynamicObstacle& o) { return SlotOf(o) == it->first; });
        it = seen ? std::next(it) : filters_.erase(it);
      }
    }
  }

  std::vector<PredictedTrack> tracks;
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const auto found = filters_.find(SlotOf(obstacles[i]));
    if (found == filters_.end()) continue;
    const Filter& f = found->second;
    if (!paper && f.num_measurements < 2) continue;
    PredictedTrack track;
    track.track_id = obstacles[i].track_id;
    track.obstacle_index = static_cast<int>(i);
    track.measured_m = f.x.head<2>();
    track.velocity_mps = f.x.tail<2>();
    const double lead_s = config_.time_base == KalmanTimeBase::kStamps
                              ? std::max<TimeNs>(0, now_ns - f.stamp_ns) * 1e-9
                              : 0.0;
    track.centres_m.resize(config_.num_steps + 1);
    for (int k = 0; k <= config_.num_steps; ++k) {
      track.centres_m[k] = track.measured_m + (lead_s + k * config_.step_s) * track.velocity_mps;
    }
    tracks.push_back(std::move(track));
  }
  // obs_kf writes every obstacle into the same 30 slots: the last one wins (§4.1).
  if (!paper && tracks.size() > 1) tracks.erase(tracks.begin(), tracks.end() - 1);
  return tracks;
}

}  // namespace pccbf::pipeline
