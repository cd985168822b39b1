#pragma once

/// @file
/// Near-collision events of a replay (DESIGN.md §5, issue 13), found from per-tick records.
///
/// Clearance at a tick comes from one of two sources, the same for every tick of a run:
/// - `ground_truth`, when the bag has the simulator's /sim/ ground truth: the footprint's
///   distance to the nearest static solid and the nearest pedestrian (truth_clearance.hpp);
/// - `map` otherwise: the ground-plane distance from the robot's centre x_0 to the nearest
///   point of the FTD map's P_static (static) or of P_dyn,0 (dynamic), less the robot's
///   circumscribed radius (half the footprint's diagonal). It is the map's view: a point the
///   perception missed is not measured.
///
/// An event is an interval of ticks where the clearance is below
/// report.near_collision_distance_m or the §III-D fallback drove; intervals closer than
/// report.event_merge_gap_s are one event. Its worst tick is the one of least clearance
/// (the first such). Its obstacle is what was nearest at the worst tick: "static", or the
/// dynamic obstacle with its track id (with ground truth: the pedestrian, with the track whose
/// Kalman position lies within report.track_match_m of its true position, if one does).
///
/// Likely causes, each with its evidence, in this order:
/// - `not_tracked` (ground truth only): the pedestrian was nearest, but no track matched it at
///   the worst tick;
/// - `late_track`: the dynamic obstacle was first tracked only T s before the worst tick
///   (T < report.late_track_s);
/// - `track_reborn`: during the event the obstacle nearest to the robot lost its track and a
///   new id took its place;
/// - `prediction_off`: the planner's prediction of the nearest track, made
///   report.prediction_lookback_s before the worst tick (its Kalman position moved at its
///   Kalman velocity), missed where the obstacle was at the worst tick (ground truth's
///   pedestrian, else the track's own position) by more than report.prediction_error_m;
/// - `unrisked_map_point`: at a tick of the event, the map point nearest to the robot lay
///   within delta_s of it, yet no static risk point lay within a voxel (map.resolution_m) of
///   that point: the risk-point detection left it out of the constraints;
/// - `fallback`: the planner failed at N ticks, and what the fallback (mpc.fallback) commanded
///   at each: the last plan's inputs driven on, the robot stopped, or zero before any plan;
/// - `field_divergence`: the bag's /cmd_vel differed from the replayed command by up to X
///   during the event.
///
/// Everything here is deterministic: no wall time enters a record.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "analysis/parameters.hpp"
#include "analysis/planner_tick.hpp"

