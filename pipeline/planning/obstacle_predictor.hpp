#pragma once

/// @file
/// The prediction filters of the FTD map (paper §III-B; upstream-algorithms.md §4.1): one
/// constant-velocity Kalman filter per dynamic obstacle, fed with the tracked centres, rolled
/// forward over the horizon.
///
/// Filter: state (x, y, vx, vy) in W, x += dt vx, y += dt vy; measurement (x, y);
/// P0 = ftd.p0 I, Q = ftd.q I, R = ftd.r_pos I. (Upstream's 9-state obs_kf has the same
/// position-velocity block; its ellipse states never reach the planner.) dt is the difference
/// of the perception stamps (ftd.time_base stamps, at least 1 ms) or ftd.fixed_dt_s (fixed:
/// upstream's T = 0.1 s while fed at ~30 Hz, so its speed estimate is about a third of the truth).
///
/// ftd.model:
/// - constant_velocity (paper): a filter per track id, started at the first centre with the
///   tracker's velocity, dropped when its track disappears; every obstacle has a prediction.
/// - obs_kf (upstream §4.1): filters start with zero velocity and give no prediction on their
///   first measurement; with ftd.use_slot_hack, every obstacle beyond slot_hack_x_m shares the
///   filter of id 5; filters are never dropped; only the last obstacle of the tick with a
///   prediction survives.

#include <map>
#include <vector>

#include <Eigen/Core>

#include "pipeline/ftd_config.hpp"
#include "pipeline/perception/perception_types.hpp"

namespace pccbf::pipeline {

/// One obstacle's predicted centre track.
struct PredictedTrack {
  int track_id = -1;           ///< The DynamicObstacle's id.
  int obstacle_index = -1;     ///< Index into the tick's PerceptionOutput::dynamic_obstacles.
  Eigen::Vector2d measured_m = Eigen::Vector2d::Zero();   ///< Filter position at its update, W.
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero(); ///< Filter velocity, W.
  /// Centres at the FTD steps k = 0..num_steps (num_steps + 1 entries), W.
  std::vector<Eigen::Vector2d> centres_m;
};

/// The filters. Copyable.
class ObstaclePredictor {
 public:
  explicit ObstaclePredictor(const FtdConfig& config);

  /// Feeds the tick's obstacles (measured at `measured_ns`) once: a call with a stamp not newer
  /// than the last one fed changes no filter. Then predicts the centres at the FTD steps,
  /// starting at `now_ns` (stamps: extrapolated from the measurement time to now; fixed:
  /// upstream's c_k = p + k T v from the last update).
  std::vector<PredictedTrack> Update(TimeNs now_ns, TimeNs measured_ns,
                                     const std::vector<DynamicObstacle>& obstacles);

 private:
  struct Filter {
    Eigen::Vector4d x = Eigen::Vector4d::Zero();
    Eigen::Matrix4d P = Eigen::Matrix4d::Identity();
    TimeNs stamp_ns = 0;
    int num_measurements = 0;
  };
  int SlotOf(const DynamicObstacle& obstacle) const;
  void Step(Filter* filter, double dt_s, const Eigen::Vector2d& z) const;

  FtdConfig config_;
  std::map<int, Filter> filters_;  // by slot (the track id, or upstream's slot hack)
  TimeNs last_measured_ns_ = -1;
};

}  // namespace pccbf::pipeline
