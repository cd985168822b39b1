#pragma once

/// @file
/// `report.json` of a replay (DESIGN.md §5, issue 13), machine-readable and byte-identical
/// between runs of the same bag and parameters (no wall time, no absolute paths):
/// @code
/// { "schema_version": 2, "bag": "run.bag",
///   "summary": { "ticks", "planned", "fallbacks", "near_collision_events",
///                "clearance_source": "ground_truth"|"map", "min_clearance_m", "min_clearance_s",
///                "field_divergence": { "max_cmd_diff", "max_v_mps", "max_omega_radps" },
///                "metrics": { "ground_truth", "min_obstacle_distance_m", "path_length_m",
///                             "smoothness_per_m2", "goal_reached", "time_to_goal_s",
///                             "contacts", "success" },
///                "complete": false when parts of the bag could not be read },
///   "events": [ { "start_s", "end_s", "worst_s", "worst_tick", "min_clearance_m",
///                 "clearance_source": "ground_truth"|"map",
///                 "obstacle": { "kind": "static"|"dynamic", "track_id", "name" },
///                 "frame": "frames/000042.png" | null,
///                 "causes": [ { "code", "evidence" } ] } ] }
/// @endcode
/// Times `*_s` are seconds after the bag's first message. Clearances are those of
/// near_collision.hpp, m, from the source `clearance_source` names (ground truth when the bag
/// has the simulator's /sim/ topics, else the map); null when nothing was measured. An
/// obstacle's `name` is the ground truth's pedestrian or solid, null without ground truth.
/// `field_divergence` is null without a field /cmd_vel; `max_cmd_diff` is the larger of its two
/// maxima. `metrics` are run_metrics.hpp's (the paper's Table I): `min_obstacle_distance_m`,
/// `contacts` and `success` are null without ground truth, `time_to_goal_s` when the goal was
/// not reached. `frame` names the worst tick's picture when the replay wrote frames.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/near_collision.hpp"
#include "analysis/replay_run.hpp"

namespace pccbf::analysis {

/// The report as JSON.
nlohmann::ordered_json ReportJson(const std::string& bag_path, const ReplaySummary& summary,
                                  const std::vector<TickRecord>& records,
                                  const std::vector<NearCollisionEvent>& events);

/// The report's text: ReportJson, 2-space indented, with a final newline.
std::string ReportJsonText(const std::string& bag_path, const ReplaySummary& summary,
                           const std::vector<TickRecord>& records, const std::vector<NearCollisionEvent>& events);

/// Writes ReportJsonText to `path` through an AtomicFile.
/// @throws pccbf::Error (kInput) naming the path when it cannot be written.
void WriteReportJson(const std::string& path, const std::string& bag_path, const ReplaySummary& summary,
                     const std::vector<TickRecord>& records, const std::vector<NearCollisionEvent>& events);

}  // namespace pccbf::analysis
