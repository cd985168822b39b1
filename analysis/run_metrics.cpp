#include "analysis/run_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace pccbf::analysis {
namespace {

// Points along the polyline every step_m of arc length from its start; the remainder shorter
// than a step is left off.
std::vector<Eigen::Vector2d> Resample(const std::vector<Eigen::Vector2d>& points, double step_m) {
  std::vector<Eigen::Vector2d> out;
  if (points.empty()) return out;
  out.push_back(points.front());
  double to_next_m = step_m;  // Arc length left to the next resampled point.
  for (std::size_t i = 1; i < points.size(); ++i) {
    Eigen::Vector2d from = points[i - 1];
    double left_m = (points[i] - from).norm();
    while (left_m >= to_next_m) {
      from += (to_next_m / left_m) * (points[i] - from);
      out.push_back(from);
      left_m -= to_next_m;
      to_next_m = step_m;
    }
    to_next_m -= left_m;
  }
  return out;
}

}  // namespace

double PathSmoothness(const std::vector<Eigen::Vector2d>& points, double step_m) {
  const std::vector<Eigen::Vector2d> path = Resample(points, step_m);
  double smoothness = 0.0;
  for (std::size_t i = 2; i < path.size(); ++i) {
    const Eigen::Vector2d a = path[i - 1] - path[i - 2];
    const Eigen::Vector2d b = path[i] - path[i - 1];
    // The turning angle, pi minus OMPL's angle between the segments at path[i - 1].
    const double theta = std::abs(std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b)));
    const double k = 2.0 * theta / (a.norm() + b.norm());
    smoothness += k * k;
  }
  return smoothness;
}

RunMetrics ComputeRunMetrics(const std::vector<PathSample>& path, bool has_ground_truth, int contacts,
                             const Eigen::Vector2d& goal_m, const ReportConfig& config) {
  RunMetrics metrics;
  metrics.has_ground_truth = has_ground_truth;
  if (path.empty()) return metrics;
  std::vector<Eigen::Vector2d> travelled;
  for (const PathSample& sample : path) {
    if (!metrics.goal_reached) {
      if (!travelled.empty()) metrics.path_length_m += (sample.position_m - travelled.back()).norm();
      travelled.push_back(sample.position_m);
      if ((sample.position_m - goal_m).norm() <= config.goal_tolerance_m) {
        metrics.goal_reached = true;
        metrics.time_to_goal_s = 1e-9 * static_cast<double>(sample.time_ns - path.front().time_ns);
      }
    }
    if (has_ground_truth && std::isfinite(sample.truth_clearance_m) &&
        (std::isnan(metrics.min_obstacle_distance_m) || sample.truth_clearance_m < metrics.min_obstacle_distance_m)) {
      metrics.min_obstacle_distance_m = sample.truth_clearance_m;
    }
  }
  metrics.smoothness_per_m2 = PathSmoothness(travelled, config.smoothness_step_m);
  if (has_ground_truth) {
    metrics.num_contacts = contacts;
    metrics.success = metrics.goal_reached && contacts == 0;
  }
  return metrics;
}

}  // namespace pccbf::analysis
