#pragma once

/// @file
/// Configuration of the replay report (DESIGN.md §5): what counts as a near-collision, and the
/// figures of the run's metrics (run_metrics.hpp). The optional outputs (frames/, video.mp4,
/// results.bag) get their switches with the code that writes them; a switch that wrote nothing
/// would only mislead.

#include "common/params/param_spec.hpp"

namespace pccbf::analysis {

/// Section `report`.
struct ReportConfig {
  static constexpr const char* kSection = "report";

  /// A near-collision event starts when the clearance between the robot's footprint (its
  /// circumscribed circle) and the nearest obstacle point of the map (static or dynamic, in the
  /// height band) falls below this, m (analysis/near_collision.hpp).
  double near_collision_distance_m = 0.2;
  double event_merge_gap_s = 1.0;  ///< Events closer in time than this are one event, s.
  /// A dynamic obstacle first tracked less than this before the closest approach is a likely
  /// cause ("late_track"), s.
  double late_track_s = 1.0;
  /// A field /cmd_vel differing from the replayed one by more than this (m/s or rad/s) is a
  /// likely cause ("field_divergence").
  double field_divergence_tolerance = 1e-6;
  /// With ground truth, a track whose Kalman position is within this of a pedestrian's true
  /// position is that pedestrian's track; none within it is a likely cause ("not_tracked"), m.
  double track_match_m = 0.5;
  /// The goal (mpc.goal_x_m, mpc.goal_y_m) is reached when the robot's centre comes within this
  /// of it, m (0.2: as `pccbf sample` judges its runs).
  double goal_tolerance_m = 0.2;
  /// The path is resampled every this many metres of arc length before its smoothness is
  /// measured, so that the figure does not depend on the tick rate or on standing still, m.
  double smoothness_step_m = 0.1;
  /// The planner's prediction of the nearest track made this long before an event's worst tick
  /// (constant velocity, as the FTD map moves it) is compared with where the obstacle was, s.
  double prediction_lookback_s = 1.0;
  /// A prediction off by more than this is a likely cause ("prediction_off"), m.
  double prediction_error_m = 0.3;

  template <typename Archive>
  void Serialize(Archive* a) {
    using params::Range;
    using params::Unit;
    a->Visit("near_collision_distance_m", &near_collision_distance_m, Unit::kMeters, Range::AboveTo(0, 100),
             "Near-collision when footprint-to-obstacle clearance falls below this");
    a->Visit("event_merge_gap_s", &event_merge_gap_s, Unit::kSeconds, Range(0, 3600),
             "Events closer than this are merged");
    a->Visit("late_track_s", &late_track_s, Unit::kSeconds, Range(0, 3600),
             "A track younger than this at the closest approach is a likely cause");
    a->Visit("field_divergence_tolerance", &field_divergence_tolerance, Unit::kNone, Range(0, 100),
             "Field command differences above this are a likely cause");
    a->Visit("track_match_m", &track_match_m, Unit::kMeters, Range::AboveTo(0, 100),
             "With ground truth: a track within this of a pedestrian's true position is its track");
    a->Visit("goal_tolerance_m", &goal_tolerance_m, Unit::kMeters, Range::AboveTo(0, 100),
             "The goal is reached within this distance of it");
    a->Visit("smoothness_step_m", &smoothness_step_m, Unit::kMeters, Range::AboveTo(0, 10),
             "Arc-length step of the path resampled for its smoothness");
    a->Visit("prediction_lookback_s", &prediction_lookback_s, Unit::kSeconds, Range::AboveTo(0, 60),
             "How long before the worst tick the track's prediction is checked");
    a->Visit("prediction_error_m", &prediction_error_m, Unit::kMeters, Range::AboveTo(0, 100),
             "A prediction off by more than this is a likely cause");
  }

  /// No cross-field rule.
  void Validate() const {}
};

}  // namespace pccbf::analysis
