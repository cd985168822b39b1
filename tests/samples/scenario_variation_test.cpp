#include "samples/scenario_variation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "samples/builtin_scenarios.hpp"

namespace pccbf::samples {
namespace {

TEST(ScenarioVariation, SameSeedAndIndexGiveTheSameScenarioAndOthersDiffer) {
  const Scenario base = LoadBuiltinScenario("comparison");
  const Scenario a = VaryScenario(base, {}, 7, 3);
  const Scenario b = VaryScenario(base, {}, 7, 3);
  const Scenario c = VaryScenario(base, {}, 7, 4);
  EXPECT_EQ(a.robot.start.x_m, b.robot.start.x_m);
  EXPECT_EQ(a.robot.start.yaw_rad, b.robot.start.yaw_rad);
  EXPECT_EQ(a.pedestrians[0].start_time_s, b.pedestrians[0].start_time_s);
  EXPECT_NE(a.robot.start.y_m, c.robot.start.y_m);
  EXPECT_NE(a.pedestrians[0].start_time_s, c.pedestrians[0].start_time_s);
}

TEST(ScenarioVariation, VariationsStayWithinTheirBoundsAndLeaveTheWorld) {
  // 200 runs: start within 0.1 m and 0.1 rad, pedestrian delays in [0, 3) s, obstacles and goal
  // untouched.
  const Scenario base = LoadBuiltinScenario("comparison");
  const ScenarioVariation variation;
  double largest_delay_s = 0.0;
  for (std::uint64_t i = 0; i < 200; ++i) {
    const Scenario v = VaryScenario(base, variation, 1, i);
    EXPECT_LE(std::abs(v.robot.start.x_m - base.robot.start.x_m), 0.1);
    EXPECT_LE(std::abs(v.robot.start.y_m - base.robot.start.y_m), 0.1);
    EXPECT_LE(std::abs(v.robot.start.yaw_rad - base.robot.start.yaw_rad), 0.1);
    const double delay_s = v.pedestrians[0].start_time_s - base.pedestrians[0].start_time_s;
    EXPECT_GE(delay_s, 0.0);
    EXPECT_LT(delay_s, 3.0);
    largest_delay_s = std::max(largest_delay_s, delay_s);
    EXPECT_EQ(v.obstacles.size(), base.obstacles.size());
    EXPECT_EQ(v.robot.goal_m, base.robot.goal_m);
  }
  EXPECT_GT(largest_delay_s, 2.5);  // The draws cover the range.
}

}  // namespace
}  // namespace pccbf::samples
