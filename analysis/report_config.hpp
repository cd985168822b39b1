#pragma once

/// @file
/// Configuration of the replay report (DESIGN.md §5): what counts as a near-collision. The
/// optional outputs (frames/, video.mp4, results.bag) get their switches with the code that
/// writes them; a switch that wrote nothing would only mislead.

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

  template <typename Archive>
  void Serialize(Archive* a) {
    using params::Range;
    using params::Unit;
    a->Visit("near_collision_distance_m", &near_collision_distance_m, Unit::kMeters, Range::AboveTo(0, 100),
             "Near-collision when footprint-to-obstacle clearance falls below this");
    a->Visit("event_merge_gap_s", &event_merge_gap_s, Unit::kSeconds, Range(0, 3600), "Events closer than this are merged");
    a->Visit("late_track_s", &late_track_s, Unit::kSeconds, Range(0, 3600),
             "A track younger than this at the closest approach is a likely cause");
    a->Visit("field_divergence_tolerance", &field_divergence_tolerance, Unit::kNone, Range(0, 100),
             "Field command differences above this are a likely cause");
  }

  /// No cross-field rule.
  void Validate() const {}
};

}  // namespace pccbf::analysis