namespace pccbf::analysis {

/// What the fallback commanded at a tick whose solve failed.
enum class FallbackCommand {
  kNone,          ///< The solve did not fail (or the tick did not plan).
  kPreviousPlan,  ///< mpc.fallback previous_plan: the last success's input for now.
  kBrake,         ///< mpc.fallback brake: that input's turn rate, zero speed.
  kZero,          ///< No success yet: the zero command.
};

/// What a tick contributes to the events.
struct TickRecord {
  TimeNs time_ns = 0;
  std::uint64_t tick = 0;
  bool planned = false;
  FallbackCommand fallback = FallbackCommand::kNone;
  bool fell_back() const { return fallback != FallbackCommand::kNone; }
  /// Clearances as in the file comment, m; +infinity when there is no such point.
  double static_clearance_m = std::numeric_limits<double>::infinity();
  double dynamic_clearance_m = std::numeric_limits<double>::infinity();
  int nearest_track_id = -1;          ///< The dynamic obstacle nearest to x_0, or -1.
  TimeNs nearest_track_first_ns = 0;  ///< When that track was first seen by a planner tick.
  /// |replayed - field| command difference (the larger of v in m/s and omega in rad/s); NaN
  /// without a field record.
  double field_diff = std::numeric_limits<double>::quiet_NaN();
  // For the report's plots and scrubber:
  std::string status;  ///< SolveStatusName, or the skip reason.
  double v_mps = 0.0;  ///< The replayed command.
  double omega_radps = 0.0;
  double min_cbf_margin = std::numeric_limits<double>::infinity();  ///< As PlanFigures.
  double solve_ms = 0.0;                                            ///< Wall time (reports only, never in report.json).
  /// The bag's pose at the tick, when it planned (for the run's metrics, run_metrics.hpp).
  bool has_pose = false;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  /// Ground truth at the tick (PlannerTick::truth); has_truth is false without it.
  bool has_truth = false;
  double truth_static_clearance_m = std::numeric_limits<double>::infinity();
  double truth_pedestrian_clearance_m = std::numeric_limits<double>::infinity();
  std::string truth_static;      ///< The nearest static solid's name, or "".
  std::string truth_pedestrian;  ///< The nearest pedestrian's name, or "".
  /// The track matched to that pedestrian (the nearest whose Kalman position is within
  /// report.track_match_m of its true position), or -1, and when it was first seen.
  int truth_track_id = -1;
  TimeNs truth_track_first_ns = 0;
  /// The true position of that pedestrian, when there is one.
  Eigen::Vector2d truth_pedestrian_position_m = Eigen::Vector2d::Zero();
  /// Every track at the tick: its Kalman position and velocity, by track id.
  std::map<int, std::pair<Eigen::Vector2d, Eigen::Vector2d>> tracks;
  /// When the map point nearest to x_0 lay within delta_s and no static risk point was within a
  /// voxel of it: its distance from x_0 and its position; +infinity otherwise.
  double unrisked_point_distance_m = std::numeric_limits<double>::infinity();
  Eigen::Vector2d unrisked_point_m = Eigen::Vector2d::Zero();
};

/// Where a run's clearances come from (file comment).
enum class ClearanceSource { kMap, kGroundTruth };

/// "map" or "ground_truth".
const char* ClearanceSourceName(ClearanceSource source);

/// kGroundTruth when any record has ground truth, else kMap.
ClearanceSource ClearanceSourceOf(const std::vector<TickRecord>& records);

/// The clearance of a tick under `source`, m: the smaller of its static and dynamic ones;
/// +infinity when nothing was measured.
double ClearanceOf(const TickRecord& record, ClearanceSource source);

/// Collects the records of a run's planner ticks (use as the planner hook).
class TickRecorder {
 public:
  explicit TickRecorder(const Parameters& parameters);
  void Record(const PlannerTick& tick);
  const std::vector<TickRecord>& records() const { return records_; }

 private:
  // Copies the ground truth into `r` and matches a track to its pedestrian.
  void RecordTruth(const TruthClearance& truth, const pipeline::PerceptionOutput* perception, TickRecord* r) const;
  // Finds the map point within delta_s of x_0 that no static risk point covers, if any.
  void RecordUnriskedPoint(const PlannerTick& tick, const Eigen::Vector2d& x0, TickRecord* r) const;

  double footprint_radius_m_;
  double track_match_m_;
  double delta_s_m_;
  double voxel_m_;
  pipeline::FallbackRule fallback_rule_;
  std::map<int, TimeNs> first_seen_;  // Track id -> the first planner tick that saw it.
  std::vector<TickRecord> records_;
};

struct EventCause {
  std::string code;      ///< not_tracked, late_track, track_reborn, fallback, field_divergence.
  std::string evidence;  ///< One sentence with the figures.
};

struct NearCollisionEvent {
  TimeNs start_ns = 0;
  TimeNs end_ns = 0;
  TimeNs worst_ns = 0;
  std::uint64_t worst_tick = 0;
  double min_clearance_m = 0.0;
  ClearanceSource clearance_source = ClearanceSource::kMap;  ///< Where min_clearance_m comes from.
  std::string obstacle;                                      ///< "static" or "dynamic".
  int track_id = -1;                                         ///< The dynamic obstacle's track id, or -1.
  /// With ground truth, what it was: the pedestrian's name or the static solid's ("table 0");
  /// else "".
  std::string name;
  std::vector<EventCause> causes;
};

/// The events of `records` (in tick order) under `config`.
std::vector<NearCollisionEvent> FindNearCollisions(const std::vector<TickRecord>& records, const ReportConfig& config);

}  // namespace pccbf::analysis
