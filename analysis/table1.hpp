#pragma once

/// @file
/// The paper's Table I (§IV-B) reproduced in closed loop (issue 16): R runs per planner method
/// in one world, each a `pccbf sample --driver pccbf` field run with `planner.method` set and
/// the world varied by run (samples/scenario_variation.hpp), replayed into its own folder with
/// ground truth. This file holds the bench's figures: what one run leaves behind, the table
/// from all runs, and its files. `pccbf bench table1` (cli/) runs the runs.
///
/// One run's folder, RUN = OUT/runs/METHOD/NNN:
///   report.json, report.html, ticks.csv, video.mp4 ...: the replay of the run's bag (report_json.hpp);
///   outcome.json: the field run's own account (Table1Outcome), written by WriteTable1Outcome.
///
/// The table, per method over its R runs (run_metrics.hpp defines each run's figures, from the
/// simulator's ground truth):
///   - success rate mu: runs with RunMetrics::success (goal within report.goal_tolerance_m, no
///     contact) reached within the run's time limit (the bench's 60 s);
///   - mu_d: the mean over successful runs of the minimum footprint clearance, m;
///   - relative path length mu_l^ and smoothness mu_s^: the mean over the method's successful
///     runs divided by the mean over ours (pccbf), so ours is 1 by definition; smoothness is
///     OMPL's (run_metrics.hpp);
///   - mu_t: the mean time to goal over successful runs, s;
///   - mu_d centre: as mu_d, but from the robot's centre (Table1Outcome::min_centre_clearance_m).
/// A figure with no successful run to average is null ("-" in table1.md).
///
/// table1.json (deterministic: no wall time, no absolute path):
/// @code
/// { "schema_version": 1, "scenario": "comparison", "runs_per_method": R, "seed": N,
///   "time_limit_s": 60,
///   "methods": [ { "method": "pccbf", "label": "Ours", "runs": R, "successes", "success_rate",
///                  "mu_d_m", "mu_d_centre_m", "mean_path_length_m", "mean_smoothness_per_m2",
///                  "relative_path_length", "relative_smoothness", "mu_t_s",
///                  "min_clearance_m" (over all runs), "contacts" (runs with one),
///                  "goal_not_reached" (runs without contact that did not arrive),
///                  "paper": { "mu_d_m", "relative_path_length", "relative_smoothness",
///                             "mu_t_s", "success_rate" } } ],
///   "runs": [ { "method", "index", "dir", "success", "min_clearance_m", "path_length_m",
///               "smoothness_per_m2", "time_to_goal_s", "min_centre_clearance_m",
///               "outcome": "goal" | "contact" | "timeout",
///               "contact": null | { "t_s", "x_m", "y_m", "what" } } ] }
/// @endcode

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/run_metrics.hpp"

namespace pccbf::analysis {

/// A method of the table, in the paper's order, with the paper's row.
struct Table1Method {
  std::string method;  ///< planner.method: "pccbf", "dcbf_nmpc", "depth_cbf_qp".
  std::string label;   ///< The paper's name: "Ours", "DCBF-NMPC", "Depth-CBF-QP".
  /// The paper's figures; NaN where it gives none (Depth-CBF-QP collided: mu_d 0, the rest "-").
  double paper_mu_d_m = 0.0;
  double paper_relative_path_length = 0.0;
  double paper_relative_smoothness = 0.0;
  double paper_mu_t_s = 0.0;
  double paper_success_rate = 0.0;
};

/// The three methods of Table I with the paper's figures.
const std::vector<Table1Method>& Table1Methods();

/// One contact, as the simulator recorded it.
struct Table1Contact {
  double t_s = 0.0;                                      ///< Run time of the first step in contact, s.
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();  ///< The robot's base then, in W.
  std::string what;                                      ///< What was hit, e.g. "table 0", "pedestrian actor2".
};

/// The field run's own account of a run (outcome.json).
struct Table1Outcome {
  double seconds = 0.0;       ///< Simulated, s.
  double goal_time_s = -1.0;  ///< First time within 0.2 m of the goal, s; -1 if never.
  /// The least ground-truth distance from the robot's centre (not its footprint) to any
  /// obstacle or pedestrian part over the run, m (samples/field_run.hpp; to 1 cm, at most 2).
  double min_centre_clearance_m = 2.0;
  std::vector<Table1Contact> contacts;
  /// The robot's base at every planner tick, in W, in time order (the paths plot).
  std::vector<Eigen::Vector2d> path_m;
};

/// One run, read back.
struct Table1Run {
  std::string method;
  int index = 0;
  std::string dir;     ///< Relative to the bench's folder: runs/METHOD/NNN.
  RunMetrics metrics;  ///< From its report.json.
  Table1Outcome outcome;
  /// The likely causes ("code: evidence", near_collision.hpp) of the report's near-collision
  /// event with the least clearance, in the report's order; empty when it has no event.
  std::vector<std::string> worst_event_causes;
};

/// Writes `outcome` to RUN/outcome.json through an AtomicFile.
/// @throws pccbf::Error (kInput) naming the file when it cannot be written.
void WriteTable1Outcome(const std::string& run_dir, const Table1Outcome& outcome);

/// Reads run `index` of `method` from OUT/`dir` (report.json and outcome.json).
/// @throws pccbf::Error (kInput) naming the file and the key when one is missing or malformed.
Table1Run ReadTable1Run(const std::string& out_dir, const std::string& dir, const std::string& method, int index);

/// One row of the table (file comment); NaN where there is nothing to average.
struct Table1Row {
  Table1Method method;
  int runs = 0;
  int successes = 0;
  int contacts = 0;          ///< Runs with a contact.
  int goal_not_reached = 0;  ///< Runs without contact that did not arrive in time.
  double success_rate = 0.0;
  double mu_d_m = 0.0;
  double mean_path_length_m = 0.0;
  double mean_smoothness_per_m2 = 0.0;
  double relative_path_length = 0.0;
  double relative_smoothness = 0.0;
  double mu_t_s = 0.0;
  double min_clearance_m = 0.0;  ///< Over all runs, m.
  /// Like mu_d, from the robot's centre instead of its footprint (Table1Outcome), m.
  double mu_d_centre_m = 0.0;
};

/// The rows of `runs`, in Table1Methods() order (a method without runs is left out).
std::vector<Table1Row> SummarizeTable1(const std::vector<Table1Run>& runs);

/// What the bench ran, for the files.
struct Table1Setup {
  std::string scenario;  ///< Its name.
  int runs_per_method = 0;
  std::uint64_t seed = 0;
  double time_limit_s = 60.0;
};

/// table1.json (file comment).
nlohmann::ordered_json Table1Json(const Table1Setup& setup, const std::vector<Table1Row>& rows,
                                  const std::vector<Table1Run>& runs);

/// table1.md: the table in the paper's layout, ours beside the paper's, what came out (each
/// method's failures: what it hit, where and when, or that it stopped short), whether the
/// paper's ordering holds, and the notes on where the comparison differs from the paper.
std::string Table1Markdown(const Table1Setup& setup, const std::vector<Table1Row>& rows,
                           const std::vector<Table1Run>& runs);

/// Writes OUT/table1.json and OUT/table1.md through AtomicFiles.
/// @throws pccbf::Error (kInput) naming the file when it cannot be written.
void WriteTable1(const std::string& out_dir, const Table1Setup& setup, const std::vector<Table1Row>& rows,
                 const std::vector<Table1Run>& runs);

}  // namespace pccbf::analysis
