#pragma once

/// @file
/// Configuration of the bag-time scheduler (DESIGN.md §2; upstream-algorithms.md §1.5): the
/// timer periods of the live system's callbacks, the planner timing mode, and how a pose is
/// looked up for a tick. The replay window (start, duration) is a command-line flag, not a
/// parameter.

#include "common/params/param_spec.hpp"

namespace pccbf::replay {

/// Where planner ticks fall.
enum class PlannerTiming {
  kNominal,   ///< Every planner_period_s, phase-locked to the first depth frame.
  kRecorded,  ///< At the receive times of the field planner's /cmd_vel messages.
};

/// How the robot pose for a tick is taken from odometry.
enum class PoseLookup {
  kInterpolate,   ///< Interpolated between the odometry samples around the tick.
  kLatestBefore,  ///< The latest sample received up to the tick (what a live callback sees).
};

/// Section `scheduler`.
struct SchedulerConfig {
  static constexpr const char* kSection = "scheduler";

  double detection_period_s = 0.033;       ///< Detector detection timer, s (paper: 33 Hz).
  double tracking_period_s = 0.033;        ///< Detector tracking timer, s.
  double classification_period_s = 0.033;  ///< Detector classification timer, s.
  double prediction_period_s = 0.033;      ///< Dynamic obstacle output to the predictor, s.
  double free_map_period_s = 0.033;        ///< Removal of dynamic regions from the map, s.
  double map_update_period_s = 0.05;       ///< Occupancy map update, s.
  double static_risk_period_s = 0.1;       ///< Static risk points, s.
  double planner_period_s = 0.1;           ///< NMPC planner, s (paper: 10 Hz).
  PlannerTiming timing = PlannerTiming::kNominal;
  PoseLookup pose_lookup = PoseLookup::kLatestBefore;
  /// A stage tick is skipped (and counted) when the odometry sample nearest to the depth
  /// frame's stamp is farther from it than this, s, [0, 10]: a pose from another clock or
  /// from before a gap in odometry would put the frame's points in the wrong place.
  double max_pose_gap_s = 0.2;

  template <typename Archive>
  void Serialize(Archive* a) {
    using params::Range;
    using params::Unit;
    const Range kPeriod = Range::AboveTo(0, 10);
    a->Visit("detection_period_s", &detection_period_s, Unit::kSeconds, kPeriod, "Detection timer period (paper 33 Hz)");
    a->Visit("tracking_period_s", &tracking_period_s, Unit::kSeconds, kPeriod, "Tracking timer period");
    a->Visit("classification_period_s", &classification_period_s, Unit::kSeconds, kPeriod, "Classification timer period");
    a->Visit("prediction_period_s", &prediction_period_s, Unit::kSeconds, kPeriod, "Dynamic obstacle output to the predictor");
    a->Visit("free_map_period_s", &free_map_period_s, Unit::kSeconds, kPeriod, "Dynamic-region removal from the static map");
    a->Visit("map_update_period_s", &map_update_period_s, Unit::kSeconds, kPeriod, "Occupancy map update period");
    a->Visit("static_risk_period_s", &static_risk_period_s, Unit::kSeconds, kPeriod, "Static risk point period");
    a->Visit("planner_period_s", &planner_period_s, Unit::kSeconds, kPeriod, "Planner period (paper 10 Hz)");
    a->Visit("timing", &timing, {{"nominal", PlannerTiming::kNominal}, {"recorded", PlannerTiming::kRecorded}},
             "Planner ticks: nominal periods or the recorded /cmd_vel times");
    a->Visit("pose_lookup", &pose_lookup, {{"interpolate", PoseLookup::kInterpolate}, {"latest_before", PoseLookup::kLatestBefore}},
             "Pose of a tick: interpolated or the latest odometry before it");
    a->Visit("max_pose_gap_s", &max_pose_gap_s, Unit::kSeconds, Range(0, 10),
             "Skip a tick when the nearest pose is farther than this from the depth stamp");
  }

  /// No cross-field rule (every period is positive by its range).
  void Validate() const {}
};

}  // namespace pccbf::replay
