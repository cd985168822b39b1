#include "pipeline/baselines/depth_cbf_qp.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/planner_inputs.hpp"

namespace pccbf::pipeline {
namespace {

using testing::OdometryAt;

// The goal 5 m ahead.
PlanningConfigs GoalAhead() {
  PlanningConfigs c;
  c.mpc.goal_x_m = 5.0;
  return c;
}

TEST(BaselinesDepthCbfQp, NominalCommandTurnsTowardTheGoal) {
  // The goal 90 degrees to the left: no forward speed (cos e = 0), turn rate clamped at 1.2.
  const UnicycleInput u = NominalCommand({0.0, 0.0, 0.0}, {0.0, 3.0}, DepthCbfQpConfig{}, RobotConfig{});
  EXPECT_NEAR(u.v_mps, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(u.omega_radps, 1.2);
}

TEST(BaselinesDepthCbfQp, WithoutPointsTheCommandIsNominal) {
  const PlanningConfigs c = GoalAhead();
  DepthCbfQp planner(c, DepthCbfQpConfig{});
  PerceptionOutput frame;
  frame.frame_points_W = {{0.8, 0.0, 1.2}};  // Above the height band: not a barrier.
  const PlanResult plan = planner.Step({0, OdometryAt(0, {}), frame});
  EXPECT_EQ(plan.status, SolveStatus::kSucceeded);
  EXPECT_TRUE(plan.risk_points.empty());
  EXPECT_DOUBLE_EQ(plan.command.v_mps, 1.2);
  EXPECT_DOUBLE_EQ(plan.command.omega_radps, 0.0);
}

TEST(BaselinesDepthCbfQp, APointAheadSlowsTheRobotAndItsBarrierHolds) {
  // A point 0.7 m ahead, 5 cm left: the filtered command is slower than the nominal 1.2 m/s,
  // every barrier row holds at it, and the active one binds.
  const PlanningConfigs c = GoalAhead();
  DepthCbfQp planner(c, DepthCbfQpConfig{});
  PerceptionOutput frame;
  frame.frame_points_W = {{0.7, 0.05, 0.2}, {0.7, 0.05, 0.3}};
  const PlanResult plan = planner.Step({0, OdometryAt(0, {}), frame});
  ASSERT_EQ(plan.status, SolveStatus::kSucceeded);
  ASSERT_EQ(plan.cbf_values.size(), 2u);
  EXPECT_LT(plan.command.v_mps, 1.0);
  double least = 1e9;
  for (const CbfValue& v : plan.cbf_values) {
    EXPECT_GE(v.margin, -1e-9);
    least = std::min(least, v.margin);
  }
  EXPECT_NEAR(least, 0.0, 1e-9);
  EXPECT_EQ(plan.risk_points.front().source, RiskSource::kDepthPoint);
}

TEST(BaselinesDepthCbfQp, TheRowIsTheLookAheadBarrierDerivative) {
  // dh/dt of h = |p_l - o|^2 - delta^2 along u, by central differences over a 1 ms step,
  // matches a^T u.
  const DepthCbfQpConfig config;
  const UnicycleState x{0.3, -0.2, 0.4};
  const Eigen::Vector2d o(1.1, 0.4);
  const HalfPlane row = DepthBarrierRow(x, o, 0.333, config);
  const UnicycleInput u{0.8, -0.5};
  const auto h = [&](double t) {
    const double theta = x.theta_rad + t * u.omega_radps;
    // The unicycle's exact motion under constant u.
    const Eigen::Vector2d p = x.position_m() + u.v_mps / u.omega_radps *
                                                   Eigen::Vector2d(std::sin(theta) - std::sin(x.theta_rad),
                                                                   std::cos(x.theta_rad) - std::cos(theta));
    const Eigen::Vector2d p_l = p + config.lookahead_m * Eigen::Vector2d(std::cos(theta), std::sin(theta));
    return (p_l - o).squaredNorm() - 0.333 * 0.333;
  };
  const double dh_dt = (h(1e-3) - h(-1e-3)) / 2e-3;
  EXPECT_NEAR(row.a.dot(Eigen::Vector2d(u.v_mps, u.omega_radps)), dh_dt, 1e-6);
  EXPECT_NEAR(row.b, -config.alpha_hz * h(0.0), 1e-12);
}

}  // namespace
}  // namespace pccbf::pipeline
