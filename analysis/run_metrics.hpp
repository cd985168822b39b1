#pragma once

/// @file
/// The metrics of one run, as the paper's Table I compares planners (§IV-C: "the minimum
/// distance to obstacles along the path (mu_d), mean relative path length, mean relative
/// smoothness, time spent from the start point to the end point (mu_t), and success rate").
/// The relative figures of the table are ratios of these between planners on the same world;
/// the success rate is the share of runs with `success`.
///
/// The path is the robot's position at the planner ticks (the bag's pose: in a `pccbf sample`
/// bag the simulator's true pose), from the first tick to the first tick within
/// report.goal_tolerance_m of the goal, or to the last tick when the goal is never reached.
/// - min_obstacle_distance_m (mu_d): the least ground-truth footprint clearance to any static
///   solid or pedestrian over every tick (truth_clearance.hpp); unknown without ground truth.
/// - path_length_m: the length of the path's polyline.
/// - smoothness_per_m2: OMPL's path smoothness, `ompl::geometric::PathGeometric::smoothness()`
///   (ompl/geometric/src/PathGeometric.cpp; I. A. Sucan, M. Moll, L. E. Kavraki, "The Open
///   Motion Planning Library", IEEE Robotics & Automation Magazine 19(4), 2012; MATLAB's
///   `pathmetrics.smoothness` is the same): for each pair of consecutive segments a, b turning
///   by the angle theta, k = 2 theta / (|a| + |b|), and the smoothness is the sum of k^2; 0 for
///   a straight path, lower is smoother. Here it is taken on the path resampled every
///   report.smoothness_step_m of arc length, so that it depends on the path's shape only, not
///   on the tick rate or on the ticks spent standing still.
/// - time_to_goal_s (mu_t): from the first tick to the first tick within the tolerance;
///   unknown when the goal is never reached.
/// - success: the goal was reached and the ground truth's /sim/collisions recorded no contact
///   in the replayed window; unknown without ground truth.
///
/// Usage:
/// @code
///   RunMetrics m = ComputeRunMetrics(path, /*has_ground_truth=*/true, contacts_ns, goal_m, config);
/// @endcode

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "analysis/report_config.hpp"
#include "pipeline/inputs.hpp"

namespace pccbf::analysis {

/// One point of the robot's path.
struct PathSample {
  TimeNs time_ns = 0;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();  ///< The base origin in W.
  /// Ground-truth footprint clearance to the nearest obstacle, m; +infinity when unknown.
  double truth_clearance_m = std::numeric_limits<double>::infinity();
};

/// The metrics of a run (file comment). NaN stands for unknown.
struct RunMetrics {
  bool has_ground_truth = false;
  double min_obstacle_distance_m = std::numeric_limits<double>::quiet_NaN();
  double path_length_m = 0.0;
  double smoothness_per_m2 = 0.0;
  bool goal_reached = false;
  double time_to_goal_s = std::numeric_limits<double>::quiet_NaN();
  int num_contacts = 0;  ///< /sim/collisions contacts in the window (0 without ground truth).
  bool success = false;  ///< Meaningful only with ground truth.
};

/// OMPL's smoothness (file comment) of the polyline through `points`, resampled every
/// `step_m` of arc length (> 0), 1/m^2.
double PathSmoothness(const std::vector<Eigen::Vector2d>& points, double step_m);

/// The metrics of the path `path` (in time order) towards `goal_m`, with `contacts` the number
/// of ground-truth contacts in the window (ignored without ground truth), under config's
/// goal_tolerance_m and smoothness_step_m.
RunMetrics ComputeRunMetrics(const std::vector<PathSample>& path, bool has_ground_truth, int contacts,
                             const Eigen::Vector2d& goal_m, const ReportConfig& config);

}  // namespace pccbf::analysis
