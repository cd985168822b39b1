#include "pipeline/baselines/dcbf_nmpc.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.hpp"
#include "tests/support/planner_inputs.hpp"

namespace pccbf::pipeline {
namespace {

using testing::OdometryAt;

constexpr TimeNs kTick = 100'000'000;  // 10 Hz

// A 0.6 m wide slab of voxel centres 1.5 m ahead across the line, 0.2 m more on its left, in
// the height band (off-centre, so that the way round is to the right).
PerceptionOutput Slab(TimeNs t) {
  PerceptionOutput out;
  out.stamp_ns = t;
  for (double y = -0.1; y < 0.51; y += 0.1) {
    out.static_occupied_W.emplace_back(1.5, y, 0.15);
    out.static_occupied_W.emplace_back(1.6, y, 0.25);
  }
  return out;
}

PlanningConfigs Configs() {
  PlanningConfigs c;
  c.mpc.goal_x_m = 4.0;
  return c;
}

TEST(BaselinesDcbfNmpc, StaticEllipsesAreOnePerClusterNearestFirst) {
  // Two clusters 2 m apart and one beyond max_range_m: two ellipses, the nearer first.
  std::vector<Eigen::Vector3d> points = {
      {3.0, 0.0, 0.0}, {3.1, 0.0, 0.0}, {1.0, 0.5, 0.0}, {1.0, 0.6, 0.0}, {9.0, 0.0, 0.0}};
  DcbfNmpcConfig config;
  const std::vector<Ellipse> ellipses = StaticEllipses(points, {0.0, 0.0}, config, 0.05);
  ASSERT_EQ(ellipses.size(), 2u);
  EXPECT_NEAR(ellipses[0].centre_m.x(), 1.0, 1e-12);
  EXPECT_NEAR(ellipses[0].centre_m.y(), 0.55, 1e-12);
  EXPECT_NEAR(ellipses[1].centre_m.x(), 3.05, 1e-12);
  config.max_ellipses = 1;
  EXPECT_EQ(StaticEllipses(points, {0.0, 0.0}, config, 0.05).size(), 1u);
}

TEST(BaselinesDcbfNmpc, PlansAroundTheInflatedEllipseWithIpopt) {
  // The plan of a real solve keeps every state outside the slab's ellipse inflated by delta_s
  // (h >= 0 up to Ipopt's tolerance, every row's margin >= 0) and leaves the line to the right
  // to get around it.
  const PlanningConfigs c = Configs();
  DcbfNmpc planner(c, DcbfNmpcConfig{});
  UnicycleState x;
  for (int i = 0; i < 5; ++i) {
    const TimeNs t = i * kTick;
    const PlanResult plan = planner.Step({t, OdometryAt(t, x), Slab(t)});
    ASSERT_EQ(plan.status, SolveStatus::kSucceeded) << "tick " << i;
    ASSERT_EQ(planner.static_ellipses().size(), 1u);
    const Ellipse& e = planner.static_ellipses().front();
    const Eigen::Matrix2d M = EllipseMetric(e, c.cbf.delta_s_m);
    double rightmost_m = 0.0;
    for (const UnicycleState& s : plan.states) {
      const Eigen::Vector2d d = s.position_m() - e.centre_m;
      EXPECT_GE(d.dot(M * d), 1.0 - 1e-6) << "tick " << i;
      rightmost_m = std::min(rightmost_m, s.y_m);
    }
    EXPECT_LT(rightmost_m, -0.3) << "tick " << i;
    for (const CbfValue& v : plan.cbf_values) EXPECT_GE(v.margin, -1e-6) << "tick " << i << " step " << v.step;
    EXPECT_EQ(plan.risk_points.size(), 1u);
    EXPECT_EQ(plan.risk_points.front().source, RiskSource::kEllipse);
    x = testing::EulerStep(x, plan.command, kTick * 1e-9);
  }
}

TEST(BaselinesDcbfNmpc, RefusesAnFtdMapThatCannotPredictTheHorizon) {
  PlanningConfigs c = Configs();
  c.ftd.num_steps = c.mpc.horizon - 1;
  try {
    DcbfNmpc planner(c, DcbfNmpcConfig{});
    FAIL() << "accepted ftd.num_steps < mpc.horizon";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("ftd.num_steps (29) must be >= mpc.horizon (30)"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace pccbf::pipeline
