#include "samples/builtin_scenarios.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <type_traits>
#include <variant>
#include <vector>

#include "common/error.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::samples {
namespace {

TEST(BuiltinScenarios, AllParse) {
  const std::vector<std::string> names = BuiltinScenarioNames();
  EXPECT_EQ(names, (std::vector<std::string>{"comparison", "blackboard", "crossing", "dense", "hallway", "corridor", "corner"}));
  for (const std::string& name : names) {
    const Scenario scenario = LoadBuiltinScenario(name);
    EXPECT_EQ(scenario.name, name);
    EXPECT_FALSE(scenario.description.empty()) << name;
  }
}

TEST(BuiltinScenarios, ComparisonIsThePapersWorld) {
  const Scenario s = LoadBuiltinScenario("comparison");
  EXPECT_EQ(s.robot.profile, RobotProfile::kJackal);
  EXPECT_EQ(s.robot.goal_m, Eigen::Vector2d(15.0, 0.0));
  ASSERT_EQ(s.obstacles.size(), 4u);
  const auto& table = std::get<TableObstacle>(s.obstacles[0]);
  EXPECT_DOUBLE_EQ(table.yaw_rad, -1.0177);
  EXPECT_DOUBLE_EQ(table.leg_radius_m, 0.02);
  // Legs at table-frame (+-0.68, +-0.38): the inset from the 1.5 x 0.8 top's edges.
  EXPECT_NEAR(0.5 * table.top_size_m.x() - table.leg_inset_m.x(), 0.68, 1e-12);
  EXPECT_NEAR(0.5 * table.top_size_m.y() - table.leg_inset_m.y(), 0.38, 1e-12);
  EXPECT_DOUBLE_EQ(std::get<CylinderObstacle>(s.obstacles[1]).radius_m, 0.5);
  const auto& a = std::get<BoxObstacle>(s.obstacles[2]);
  const auto& b = std::get<BoxObstacle>(s.obstacles[3]);
  // The gap between the boxes is 3 m wide.
  EXPECT_NEAR((a.centre_m.y() - 0.5 * a.size_m.y()) - (b.centre_m.y() + 0.5 * b.size_m.y()), 3.0, 1e-12);
  ASSERT_EQ(s.pedestrians.size(), 1u);
  EXPECT_DOUBLE_EQ(s.pedestrians[0].speed_mps, 1.0);
  EXPECT_TRUE(s.pedestrians[0].loop);
  EXPECT_DOUBLE_EQ(s.pedestrians[0].waypoints_m[0].x(), 13.0);
}

TEST(BuiltinScenarios, OthersUseTheirProfiles) {
  EXPECT_EQ(LoadBuiltinScenario("blackboard").robot.profile, RobotProfile::kTurtlebot4);
  const Scenario crossing = LoadBuiltinScenario("crossing");
  EXPECT_EQ(crossing.robot.profile, RobotProfile::kTurtlebot4);
  EXPECT_DOUBLE_EQ(crossing.pedestrians.at(0).speed_mps, 1.2);
  EXPECT_GE(LoadBuiltinScenario("dense").obstacles.size(), 10u);
}

TEST(BuiltinScenarios, HallwayHasLongWallsAndThreeKindsOfWalker) {
  const Scenario hallway = LoadBuiltinScenario("hallway");
  EXPECT_EQ(hallway.robot.profile, RobotProfile::kJackal);
  std::vector<const WallObstacle*> walls;
  for (const auto& obstacle : hallway.obstacles) {
    if (const auto* wall = std::get_if<WallObstacle>(&obstacle)) walls.push_back(wall);
  }
  ASSERT_EQ(walls.size(), 2u);
  for (const WallObstacle* wall : walls) EXPECT_GE((wall->to_m - wall->from_m).norm(), 20.0);
  EXPECT_NEAR(std::abs(walls[0]->from_m.y() - walls[1]->from_m.y()), 3.2, 1e-12);
  EXPECT_EQ(hallway.obstacles.size(), 6u);  // The walls, a box, a cylinder, a table, a blackboard.
  ASSERT_EQ(hallway.pedestrians.size(), 3u);
  // Head-on from the start, along the hallway against the robot's direction.
  const Pedestrian& head_on = hallway.pedestrians[0];
  EXPECT_FALSE(head_on.start_when.has_value());
  EXPECT_LT(head_on.waypoints_m.back().x(), head_on.waypoints_m.front().x());
  // The diagonal and the stop-and-go walkers wait for the robot.
  EXPECT_TRUE(hallway.pedestrians[1].start_when.has_value());
  EXPECT_TRUE(hallway.pedestrians[2].start_when.has_value());
}

TEST(BuiltinScenarios, CorridorIsAHundredMetresAndTwoMinutes) {
  const Scenario corridor = LoadBuiltinScenario("corridor");
  EXPECT_EQ(corridor.duration_s, 120.0);
  EXPECT_GE((corridor.robot.goal_m - Eigen::Vector2d(corridor.robot.start.x_m, corridor.robot.start.y_m)).norm(), 100.0);
  std::vector<const WallObstacle*> walls;
  int beyond_40_m = 0;
  for (const auto& obstacle : corridor.obstacles) {
    if (const auto* wall = std::get_if<WallObstacle>(&obstacle)) walls.push_back(wall);
    std::visit([&](const auto& o) {
      if constexpr (!std::is_same_v<std::decay_t<decltype(o)>, WallObstacle>) beyond_40_m += o.centre_m.x() > 40.0 ? 1 : 0;
    }, obstacle);
  }
  ASSERT_EQ(walls.size(), 2u);
  for (const WallObstacle* wall : walls) EXPECT_GE((wall->to_m - wall->from_m).norm(), 100.0);
  EXPECT_GE(beyond_40_m, 5);  // Far outside the fixed 40 x 40 m box around the start.
  ASSERT_EQ(corridor.pedestrians.size(), 4u);
  for (std::size_t k = 1; k < 4; ++k) EXPECT_TRUE(corridor.pedestrians[k].start_when.has_value());
}

TEST(BuiltinScenarios, CornerTurnsLeftAndHasWalkersOnBothLegs) {
  const Scenario corner = LoadBuiltinScenario("corner");
  EXPECT_EQ(corner.robot.profile, RobotProfile::kJackal);
  // The route runs along +x, then the goal lies to the left, up the second leg.
  EXPECT_GT(corner.robot.goal_m.y(), 10.0);
  EXPECT_LT(std::abs(corner.robot.goal_m.x() - corner.robot.route.back().x()), 0.5);
  ASSERT_EQ(corner.pedestrians.size(), 3u);
  // Round the corner towards the robot: from up the second leg back along the first.
  const Pedestrian& around = corner.pedestrians[0];
  EXPECT_GT(around.waypoints_m.front().y(), 5.0);
  EXPECT_LT(around.waypoints_m.back().x(), 2.0);
  for (const Pedestrian& p : corner.pedestrians) EXPECT_TRUE(p.start_when.has_value()) << p.name;
}

TEST(BuiltinScenarios, UnknownNameListsTheKnownOnes) {
  try {
    LoadScenarioByNameOrFile("comparsion");
    FAIL() << "unknown scenario accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kConfig);
    EXPECT_STREQ(e.what(),
                 "scenario 'comparsion' is not a built-in scenario (known: comparison, "
                 "blackboard, crossing, dense, hallway, corridor, corner) nor a .yaml file");
  }
}

TEST(BuiltinScenarios, AFileSpecIsReadAsAFileWithLineNumbers) {
  testing::TempDir dir;
  const std::string path = (dir / "bad.yaml").string();
  std::ofstream(path) << "name: bad\nrobot: {profile: jackal, goal_m: [1, 0]}\nduration_s: -3\n";
  try {
    LoadScenarioByNameOrFile(path);
    FAIL() << "bad scenario accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":3:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("duration_s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pccbf::samples
