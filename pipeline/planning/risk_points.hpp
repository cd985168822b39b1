#pragma once

/// @file
/// Risk-point identification of paper §III-E (eqs. 9-12; upstream-algorithms.md §4.2, §5,
/// §6.2-§6.3): which points of the FTD map become CBF constraints this tick.
///
/// All detections look at `previous`: the last successful prediction aligned to this tick,
/// p_0..p_N, p_k the predicted position at time t + k dt (ticks at dt apart: the previous
/// solution shifted by one step, the paper's x_{t-1+k|t-1} read at the same time).
///
/// Static (eq. 9, risk.static_detection barrier): forward detection takes the first step k whose
/// nearest static point s_k has |p_k - s_k|^2 - delta_s^2 <= 0, inverse detection the last such
/// step; both s_k become risk points and enter the historical set. Upstream's thresholds
/// (§5): forward |p_k - s_k| < forward_threshold_m, inverse < inverse_threshold_m, plus the
/// options risk.inverse_second_half_only, use_nearest_step1_point, use_occupied_state_point.
/// risk.use_last_step off ignores step N, as upstream ignores slot 30.
///
/// Historical set: detected static points accumulate; with risk.history_dedup a point whose
/// history_dedup_cell_m cell already holds one is not added again. A point is dropped when the
/// removal rule (IsHistoryPointValid) fails.
///
/// Dynamic (risk.dynamic_source point_cloud, eq. 11): at each step k the point q of P_dyn,k
/// nearest to p_k is a risk point when |p_k - q|^2 - delta_d^2 < 0. Its CBF row pairs step k with
/// q and step k + 1 with q moved along its obstacle's track. With risk.dynamic_rows whole_track
/// (ours), a track that breaks eq. (11) at any step, or did within risk.dynamic_hold_s, gives
/// such a row at every step: its point nearest p_k. kf_centre (upstream §6.3): every
/// predicted track gives the rows h(x_{k+1}; c_{k+2}) >= (1 - gamma) h(x_k; c_{k+1}),
/// k = 0..N-2, c_i its centre at step i, whatever the distance.

#include <cstdint>
#include <map>
#include <vector>

#include <Eigen/Core>

#include "pipeline/cbf_config.hpp"
#include "pipeline/perception/kd_tree.hpp"
#include "pipeline/planning/ftd_map.hpp"
#include "pipeline/planning/planning_types.hpp"
#include "pipeline/risk_points_config.hpp"

namespace pccbf::pipeline {

/// The static risk points of one tick: forward and inverse hits, and upstream's extras
/// (kNearestStep1, kOccupiedState) when configured. `previous` holds p_0..p_N (N >= 1);
/// `voxel_size_m` is the map resolution (the occupied-state test and its 0.05 m grid, half a
/// voxel). Empty when the tree is empty.
std::vector<RiskPoint> DetectStaticRiskPoints(const std::vector<Eigen::Vector2d>& previous,
                                              const KdTree3& static_tree,
                                              const RiskPointsConfig& risk, const CbfConfig& cbf,
                                              double voxel_size_m);

/// The ids of the tracks whose predicted points come nearer than delta_d to `previous` at some
/// step 0..horizon-1 (eq. 11 broken), ascending. `previous` holds p_0..p_N, N = horizon.
std::vector<std::int64_t> TracksBreakingEq11(const std::vector<Eigen::Vector2d>& previous,
                                             const FtdMap& ftd, int horizon, const CbfConfig& cbf);

/// The dynamic risk points of one tick (see the file comment), for steps 0..horizon-1.
/// `previous` holds p_0..p_N with N = horizon <= ftd.num_steps(). With risk.dynamic_rows
/// whole_track, each track breaking eq. (11) and each of `held_tracks` (ids, ascending; see
/// DynamicTrackMemory) gives its point nearest p_k at every step k (kDynamicTrack); points of
/// no track keep the per-step rule.
std::vector<RiskPoint> DetectDynamicRiskPoints(const std::vector<Eigen::Vector2d>& previous,
                                               const FtdMap& ftd, int horizon,
                                               const RiskPointsConfig& risk, const CbfConfig& cbf,
                                               const std::vector<std::int64_t>& held_tracks = {});

/// Whether historical point `o` stays, for a robot at `robot`:
/// - behind_robot (paper profile): |o - p| <= history_max_range_m and
///   (o - p) . (cos theta, sin theta) >= -history_margin_m, i.e. the point is not more than
///   the margin behind the robot along its heading. The robot does not reverse
///   (robot.min_linear_mps = 0), so its heading is its driving direction, whatever way it faces.
/// - x_ahead (upstream §6.2): o.x >= x_robot + history_margin_m (only right for +x missions).
bool IsHistoryPointValid(const Eigen::Vector2d& o, const UnicycleState& robot,
                         const RiskPointsConfig& risk);

/// The de-duplication key of a point: its history_dedup_cell_m cell, packed.
std::int64_t CellKey(const Eigen::Vector2d& p, double cell_m);

/// The historical static risk-point set x*_his (§III-E). Copyable.
class RiskHistory {
 public:
  explicit RiskHistory(const RiskPointsConfig& risk);

  /// Adds this tick's forward, inverse and occupied-state points (others are ignored); points
  /// held from earlier ticks read source kHistory and step -1 from now on.
  void Add(const std::vector<RiskPoint>& detected);
  /// Drops every point that fails IsHistoryPointValid for `robot`.
  void Prune(const UnicycleState& robot);

  const std::vector<RiskPoint>& points() const { return points_; }

 private:
  RiskPointsConfig risk_;
  std::vector<RiskPoint> points_;
};

/// The tracks whole-track rows keep constraining (risk.dynamic_hold_s): each one noted as
/// breaking eq. (11) within the hold. Copyable.
class DynamicTrackMemory {
 public:
  explicit DynamicTrackMemory(const RiskPointsConfig& risk);

  /// Notes that `track_ids` broke eq. (11) at `now_ns`, and forgets tracks past the hold.
  void Note(const std::vector<std::int64_t>& track_ids, TimeNs now_ns);
  /// The ids noted within the hold before `now_ns`, ascending.
  std::vector<std::int64_t> Held(TimeNs now_ns) const;

 private:
  TimeNs hold_ns_;
  std::map<std::int64_t, TimeNs> last_noted_ns_;
};

}  // namespace pccbf::pipeline
