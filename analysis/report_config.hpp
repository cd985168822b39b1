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

  /// A near-collision event starts when the distance from the robot's position to the nearest
  /// obstacle point (static or dynamic, in the height band) falls below this, m.
  double near_collision_distance_m = 0.2;
  double event_merge_gap_s = 1.0;  ///< Events closer in time than this are one event, s.

  template <typename Archive>
  void Serialize(Archive* a) {
    using params::Range;
    using params::Unit;
    a->Visit("near_collision_distance_m", &near_collision_distance_m, Unit::kMeters, Range::AboveTo(0, 100),
             "Near-collision when robot-to-obstacle distance falls below this");
    a->Visit("event_merge_gap_s", &event_merge_gap_s, Unit::kSeconds, Range(0, 3600), "Events closer than this are merged");
  }

  /// No cross-field rule.
  void Validate() const {}
};

}  // namespace pccbf::analysis
