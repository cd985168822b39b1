#include "pipeline/planning/ftd_map.hpp"

#include <utility>

#include "common/error.hpp"

namespace pccbf::pipeline {
namespace {

bool InBand(const Eigen::Vector3d& p, const RiskPointsConfig& risk) {
  return p.z() >= risk.band_min_z_m && p.z() <= risk.band_max_z_m;
}

// Replaces *tree with one over `points` unless it already holds exactly these points.
bool RebuildIfChanged(std::vector<Eigen::Vector3d> points, KdTree3* tree) {
  if (points == tree->points()) return false;
  *tree = KdTree3(std::move(points));
  return true;
}

}  // namespace

FtdMap::FtdMap(const FtdConfig& ftd, const RiskPointsConfig& risk)
    : config_(ftd), risk_(risk), predictor_(ftd), static_tree_({}) {
  clouds_.resize(config_.num_steps);
  for (int k = 0; k < config_.num_steps; ++k) dynamic_trees_.emplace_back(std::vector<Eigen::Vector3d>{});
}

const KdTree3& FtdMap::static_tree() const { return static_tree_; }

const DynamicCloud& FtdMap::dynamic_cloud(int k) const {
  PCCBF_DEMAND(k >= 0 && k < config_.num_steps);
  return clouds_[k];
}

const KdTree3& FtdMap::dynamic_tree(int k) const {
  PCCBF_DEMAND(k >= 0 && k < config_.num_steps);
  return dynamic_trees_[k];
}

void FtdMap::Update(TimeNs now_ns, const PerceptionOutput& perception) {
  std::vector<Eigen::Vector3d> static_points;
  static_points.reserve(perception.static_occupied_W.size());
  for (const Eigen::Vector3d& p : perception.static_occupied_W) {
    if (InBand(p, risk_)) static_points.emplace_back(p.x(), p.y(), 0.0);
  }
  if (RebuildIfChanged(std::move(static_points), &static_tree_)) ++num_static_builds_;

  tracks_ = predictor_.Update(now_ns, perception.stamp_ns, perception.dynamic_obstacles);

  // The points of P_dyn,0 and the track each follows (-1: none, it stays where it is).
  std::vector<Eigen::Vector3d> base;
  std::vector<int> owner;
  if (config_.model == PredictionModel::kObsKf) {
    const int track = tracks_.empty() ? -1 : 0;
    for (const Eigen::Vector3d& p : perception.dynamic_points_W) {
      if (!InBand(p, risk_)) continue;
      base.emplace_back(p.x(), p.y(), 0.0);
      owner.push_back(track);
    }
  } else {
    for (std::size_t t = 0; t < tracks_.size(); ++t) {
      const DynamicObstacle& o = perception.dynamic_obstacles[tracks_[t].obstacle_index];
      for (const Eigen::Vector3d& p : o.points_W) {
        if (!InBand(p, risk_)) continue;
        base.emplace_back(p.x(), p.y(), 0.0);
        owner.push_back(static_cast<int>(t));
      }
    }
  }
  for (int k = 0; k < config_.num_steps; ++k) {
    DynamicCloud cloud;
    cloud.points_m.reserve(base.size());
    for (std::size_t i = 0; i < base.size(); ++i) {
      Eigen::Vector3d p = base[i];
      if (owner[i] >= 0) {
        const PredictedTrack& track = tracks_[owner[i]];
        p.head<2>() += track.centres_m[k] - track.measured_m;
      }
      cloud.points_m.push_back(p);
    }
    cloud.track_index = owner;
    if (RebuildIfChanged(cloud.points_m, &dynamic_trees_[k])) ++num_dynamic_builds_;
    clouds_[k] = std::move(cloud);
  }
}

}  // namespace pccbf::pipeline
