#pragma once

/// @file
/// The forward-time-domain map of paper §III-B, eq. (1): P_FTD = P_static U P_dyn,k,
/// k = 0..N-1, organised as N + 1 KD-trees (one static, one per predicted step).
///
/// Robot and obstacles meet in the ground plane (DESIGN.md §3): only points with z in
/// [risk.band_min_z_m, risk.band_max_z_m] count, projected onto z = 0 (trees hold (x, y, 0)).
/// P_static comes from the perception stage's static occupied voxel centres. P_dyn,k is every
/// dynamic obstacle's share of P_dyn,0 moved along that obstacle's predicted centre track
/// (ObstaclePredictor); with ftd.model obs_kf all dynamic points move along the single surviving
/// track, as upstream (§4.2). A tree is rebuilt only when its points changed.
///
/// Usage, once per planner tick:
///   FtdMap ftd(configs.ftd, configs.risk);
///   ftd.Update(now_ns, perception_output);
///   KdTree3::Nearest n = ftd.static_tree().FindNearest({x, y, 0});

#include <vector>

#include <Eigen/Core>

#include "pipeline/ftd_config.hpp"
#include "pipeline/perception/kd_tree.hpp"
#include "pipeline/perception/perception_types.hpp"
#include "pipeline/planning/obstacle_predictor.hpp"
#include "pipeline/risk_points_config.hpp"

namespace pccbf::pipeline {

/// One predicted dynamic cloud P_dyn,k.
struct DynamicCloud {
  std::vector<Eigen::Vector3d> points_m;  ///< (x, y, 0) in W at step k.
  std::vector<int> track_index;           ///< Per point: index into FtdMap::tracks().
};

/// The map. Move-only (it owns the trees).
class FtdMap {
 public:
  /// The configs must have passed their Validate().
  FtdMap(const FtdConfig& ftd, const RiskPointsConfig& risk);

  /// Rebuilds the map for the tick at `now_ns` from perception's output (stamped
  /// perception.stamp_ns, <= now_ns). Feeding the same output again changes no filter.
  void Update(TimeNs now_ns, const PerceptionOutput& perception);

  int num_steps() const { return config_.num_steps; }
  /// P_static projected, (x, y, 0).
  const KdTree3& static_tree() const;
  /// P_dyn,k, k in [0, num_steps - 1].
  const DynamicCloud& dynamic_cloud(int k) const;
  const KdTree3& dynamic_tree(int k) const;
  /// The predicted tracks the dynamic clouds follow (centres at k = 0..num_steps).
  const std::vector<PredictedTrack>& tracks() const { return tracks_; }

  /// Tree builds since construction (static, dynamic), for tests and reports.
  int num_static_builds() const { return num_static_builds_; }
  int num_dynamic_builds() const { return num_dynamic_builds_; }

 private:
  FtdConfig config_;
  RiskPointsConfig risk_;
  ObstaclePredictor predictor_;
  std::vector<PredictedTrack> tracks_;
  KdTree3 static_tree_;
  std::vector<DynamicCloud> clouds_;
  std::vector<KdTree3> dynamic_trees_;
  int num_static_builds_ = 0;
  int num_dynamic_builds_ = 0;
};

}  // namespace pccbf::pipeline
