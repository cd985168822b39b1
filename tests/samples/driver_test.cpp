#include "samples/driver.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.hpp"

namespace pccbf::samples {
namespace {

TEST(IntegrateUnicycle, StraightLineAlongTheHeading) {
  const Pose2D start{1.0, 2.0, M_PI / 6};
  const Pose2D end = IntegrateUnicycle(start, VelocityCommand{0, 0.7, 0.0}, 3.0);
  // 2.1 m along 30 degrees.
  EXPECT_NEAR(end.x_m, 1.0 + 2.1 * std::cos(M_PI / 6), 1e-12);
  EXPECT_NEAR(end.y_m, 2.0 + 2.1 * std::sin(M_PI / 6), 1e-12);
  EXPECT_NEAR(end.yaw_rad, M_PI / 6, 1e-12);
}

TEST(IntegrateUnicycle, QuarterCircleIsExact) {
  // v = 0.5, w = 0.25: radius 2; a quarter turn takes 2 pi s and ends at (2, 2).
  const Pose2D end = IntegrateUnicycle(Pose2D{}, VelocityCommand{0, 0.5, 0.25}, 2.0 * M_PI);
  EXPECT_NEAR(end.x_m, 2.0, 1e-12);
  EXPECT_NEAR(end.y_m, 2.0, 1e-12);
  EXPECT_NEAR(end.yaw_rad, M_PI / 2, 1e-12);
}

TEST(IntegrateUnicycle, WrapsTheHeading) {
  const Pose2D end = IntegrateUnicycle(Pose2D{0, 0, 3.0}, VelocityCommand{0, 0.0, 1.0}, 1.0);
  EXPECT_NEAR(end.yaw_rad, 4.0 - 2.0 * M_PI, 1e-12);
}

TEST(RobotLimits, ArePapersLimits) {
  EXPECT_DOUBLE_EQ(LimitsOf(RobotProfile::kJackal).max_linear_mps, 1.2);
  EXPECT_DOUBLE_EQ(LimitsOf(RobotProfile::kJackal).max_angular_radps, 1.2);
  EXPECT_DOUBLE_EQ(LimitsOf(RobotProfile::kTurtlebot4).max_linear_mps, 0.3);
  EXPECT_DOUBLE_EQ(LimitsOf(RobotProfile::kTurtlebot4).max_angular_radps, 1.2);
}

// Drives with commands at 10 Hz, integrated in 1 ms steps, for up to `seconds`.
struct DriveResult {
  Pose2D pose;
  double max_linear_mps = 0.0;
  double max_angular_radps = 0.0;
  double arrival_s = -1.0;
};

DriveResult Drive(Driver* driver, Pose2D pose, double seconds) {
  DriveResult result;
  VelocityCommand command;
  for (int ms = 0; ms < static_cast<int>(seconds * 1000); ++ms) {
    if (ms % 100 == 0) {
      command = driver->Command(ms / 1000.0, pose);
      result.max_linear_mps = std::max(result.max_linear_mps, std::abs(command.linear_mps));
      result.max_angular_radps = std::max(result.max_angular_radps, std::abs(command.angular_radps));
      if (command.linear_mps == 0.0 && command.angular_radps == 0.0 && result.arrival_s < 0) {
        result.arrival_s = ms / 1000.0;
      }
    }
    pose = IntegrateUnicycle(pose, command, 0.001);
  }
  result.pose = pose;
  return result;
}

TEST(ScriptedDriver, ReachesWaypointsWithinLimits) {
  ScriptedDriverConfig config;
  config.limits = LimitsOf(RobotProfile::kTurtlebot4);
  config.waypoints = {{Eigen::Vector2d(1.5, 0.0), 0.25}, {Eigen::Vector2d(1.5, -1.3), 0.5}};
  ScriptedDriver driver(config);
  // Starts facing away (yaw pi): it must turn on the spot first.
  const DriveResult result = Drive(&driver, Pose2D{0.0, 0.0, M_PI}, 40.0);
  EXPECT_NEAR(result.pose.x_m, 1.5, config.arrive_tolerance_m);
  EXPECT_NEAR(result.pose.y_m, -1.3, config.arrive_tolerance_m);
  EXPECT_LE(result.max_linear_mps, 0.3);
  EXPECT_LE(result.max_angular_radps, 1.2);
  EXPECT_GT(result.max_linear_mps, 0.29);  // The second leg asks 0.5 m/s: clamped to 0.3.
  EXPECT_GT(result.arrival_s, 0.0);
  EXPECT_EQ(driver.current_waypoint(), 2u);
}

TEST(ScriptedDriver, DefaultScriptGoesStraightToTheGoalAtTopSpeed) {
  Scenario scenario;
  scenario.robot.profile = RobotProfile::kJackal;
  scenario.robot.goal_m = Eigen::Vector2d(6.0, 0.0);
  std::unique_ptr<Driver> driver = MakeDriver("scripted", scenario);
  const VelocityCommand first = driver->Command(0.25, Pose2D{});
  EXPECT_DOUBLE_EQ(first.linear_mps, 1.2);
  EXPECT_DOUBLE_EQ(first.angular_radps, 0.0);
  EXPECT_EQ(first.stamp_ns, 250000000);
  const DriveResult result = Drive(driver.get(), Pose2D{}, 8.0);
  EXPECT_NEAR(result.pose.x_m, 6.0, 0.05);
  EXPECT_NEAR(result.pose.y_m, 0.0, 1e-9);
  // 6 m at 1.2 m/s is 5 s, plus the slow-down over the last 0.3 m.
  EXPECT_GT(result.arrival_s, 5.0);
  EXPECT_LT(result.arrival_s, 6.0);
}

TEST(ScriptedDriver, DrivesThroughTheScenarioRouteBeforeTheGoal) {
  Scenario scenario;
  scenario.robot.profile = RobotProfile::kJackal;
  scenario.robot.goal_m = Eigen::Vector2d(6.0, 0.0);
  // The first point asks more than the Jackal's 1.2 m/s; the second is slow.
  scenario.robot.route = {Eigen::Vector3d(2.0, -1.0, 2.0), Eigen::Vector3d(4.0, -1.0, 0.5)};
  std::unique_ptr<Driver> driver = MakeDriver("scripted", scenario);
  const VelocityCommand first = driver->Command(0.0, Pose2D{0.0, 0.0, std::atan2(-1.0, 2.0)});
  EXPECT_DOUBLE_EQ(first.linear_mps, 1.2);
  double min_y_m = 0.0;
  Pose2D pose{0.0, 0.0, std::atan2(-1.0, 2.0)};
  VelocityCommand command;
  for (int ms = 0; ms < 20000; ++ms) {
    if (ms % 100 == 0) command = driver->Command(ms / 1000.0, pose);
    pose = IntegrateUnicycle(pose, command, 0.001);
    min_y_m = std::min(min_y_m, pose.y_m);
  }
  // It went out to y = -1 (within the pass radius) and ended at the goal.
  EXPECT_LT(min_y_m, -0.7);
  EXPECT_NEAR(pose.x_m, 6.0, 0.05);
  EXPECT_NEAR(pose.y_m, 0.0, 0.05);
}

TEST(ScriptedDriver, IsDeterministic) {
  ScriptedDriverConfig config;
  config.waypoints = {{Eigen::Vector2d(2.0, 1.0), 1.0}};
  ScriptedDriver a(config);
  ScriptedDriver b(config);
  const DriveResult ra = Drive(&a, Pose2D{0, 0, 0.3}, 5.0);
  const DriveResult rb = Drive(&b, Pose2D{0, 0, 0.3}, 5.0);
  EXPECT_EQ(ra.pose.x_m, rb.pose.x_m);
  EXPECT_EQ(ra.pose.y_m, rb.pose.y_m);
}

TEST(ScriptedDriver, RejectsBadConfigs) {
  ScriptedDriverConfig config;
  try {
    ScriptedDriver driver(config);
    FAIL() << "no waypoints accepted";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "scripted driver: waypoints must not be empty");
  }
  config.waypoints = {{Eigen::Vector2d(1.0, 0.0), -0.2}};
  EXPECT_THROW(ScriptedDriver{config}, Error);
}

TEST(MakeDriver, UnknownNameListsTheKnownOnes) {
  try {
    MakeDriver("planner9", Scenario{});
    FAIL() << "unknown driver accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kConfig);
    EXPECT_STREQ(e.what(), "driver 'planner9' is unknown (expected one of: scripted, pccbf)");
  }
}

}  // namespace
}  // namespace pccbf::samples
