#include "pipeline/planning/planning_stage.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "common/error.hpp"

namespace pccbf::pipeline {
namespace {

constexpr TimeNs kTick = 100'000'000;  // 10 Hz

OdometrySample Odometry(TimeNs t, const UnicycleState& x) {
  OdometrySample odom;
  odom.stamp_ns = t;
  odom.X_WB = Eigen::Translation3d(x.x_m, x.y_m, 0.0) * Eigen::AngleAxisd(x.theta_rad, Eigen::Vector3d::UnitZ());
  return odom;
}

// A pillar of voxel centres 2 m ahead, 5 cm off the line, and a walker crossing at x = 4.5
// from y = 2.5 at 0.8 m/s.
PerceptionOutput World(TimeNs t) {
  PerceptionOutput out;
  out.stamp_ns = t;
  for (double x = 1.95; x < 2.2; x += 0.1) {
    for (double y = -0.05; y < 0.2; y += 0.1) {
      out.static_occupied_W.emplace_back(x, y, 0.15);
      out.static_occupied_W.emplace_back(x, y, 0.25);
    }
  }
  DynamicObstacle walker;
  walker.track_id = 3;
  walker.velocity_mps = {0.0, -0.8};
  walker.position_m = Eigen::Vector2d(4.5, 2.5) + t * 1e-9 * walker.velocity_mps;
  for (double dx : {-0.1, 0.1}) {
    for (double dy : {-0.1, 0.1}) walker.points_W.emplace_back(walker.position_m.x() + dx, walker.position_m.y() + dy, 0.2);
  }
  out.dynamic_points_W = walker.points_W;
  out.dynamic_obstacles = {walker};
  return out;
}

// Runs `ticks` ticks in closed loop: the command drives the unicycle model between ticks.
std::vector<PlanResult> Drive(const PlanningConfigs& configs, int ticks) {
  PlanningStage planner(configs);
  UnicycleState x;
  std::vector<PlanResult> results;
  for (int i = 0; i < ticks; ++i) {
    const TimeNs t = i * kTick;
    const PerceptionOutput world = World(t);
    results.push_back(planner.Step({t, Odometry(t, x), world}));
    const UnicycleInput u = results.back().command;
    const double dt = kTick * 1e-9;
    x = {x.x_m + dt * u.v_mps * std::cos(x.theta_rad), x.y_m + dt * u.v_mps * std::sin(x.theta_rad),
         x.theta_rad + dt * u.omega_radps};
  }
  return results;
}

TEST(PlanningStage, ClosedLoopAvoidsThePillarAndIsBitIdentical) {
  const PlanningConfigs configs;  // paper
  const std::vector<PlanResult> a = Drive(configs, 40);
  const std::vector<PlanResult> b = Drive(configs, 40);
  bool saw_static = false;
  bool saw_dynamic = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE("tick " + std::to_string(i));
    EXPECT_EQ(a[i].status, SolveStatus::kSucceeded);
    EXPECT_FALSE(a[i].fallback_used);
    EXPECT_EQ(a[i].command.v_mps, b[i].command.v_mps);
    EXPECT_EQ(a[i].command.omega_radps, b[i].command.omega_radps);
    EXPECT_EQ(a[i].objective, b[i].objective);
    EXPECT_EQ(a[i].iterations, b[i].iterations);
    ASSERT_EQ(a[i].states.size(), b[i].states.size());
    for (std::size_t k = 0; k < a[i].states.size(); ++k) EXPECT_EQ(a[i].states[k].y_m, b[i].states[k].y_m);
    ASSERT_EQ(a[i].risk_points.size(), b[i].risk_points.size());
    for (const RiskPoint& r : a[i].risk_points) {
      saw_static |= r.kind == RiskKind::kStatic;
      saw_dynamic |= r.kind == RiskKind::kDynamic;
    }
    // A dynamic point constrains its own step; a static one every step it can bind at, so the
    // steps of one static point run up to N - 1.
    std::vector<int> last_step(a[i].risk_points.size(), -1);
    for (const CbfValue& v : a[i].cbf_values) {
      const RiskPoint& r = a[i].risk_points[v.risk_index];
      if (r.kind == RiskKind::kDynamic) {
        EXPECT_EQ(v.step, r.step);
      }
      last_step[v.risk_index] = std::max(last_step[v.risk_index], v.step);
    }
    for (std::size_t r = 0; r < last_step.size(); ++r) {
      if (a[i].risk_points[r].kind == RiskKind::kStatic) {
        EXPECT_EQ(last_step[r], configs.mpc.horizon - 1);
      }
    }
    for (const CbfValue& v : a[i].cbf_values) EXPECT_GE(v.margin, -1e-6);
    // The robot itself (state 0) keeps delta_s from every pillar voxel and delta_d from the
    // walker's points, within 1 cm: eq. (11) constrains one point of P_dyn,k per step, the one
    // nearest the previous prediction, and another corner of the walker can come 5 mm nearer.
    const PerceptionOutput world = World(static_cast<TimeNs>(i) * kTick);
    for (const Eigen::Vector3d& p : world.static_occupied_W) {
      EXPECT_GE((a[i].states[0].position_m() - p.head<2>()).norm(), configs.cbf.delta_s_m - 1e-3);
    }
    for (const Eigen::Vector3d& p : world.dynamic_points_W) {
      EXPECT_GE((a[i].states[0].position_m() - p.head<2>()).norm(), configs.cbf.delta_d_m - 1e-2);
    }
  }
  EXPECT_TRUE(saw_static);
  EXPECT_TRUE(saw_dynamic);
  EXPECT_GT(a.back().states[0].x_m, 2.5);  // it got past the pillar
}

// The least distance from a plan's states to the pillar's voxels, m.
double PillarClearance(const PlanResult& plan) {
  double nearest_m = 1e9;
  for (const UnicycleState& x : plan.states) {
    for (const Eigen::Vector3d& p : World(0).static_occupied_W) {
      nearest_m = std::min(nearest_m, (x.position_m() - p.head<2>()).norm());
    }
  }
  return nearest_m;
}

TEST(PlanningStage, APlanThatMeetsAnUnconstrainedObstacleIsSolvedAgain) {
  // The first tick has no previous prediction, so no risk point: the paper's plan runs through
  // the pillar. Checking the plan finds its forward and inverse hits and solves again.
  PlanningConfigs paper;
  paper.risk.plan_rechecks = 0;
  const PlanResult once = PlanningStage(paper).Step({0, Odometry(0, {}), World(0)});
  EXPECT_EQ(once.plan_rechecks, 0);
  EXPECT_TRUE(once.risk_points.empty());
  EXPECT_LT(PillarClearance(once), 0.1);  // through it: the voxel centres are 5 cm off the line

  const PlanningConfigs ours;
  const PlanResult checked = PlanningStage(ours).Step({0, Odometry(0, {}), World(0)});
  EXPECT_EQ(checked.status, SolveStatus::kSucceeded);
  EXPECT_GE(checked.plan_rechecks, 1);
  EXPECT_LE(checked.plan_rechecks, ours.risk.plan_rechecks);
  EXPECT_FALSE(checked.risk_points.empty());
  EXPECT_GT(checked.iterations, once.iterations);
  EXPECT_GE(PillarClearance(checked), ours.cbf.delta_s_m - 1e-3);
}

TEST(PlanningStage, UpstreamSettingsSolveWithKfCentreRows) {
  PlanningConfigs c;
  c.ftd.model = PredictionModel::kObsKf;
  c.ftd.time_base = KalmanTimeBase::kFixed;
  c.risk.static_detection = StaticDetection::kThresholds;
  c.risk.inverse_second_half_only = true;
  c.risk.use_nearest_step1_point = true;
  c.risk.use_occupied_state_point = true;
  c.risk.use_last_step = false;
  c.risk.history_dedup = false;
  c.risk.history_removal = HistoryRemoval::kXAhead;
  c.risk.dynamic_source = DynamicRiskSource::kKfCentre;
  c.cbf.gamma = 0.7;
  c.cbf.delta_s_m = 0.333;
  c.cbf.delta_d_m = 0.533;
  c.cbf.barrier = BarrierForm::kLinear;
  c.solver.use_warm_start = false;
  const std::vector<PlanResult> results = Drive(c, 20);
  for (std::size_t i = 0; i < results.size(); ++i) {
    SCOPED_TRACE("tick " + std::to_string(i));
    EXPECT_TRUE(results[i].status == SolveStatus::kSucceeded || results[i].status == SolveStatus::kAcceptable);
    EXPECT_FALSE(results[i].warm_started);
    int kf = 0;
    for (const RiskPoint& r : results[i].risk_points) kf += r.source == RiskSource::kKfCentre;
    EXPECT_EQ(kf, i == 0 ? 0 : 29);  // obs_kf predicts from its second measurement
  }
}

TEST(PlanningStage, FallbackAppliesTheLastSuccessShifted) {
  // A terminal set 0.4 m around a goal 2 m ahead is reachable from the start; after the
  // robot is moved 10 m back it is not, and the planner falls back (§III-D).
  PlanningConfigs c;
  c.mpc.goal_x_m = 2.0;
  c.mpc.use_terminal_set = true;
  c.mpc.terminal_radius_m = 0.4;
  c.solver.max_iter = 100;
  c.mpc.fallback = FallbackRule::kPreviousPlan;
  PlanningStage planner(c);
  const PerceptionOutput empty;
  const PlanResult first = planner.Step({0, Odometry(0, {}), empty});
  ASSERT_EQ(first.command_source, CommandSource::kSolution);
  ASSERT_GT(first.inputs[2].v_mps, 0.5);
  const PlanResult second = planner.Step({2 * kTick, Odometry(2 * kTick, {-10.0, 0.0, 0.0}), empty});
  EXPECT_NE(second.status, SolveStatus::kSucceeded);
  EXPECT_TRUE(second.fallback_used);
  EXPECT_EQ(second.command_source, CommandSource::kFallback);
  // Two ticks later: input 2 of the last success.
  EXPECT_EQ(second.command.v_mps, first.inputs[2].v_mps);
  EXPECT_EQ(second.command.omega_radps, first.inputs[2].omega_radps);
  EXPECT_EQ(second.states[0].x_m, first.states[2].x_m);

  // Braking keeps that input's turn rate and stops; the plan given turns in place at x_0.
  c.mpc.fallback = FallbackRule::kBrake;
  PlanningStage braking(c);
  ASSERT_EQ(braking.Step({0, Odometry(0, {}), empty}).command_source, CommandSource::kSolution);
  const PlanResult braked = braking.Step({2 * kTick, Odometry(2 * kTick, {-10.0, 0.0, 0.0}), empty});
  EXPECT_EQ(braked.command_source, CommandSource::kFallback);
  EXPECT_EQ(braked.command.v_mps, 0.0);
  EXPECT_EQ(braked.command.omega_radps, first.inputs[2].omega_radps);
  for (const UnicycleState& x : braked.states) EXPECT_EQ(x.x_m, -10.0);

  PlanningStage never(c);
  const PlanResult none = never.Step({0, Odometry(0, {-10.0, 0.0, 0.0}), empty});
  EXPECT_EQ(none.command_source, CommandSource::kNoSolution);
  EXPECT_EQ(none.command.v_mps, 0.0);
  EXPECT_EQ(none.command.omega_radps, 0.0);
}

TEST(PlanningStage, ZeroCommandAtTheGoal) {
  PlanningConfigs c;
  c.mpc.goal_x_m = 0.03;
  PlanningStage planner(c);
  const PlanResult r = planner.Step({0, Odometry(0, {}), PerceptionOutput{}});
  EXPECT_EQ(r.command_source, CommandSource::kGoalReached);
  EXPECT_EQ(r.command.v_mps, 0.0);
}

TEST(PlanningStage, PoseGivesAWrappedHeading) {
  const UnicycleState x = StateFromPose(Odometry(0, {1.5, -2.0, 3.0 * 3.14159265358979323846 / 2}).X_WB);
  EXPECT_DOUBLE_EQ(x.x_m, 1.5);
  EXPECT_DOUBLE_EQ(x.y_m, -2.0);
  EXPECT_NEAR(x.theta_rad, -3.14159265358979323846 / 2, 1e-12);
}

TEST(PlanningStage, RejectsAnFtdStepOtherThanTheMpcStep) {
  PlanningConfigs c;
  c.ftd.step_s = 0.05;
  try {
    PlanningStage planner(c);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "ftd.step_s (0.050000) must equal mpc.dt_s (0.100000): step k of the FTD map is step k of the NMPC");
  }
  c = PlanningConfigs{};
  c.ftd.num_steps = 20;
  EXPECT_THROW(PlanningStage{c}, Error);
}

}  // namespace
}  // namespace pccbf::pipeline
