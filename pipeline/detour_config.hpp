#pragma once

/// @file
/// Configuration of the detour (planning/detour.hpp): a way out of the local minimum of the
/// fixed-goal cost (8a) in front of an obstacle on the straight line to the goal, where the
/// CBF stops the robot and every sideways move raises the cost. Not in the paper or the
/// released code (both drive to the fixed goal only): ours, on in the paper profile (the
/// `dense` world stalls before its first small table without it) and off in upstream's. It
/// acts only once the robot has stood still for stuck_time_s away from the goal, so runs that
/// never stall are unchanged.

#include "common/params/param_spec.hpp"

namespace pccbf::pipeline {

/// Section `detour`.
struct DetourConfig {
  static constexpr const char* kSection = "detour";

  bool enabled = true;             ///< Look for a detour when stuck.
  double stuck_time_s = 2.0;       ///< Stuck: moved less than stuck_distance_m in this long, s.
  double stuck_distance_m = 0.05;  ///< ... and farther than this from the goal, m.
  double cell_m = 0.05;            ///< Cell of the grid searched, m.
  /// Cells within this of a static point are blocked: delta_s plus a margin, m.
  double clearance_m = 0.35;
  double search_margin_m = 3.0;      ///< The grid spans the robot and the goal plus this, m.
  double lookahead_m = 1.0;          ///< The sub-goal points at the path up to this far along it, m.
  double sub_goal_distance_m = 2.5;  ///< ... from this far from the robot, m.
  double max_time_s = 15.0;          ///< A detour ends after this long at the latest, s.
  /// Farther than this from the sub-goal's heading the robot turns in place first, rad.
  double turn_in_place_rad = 0.15;

  template <typename Archive>
  void Serialize(Archive* a) {
    using params::Range;
    using params::Unit;
    a->Visit("enabled", &enabled, "Search a detour on the static map when stuck before the goal");
    a->Visit("stuck_time_s", &stuck_time_s, Unit::kSeconds, Range::AboveTo(0, 600),
             "Stuck: moved less than stuck_distance_m in this long");
    a->Visit("stuck_distance_m", &stuck_distance_m, Unit::kMeters, Range::AboveTo(0, 10),
             "Stuck: the distance moved below this, and the goal farther");
    a->Visit("cell_m", &cell_m, Unit::kMeters, Range(0.01, 1), "Cell of the detour's grid search");
    a->Visit("clearance_m", &clearance_m, Unit::kMeters, Range(0, 10),
             "Cells within this of a static point are blocked");
    a->Visit("search_margin_m", &search_margin_m, Unit::kMeters, Range(0, 100),
             "The grid spans the robot and the goal plus this");
    a->Visit("lookahead_m", &lookahead_m, Unit::kMeters, Range::AboveTo(0, 100),
             "The sub-goal points at the path up to this far along it");
    a->Visit("sub_goal_distance_m", &sub_goal_distance_m, Unit::kMeters, Range::AboveTo(0, 100),
             "Distance of the sub-goal from the robot");
    a->Visit("max_time_s", &max_time_s, Unit::kSeconds, Range::AboveTo(0, 3600), "Longest detour");
    a->Visit("turn_in_place_rad", &turn_in_place_rad, Unit::kRadians, Range(0, 3.141592653589793),
             "Turn in place to the sub-goal first when its heading is farther than this");
  }
};

}  // namespace pccbf::pipeline
