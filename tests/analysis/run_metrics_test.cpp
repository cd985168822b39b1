#include "analysis/run_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace pccbf::analysis {
namespace {

constexpr TimeNs kTickNs = 100'000'000;

// The L-shaped path (0, 0) -> (1, 0) -> (1, 1) given every `spacing_m`.
std::vector<Eigen::Vector2d> LPath(double spacing_m) {
  std::vector<Eigen::Vector2d> points;
  const int n = static_cast<int>(std::lround(1.0 / spacing_m));
  for (int i = 0; i <= n; ++i) points.emplace_back(i * spacing_m, 0.0);
  for (int i = 1; i <= n; ++i) points.emplace_back(1.0, i * spacing_m);
  return points;
}

TEST(PathSmoothness, AStraightPathIsZeroAndARightAngleIsOmplsTurnOverItsSegments) {
  EXPECT_EQ(PathSmoothness({{0, 0}, {0.5, 0.5}, {2, 2}}, 0.125), 0.0);
  // Every 0.125 m the corner is a resampled point: one turn of pi/2 between two 0.125 m
  // segments, k = 2 (pi/2) / 0.25 = 4 pi.
  EXPECT_NEAR(PathSmoothness(LPath(0.5), 0.125), std::pow(4 * M_PI, 2), 1e-9);
}

TEST(PathSmoothness, DependsOnTheShapeNotOnHowDenselyItWasSampledOrStandingStill) {
  const double sparse = PathSmoothness(LPath(0.5), 0.125);
  EXPECT_NEAR(PathSmoothness(LPath(0.01), 0.125), sparse, 1e-6 * sparse);
  std::vector<Eigen::Vector2d> waiting = LPath(0.5);
  waiting.insert(waiting.begin() + 2, 20, waiting[2]);  // Twenty ticks standing at the corner.
  EXPECT_NEAR(PathSmoothness(waiting, 0.125), sparse, 1e-9);
  // A coarser step sees the same corner over longer segments.
  EXPECT_NEAR(PathSmoothness(LPath(0.5), 0.25), std::pow(2 * M_PI, 2), 1e-9);
}

// Ticks every 0.1 s along x at 0.15 m per tick from x = 0, each with `clearance_m`.
std::vector<PathSample> Drive(int ticks, double clearance_m) {
  std::vector<PathSample> path;
  for (int i = 0; i < ticks; ++i) path.push_back({i * kTickNs, Eigen::Vector2d(0.15 * i, 0.0), clearance_m});
  return path;
}

TEST(RunMetrics, ReachingTheGoalEndsThePathAndTheClock) {
  ReportConfig config;  // Goal within 0.2 m.
  std::vector<PathSample> path = Drive(40, 0.8);
  path[12].truth_clearance_m = 0.31;  // The closest approach.
  // x = 3.0 at tick 20 is 0.1 m short of the goal at 3.1: reached there, not at 3.15.
  const RunMetrics m = ComputeRunMetrics(path, true, 0, {3.1, 0.0}, config);
  EXPECT_TRUE(m.goal_reached);
  EXPECT_DOUBLE_EQ(m.time_to_goal_s, 2.0);
  EXPECT_NEAR(m.path_length_m, 3.0, 1e-12);
  EXPECT_EQ(m.smoothness_per_m2, 0.0);
  EXPECT_DOUBLE_EQ(m.min_obstacle_distance_m, 0.31);
  EXPECT_TRUE(m.success);
  // One contact in the window: reached, but no success.
  const RunMetrics hit = ComputeRunMetrics(path, true, 1, {3.1, 0.0}, config);
  EXPECT_EQ(hit.num_contacts, 1);
  EXPECT_FALSE(hit.success);
}

TEST(RunMetrics, WithoutGroundTruthOrGoalTheirFiguresAreUnknown) {
  const RunMetrics m =
      ComputeRunMetrics(Drive(10, std::numeric_limits<double>::infinity()), false, 3, {20.0, 0.0}, ReportConfig{});
  EXPECT_FALSE(m.has_ground_truth);
  EXPECT_TRUE(std::isnan(m.min_obstacle_distance_m));
  EXPECT_FALSE(m.goal_reached);
  EXPECT_TRUE(std::isnan(m.time_to_goal_s));
  EXPECT_NEAR(m.path_length_m, 1.35, 1e-12);  // The whole path when the goal is not reached.
  EXPECT_EQ(m.num_contacts, 0);               // Contacts need ground truth.
  EXPECT_FALSE(m.success);
  EXPECT_EQ(ComputeRunMetrics({}, true, 0, {0.0, 0.0}, ReportConfig{}).path_length_m, 0.0);
}

}  // namespace
}  // namespace pccbf::analysis
