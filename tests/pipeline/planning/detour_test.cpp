#include "pipeline/planning/detour.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace pccbf::pipeline {
namespace {

// A wall of points across the straight line, from y = -1 to y = 0.6, at x = 2.
std::vector<Eigen::Vector3d> WallAcross() {
  std::vector<Eigen::Vector3d> points;
  for (double y = -1.0; y <= 0.6; y += 0.05) points.emplace_back(2.0, y, 0.2);
  return points;
}

TEST(Detour, PathGoesAroundTheWallAndKeepsItsClearance) {
  DetourConfig config;
  config.enabled = true;
  const std::vector<Eigen::Vector3d> wall = WallAcross();
  const DetourGrid grid = MakeDetourGrid(wall, {0, 0}, {4, 0}, config);
  EXPECT_FALSE(grid.LineIsFree({0, 0}, {4, 0}));
  const std::vector<Eigen::Vector2d> path = FindDetourPath(grid, {0, 0}, {4, 0});
  ASSERT_GE(path.size(), 2u);
  EXPECT_LT((path.front() - Eigen::Vector2d(0, 0)).norm(), config.cell_m);
  EXPECT_LT((path.back() - Eigen::Vector2d(4, 0)).norm(), config.cell_m);
  double wall_top = -1e9;
  for (const Eigen::Vector3d& o : wall) wall_top = std::max(wall_top, o.y());
  double max_y = -1e9;
  for (const Eigen::Vector2d& p : path) {
    for (const Eigen::Vector3d& o : wall) EXPECT_GT((p - o.head<2>()).norm(), config.clearance_m);
    max_y = std::max(max_y, p.y());
  }
  EXPECT_GT(max_y, wall_top + config.clearance_m);  // around the open (upper) end
}

TEST(Detour, NoPathWhenTheGoalIsWalledIn) {
  DetourConfig config;
  config.search_margin_m = 1.0;
  std::vector<Eigen::Vector3d> ring;
  for (int i = 0; i < 200; ++i) {
    const double a = 2.0 * 3.141592653589793 * i / 200.0;
    ring.emplace_back(4.0 + 0.8 * std::cos(a), 0.8 * std::sin(a), 0.2);
  }
  const DetourGrid grid = MakeDetourGrid(ring, {0, 0}, {4, 0}, config);
  EXPECT_TRUE(FindDetourPath(grid, {0, 0}, {4, 0}).empty());
}

TEST(Detour, AStallGivesSubGoalsAroundTheWallUntilTheWayIsClear) {
  DetourConfig config;
  config.enabled = true;
  Detour detour(config, 0.271);
  const std::vector<Eigen::Vector3d> wall = WallAcross();
  const UnicycleState goal{4.0, 0.0, 0.0};
  const UnicycleState stuck{1.65, 0.0, 0.0};  // stopped in front of the wall
  const TimeNs tick = 100000000;
  TimeNs t = 0;
  // Moving: no detour.
  for (int i = 0; i < 30; ++i, t += tick) {
    const UnicycleState moving{0.05 * i, 0.0, 0.0};
    const UnicycleState g = detour.GoalFor(t, moving, goal, wall);
    EXPECT_FALSE(detour.active());
    EXPECT_EQ(g.x_m, goal.x_m);
  }
  // Standing still for stuck_time_s: a sub-goal off the line, beside the open end.
  UnicycleState g = goal;
  int ticks_to_detour = 0;
  for (; ticks_to_detour < 40 && !detour.active(); ++ticks_to_detour, t += tick) {
    g = detour.GoalFor(t, stuck, goal, wall);
  }
  ASSERT_TRUE(detour.active());
  EXPECT_NEAR(ticks_to_detour * tick * 1e-9, config.stuck_time_s, 2.5 * tick * 1e-9);
  // It points past the wall's open end, sub_goal_distance_m away.
  EXPECT_NEAR(std::hypot(g.x_m - stuck.x_m, g.y_m - stuck.y_m), config.sub_goal_distance_m, 1e-9);
  const double to_wall_end = std::atan2(0.6 - stuck.y_m, 2.0 - stuck.x_m);
  EXPECT_GT(std::atan2(g.y_m - stuck.y_m, g.x_m - stuck.x_m), to_wall_end);
  EXPECT_NEAR(g.theta_rad, std::atan2(g.y_m - stuck.y_m, g.x_m - stuck.x_m), 1e-12);
  // Past the wall's end with the goal in sight: the detour ends, the goal is mpc's again.
  const UnicycleState past{2.6, 1.2, 0.0};
  g = detour.GoalFor(t, past, goal, wall);
  EXPECT_FALSE(detour.active());
  EXPECT_EQ(g.x_m, goal.x_m);
  EXPECT_EQ(g.y_m, goal.y_m);
}

TEST(Detour, SwitchedOffItNeverActs) {
  DetourConfig config;
  config.enabled = false;
  Detour detour(config, 0.271);
  const UnicycleState goal{4.0, 0.0, 0.0};
  for (TimeNs t = 0; t < 10000000000; t += 100000000) {
    const UnicycleState g = detour.GoalFor(t, {1.65, 0.0, 0.0}, goal, WallAcross());
    EXPECT_FALSE(detour.active());
    EXPECT_EQ(g.y_m, 0.0);
  }
}

}  // namespace
}  // namespace pccbf::pipeline
