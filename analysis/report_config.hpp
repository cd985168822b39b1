#pragma once

/// @file
/// Configuration of the replay report (DESIGN.md §5): what counts as a near-collision and
/// which optional outputs are written.

#include "common/params/param_spec.hpp"

namespace pccbf::analysis {

/// Section `report`.
struct ReportConfig {
  static constexpr const char* kSection = "report";

  /// A near-collision event starts when the distance from the robot's position to the nearest
  /// obstacle point (static or dynamic, in the height band) falls below this, m.
  double near_collision_distance_m = 0.2;
  double event_merge_gap_s = 1.0;  ///< Events closer in time than this are one event, s.
  bool write_frames = false;       ///< Write frames/ (one PNG per planner tick).
  bool write_video = true;         ///< Write video.mp4.
  bool write_results_bag = false;  ///< Write results.bag (paths, risk points, FTD clouds).

  template <typename Archive>
  void Serialize(Archive* a) {
    using params::Range;
    using params::Unit;
    a->Visit("near_collision_distance_m", &near_collision_distance_m, Unit::kMeters, Range::AboveTo(0, 100),
             "Near-collision when robot-to-obstacle distance falls below this");
    a->Visit("event_merge_gap_s", &event_merge_gap_s, Unit::kSeconds, Range(0, 3600), "Events closer than this are merged");
    a->Visit("write_frames", &write_frames, "Write one PNG per planner tick under frames/");
    a->Visit("write_video", &write_video, "Write video.mp4");
    a->Visit("write_results_bag", &write_results_bag, "Write results.bag with paths, risk points and FTD clouds");
  }

  /// No cross-field rule.
  void Validate() const {}
};

}  // namespace pccbf::analysis
