#include "pipeline/planning/cbf_nmpc.hpp"

#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/test_support.hpp"

namespace pccbf::pipeline {
namespace {

struct Configs {
  MpcConfig mpc;
  CbfConfig cbf;
  SolverConfig solver;
  RobotConfig robot;
};

// Static rows for every step, as the planning stage makes them.
void AddStaticPoint(const Eigen::Vector2d& o, double delta_m, std::int64_t key, int N,
                    NmpcProblem* problem) {
  for (int k = 0; k < N; ++k) {
    CbfRow row;
    row.step = k;
    row.point_m = o;
    row.next_point_m = o;
    row.delta_m = delta_m;
    row.key = key;
    problem->rows.push_back(row);
  }
}

// A random instance near the obstacles: 3 static points at every step, 5 dynamic rows.
NmpcProblem RandomProblem(std::mt19937* rng, int N, double delta_m, NmpcWarmStart* at) {
  std::uniform_real_distribution<double> pos(-1.0, 3.0);
  std::uniform_real_distribution<double> small(-0.3, 0.3);
  std::uniform_int_distribution<int> step(0, N - 1);
  NmpcProblem p;
  p.initial = {small(*rng), small(*rng), 4.0 * small(*rng)};
  p.goal = {4.0 + pos(*rng), pos(*rng), 3.0 * small(*rng)};
  for (int k = 0; k < N; ++k) p.reference_m.emplace_back(pos(*rng), pos(*rng));
  for (int i = 0; i < 3; ++i) AddStaticPoint({pos(*rng), pos(*rng)}, delta_m, i, N, &p);
  for (int i = 0; i < 5; ++i) {
    CbfRow row;
    row.step = step(*rng);
    row.point_m = {pos(*rng), pos(*rng)};
    row.next_point_m = row.point_m + Eigen::Vector2d(small(*rng), small(*rng));
    row.delta_m = delta_m + 0.2;
    row.key = 100 + i;
    p.rows.push_back(row);
  }
  at->states.resize(N + 1);
  at->inputs.resize(N);
  for (auto& s : at->states) s = {pos(*rng), pos(*rng), 4.0 * small(*rng)};
  at->states[0] = p.initial;
  for (auto& u : at->inputs) u = {0.6 + small(*rng), 2.0 * small(*rng)};
  return p;
}

TEST(PlanningCbfNmpc, DerivativeCheckerFindsNoErrorOnRandomProblems) {
  // Ipopt's second-order derivative test (perturbation 1e-6, tolerance 1e-4, the settings of
  // nmpc-anchor.md §4) on both barrier forms, with and without the terminal set.
  testing::TempDir dir;
  std::mt19937 rng(20261215);
  int checks = 0;
  for (const BarrierForm barrier : {BarrierForm::kSquared, BarrierForm::kLinear}) {
    for (const bool terminal : {false, true}) {
      for (int trial = 0; trial < 2; ++trial) {
        Configs c;
        c.mpc.horizon = 13;
        c.mpc.use_terminal_set = terminal;
        c.cbf.barrier = barrier;
        c.cbf.gamma = barrier == BarrierForm::kLinear ? 0.7 : 0.9;
        NmpcWarmStart at;
        const NmpcProblem problem = RandomProblem(&rng, c.mpc.horizon, 0.333, &at);
        NmpcSolver solver(c.mpc, c.cbf, c.solver, c.robot);
        const std::string log = solver.CheckDerivatives(
            problem, at, trial == 0 ? 0.0 : 0.1, (dir / ("check" + std::to_string(checks++))).string());
        SCOPED_TRACE(std::string(barrier == BarrierForm::kLinear ? "linear" : "squared") +
                     (terminal ? " terminal" : "") + " trial " + std::to_string(trial));
        // The checker ran on the Hessian too, and found nothing.
        EXPECT_NE(log.find("Starting derivative checker for second derivatives"), std::string::npos) << log;
        EXPECT_NE(log.find("No errors detected by derivative checker"), std::string::npos) << log;
        EXPECT_EQ(log.find("Derivative checker detected"), std::string::npos) << log;
      }
    }
  }
}

TEST(PlanningCbfNmpc, BlockLdltAndMumpsReachTheSamePlan) {
  // The KKT solver changes how Ipopt's Newton systems are solved, not the problem: on random
  // problems with static and dynamic rows, cold and warm, both reach the same optimum.
  std::mt19937 rng(17);
  int solved = 0;
  for (int trial = 0; trial < 8; ++trial) {
    Configs c;
    NmpcWarmStart at;
    const NmpcProblem problem = RandomProblem(&rng, c.mpc.horizon, c.cbf.delta_s_m, &at);
    std::vector<NmpcSolution> solutions;
    for (const LinearSolver linear : {LinearSolver::kBlockLdlt, LinearSolver::kMumps}) {
      c.solver.linear_solver = linear;
      solutions.push_back(NmpcSolver(c.mpc, c.cbf, c.solver, c.robot).Solve(problem, trial % 2 ? &at : nullptr));
    }
    SCOPED_TRACE("trial " + std::to_string(trial));
    EXPECT_EQ(solutions[0].success, solutions[1].success);
    if (!solutions[0].success || !solutions[1].success) continue;
    ++solved;
    EXPECT_NEAR(solutions[0].objective, solutions[1].objective, 1e-6 * std::abs(solutions[1].objective));
    for (int k = 0; k <= c.mpc.horizon; ++k) {
      EXPECT_NEAR((solutions[0].states[k].position_m() - solutions[1].states[k].position_m()).norm(), 0.0, 1e-4)
          << "step " << k;
    }
  }
  EXPECT_GE(solved, 6);
}

TEST(PlanningCbfNmpc, RowsBeyondTheBindingDistanceCannotBind) {
  // From any x_k at D* or more from o, no move of at most s violates the row; from just inside
  // D*, the move straight at o does.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-3.14159, 3.14159);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double s = 0.12;  // 1.2 m/s over 0.1 s
  for (const BarrierForm barrier : {BarrierForm::kSquared, BarrierForm::kLinear}) {
    CbfConfig cbf;
    cbf.barrier = barrier;
    cbf.gamma = barrier == BarrierForm::kLinear ? 0.7 : 0.9;
    const double delta = 0.333;
    const double d_star = MinBindingDistance(cbf, delta, s);
    const Eigen::Vector2d o(1.0, -2.0);
    auto row = [&](const Eigen::Vector2d& x, const Eigen::Vector2d& x1) {
      return BarrierValue(cbf, x1, o, delta) - (1.0 - cbf.gamma) * BarrierValue(cbf, x, o, delta);
    };
    for (int i = 0; i < 2000; ++i) {
      const double a = angle(rng);
      const Eigen::Vector2d x = o + (d_star + 1e-3 + 2.0 * unit(rng)) * Eigen::Vector2d(std::cos(a), std::sin(a));
      const double b = angle(rng);
      const Eigen::Vector2d x1 = x + s * unit(rng) * Eigen::Vector2d(std::cos(b), std::sin(b));
      EXPECT_GE(row(x, x1), -1e-6);
    }
    const Eigen::Vector2d inside = o + Eigen::Vector2d(d_star - 0.01, 0.0);
    EXPECT_LT(row(inside, inside - Eigen::Vector2d(s, 0.0)), 0.0);
  }
}

// Straight to a goal 15 m ahead past one risk point 1.5 m ahead, 2 cm off the line (a point
// exactly on it makes the problem symmetric and its y gradient zero).
NmpcProblem PointOnTheLine(const Configs& c) {
  NmpcProblem p;
  p.goal = {15.0, 0.0, 0.0};
  AddStaticPoint({1.5, 0.02}, c.cbf.delta_s_m, 1, c.mpc.horizon, &p);
  return p;
}

void ExpectBendsAround(const Configs& c) {
  NmpcSolver solver(c.mpc, c.cbf, c.solver, c.robot);
  const NmpcProblem problem = PointOnTheLine(c);
  NmpcWarmStart still;
  still.states.assign(c.mpc.horizon + 1, problem.initial);
  still.inputs.assign(c.mpc.horizon, UnicycleInput{});
  const NmpcSolution s = solver.Solve(problem, &still);
  ASSERT_TRUE(s.success) << SolveStatusName(s.status);
  EXPECT_NEAR(s.objective, PlanCost(c.mpc, problem, s.states, s.inputs), 1e-9 * s.objective);
  const Eigen::Vector2d o = problem.rows.front().point_m;
  double max_abs_y = 0.0;
  for (const UnicycleState& x : s.states) {
    // Every predicted state keeps h >= 0 (Ipopt's tolerance aside).
    EXPECT_GE(BarrierValue(c.cbf, x.position_m(), o, c.cbf.delta_s_m), -1e-6);
    max_abs_y = std::max(max_abs_y, std::abs(x.y_m));
  }
  EXPECT_GT(max_abs_y, 0.5 * c.cbf.delta_s_m);     // it bends
  EXPECT_GT(s.states.back().x_m, 2.0);              // and passes the point
  for (const UnicycleInput& u : s.inputs) {
    EXPECT_LE(u.v_mps, c.robot.max_linear_mps + 1e-6);
    EXPECT_GE(u.v_mps, c.robot.min_linear_mps - 1e-6);
    EXPECT_LE(std::abs(u.omega_radps), c.robot.max_angular_radps + 1e-6);
  }
}

TEST(PlanningCbfNmpc, PlanBendsAroundARiskPointOnTheLineSquaredBarrier) {
  Configs c;  // paper: squared, gamma 0.9, delta 0.271
  ExpectBendsAround(c);
}

TEST(PlanningCbfNmpc, PlanBendsAroundARiskPointOnTheLineLinearBarrier) {
  Configs c;  // upstream: linear, gamma 0.7, delta_s 0.333
  c.cbf.barrier = BarrierForm::kLinear;
  c.cbf.gamma = 0.7;
  c.cbf.delta_s_m = 0.333;
  c.cbf.delta_d_m = 0.533;
  ExpectBendsAround(c);
}

// Cold solves of `problem` with cbf.use_inside_recovery off (expected to fail) and on
// (expected to succeed, into `recovered`).
void ExpectOnlyRecoverySolves(Configs c, const NmpcProblem& problem, NmpcSolution* recovered) {
  c.cbf.use_inside_recovery = false;
  const NmpcSolution strict = NmpcSolver(c.mpc, c.cbf, c.solver, c.robot).Solve(problem, nullptr);
  EXPECT_FALSE(strict.success) << SolveStatusName(strict.status);
  c.cbf.use_inside_recovery = true;
  *recovered = NmpcSolver(c.mpc, c.cbf, c.solver, c.robot).Solve(problem, nullptr);
  ASSERT_TRUE(recovered->success) << SolveStatusName(recovered->status);
}

// The robot heads straight at a point it has just seen 0.2 m away, inside delta_s = 0.271 m
// (the dense world's deadlock, deeper than Ipopt's acceptable violation): eq. (4) would need h
// to recover by 90 % a step while the first moves are along the heading, so the solve fails;
// with the shifted barrier it succeeds and never comes closer.
TEST(PlanningCbfNmpc, StartingInsideABarrierTheRobotTurnsAwayInsteadOfFailing) {
  Configs c;
  c.robot.min_linear_mps = 0.0;
  NmpcProblem problem;
  problem.goal = {15.0, 0.0, 0.0};
  const Eigen::Vector2d o(0.2, 0.02);
  AddStaticPoint(o, c.cbf.delta_s_m, 1, c.mpc.horizon, &problem);
  const double h0 = BarrierValue(c.cbf, problem.initial.position_m(), o, c.cbf.delta_s_m);
  ASSERT_LT(h0, 0.0);

  NmpcSolution recovered;
  ASSERT_NO_FATAL_FAILURE(ExpectOnlyRecoverySolves(c, problem, &recovered));
  EXPECT_DOUBLE_EQ(CbfRowLowerBound(c.cbf, problem.rows.front(), problem.initial.position_m()), c.cbf.gamma * h0);
  for (int k = 0; k < c.mpc.horizon; ++k) {
    const double now = BarrierValue(c.cbf, recovered.states[k].position_m(), o, c.cbf.delta_s_m);
    const double next = BarrierValue(c.cbf, recovered.states[k + 1].position_m(), o, c.cbf.delta_s_m);
    // Eq. (4) for h - h0, so never closer than at the start.
    EXPECT_GE((next - h0) - (1.0 - c.cbf.gamma) * (now - h0), -1e-6) << "step " << k;
    EXPECT_GE(next, h0 - 1e-6) << "step " << k;
  }
}

// A pedestrian walks head-on at a robot that cannot reverse, from 0.7 m at 1 m/s with
// delta_d = 0.533 m: within two steps no plan keeps eq. (4), so the strict problem has no
// solution. With the bound lowered to what the robot held at x_0 achieves, it solves, and
// every row does at least as well as stopping would.
TEST(PlanningCbfNmpc, APedestrianClosingInLeavesAPlanAtLeastAsGoodAsStopping) {
  Configs c;
  c.robot.min_linear_mps = 0.0;
  c.cbf.delta_d_m = 0.533;
  NmpcProblem problem;
  problem.goal = {15.0, 0.0, 0.0};
  const auto pedestrian = [&](int k) { return Eigen::Vector2d(0.7 - 1.0 * k * c.mpc.dt_s, 0.0); };
  for (int k = 0; k < c.mpc.horizon; ++k) {
    CbfRow row;
    row.step = k;
    row.point_m = pedestrian(k);
    row.next_point_m = pedestrian(k + 1);
    row.delta_m = c.cbf.delta_d_m;
    row.key = 7;
    problem.rows.push_back(row);
  }

  NmpcSolution relaxed;
  ASSERT_NO_FATAL_FAILURE(ExpectOnlyRecoverySolves(c, problem, &relaxed));
  const double beta = 1.0 - c.cbf.gamma;
  const Eigen::Vector2d x0 = problem.initial.position_m();
  int lowered = 0;
  for (const CbfRow& row : problem.rows) {
    const double held = BarrierValue(c.cbf, x0, row.next_point_m, row.delta_m) -
                        beta * BarrierValue(c.cbf, x0, row.point_m, row.delta_m);
    const double bound = CbfRowLowerBound(c.cbf, row, x0);
    EXPECT_DOUBLE_EQ(bound, std::min(0.0, held)) << "step " << row.step;
    if (bound < 0.0) ++lowered;
    const double g = BarrierValue(c.cbf, relaxed.states[row.step + 1].position_m(), row.next_point_m, row.delta_m) -
                     beta * BarrierValue(c.cbf, relaxed.states[row.step].position_m(), row.point_m, row.delta_m);
    EXPECT_GE(g, bound - 1e-6) << "step " << row.step;
  }
  EXPECT_GT(lowered, 0);
  EXPECT_LT(lowered, c.mpc.horizon);  // far from the robot, eq. (4) still holds unchanged
}

TEST(PlanningCbfNmpc, WarmStartIsSameOrBetterWithFewerIterations) {
  // Solve, move the robot along its plan by one step, then solve the shifted problem cold
  // (upstream's zeros) and warm (the shifted solution and multipliers).
  Configs c;
  NmpcSolver solver(c.mpc, c.cbf, c.solver, c.robot);
  NmpcProblem first = PointOnTheLine(c);
  first.rows.clear();
  AddStaticPoint({2.0, 0.1}, c.cbf.delta_s_m, 1, c.mpc.horizon, &first);
  AddStaticPoint({2.6, -0.4}, c.cbf.delta_s_m, 2, c.mpc.horizon, &first);
  const NmpcSolution s0 = solver.Solve(first, nullptr);
  ASSERT_TRUE(s0.success);

  NmpcProblem next = first;
  next.initial = s0.states[1];
  next.reference_m.clear();
  for (int k = 0; k < c.mpc.horizon; ++k) next.reference_m.push_back(s0.states[std::min(k + 1, c.mpc.horizon)].position_m());
  const NmpcSolution cold = solver.Solve(next, nullptr);
  const NmpcWarmStart warm_start = ShiftSolution(s0, 1, next, c.mpc.dt_s);
  const NmpcSolution warm = solver.Solve(next, &warm_start);
  ASSERT_TRUE(cold.success);
  ASSERT_TRUE(warm.success);
  EXPECT_TRUE(warm.warm_started);
  EXPECT_FALSE(cold.warm_started);
  EXPECT_LE(warm.objective, cold.objective * (1.0 + 1e-6));
  EXPECT_LT(warm.iterations, cold.iterations);
}

TEST(PlanningCbfNmpc, AShiftLongerThanTheHorizonRollsTheLastInputOutFromTheNewStart) {
  // After many failed ticks the last success is more than N steps old: the warm start must be
  // the new x_0 and the last input rolled out from it, read from nowhere else.
  Configs c;
  NmpcSolver solver(c.mpc, c.cbf, c.solver, c.robot);
  const NmpcProblem first = PointOnTheLine(c);
  const NmpcSolution s0 = solver.Solve(first, nullptr);
  ASSERT_TRUE(s0.success);
  NmpcProblem next = first;
  next.initial = {1.0, 0.5, 0.3};
  const int N = c.mpc.horizon;
  const NmpcWarmStart warm = ShiftSolution(s0, N + 5, next, c.mpc.dt_s);
  ASSERT_EQ(static_cast<int>(warm.states.size()), N + 1);
  UnicycleState expected = next.initial;
  const UnicycleInput& last = s0.inputs.back();
  for (int k = 0; k <= N; ++k) {
    EXPECT_EQ(warm.states[k].x_m, expected.x_m) << k;
    EXPECT_EQ(warm.states[k].y_m, expected.y_m) << k;
    EXPECT_EQ(warm.states[k].theta_rad, expected.theta_rad) << k;
    if (k < N) {
      EXPECT_EQ(warm.inputs[k].v_mps, last.v_mps);
    }
    expected = {expected.x_m + c.mpc.dt_s * last.v_mps * std::cos(expected.theta_rad),
                expected.y_m + c.mpc.dt_s * last.v_mps * std::sin(expected.theta_rad),
                expected.theta_rad + c.mpc.dt_s * last.omega_radps};
  }
}

TEST(PlanningCbfNmpc, WarmStartIgnoredWhenSwitchedOff) {
  Configs c;
  c.solver.use_warm_start = false;  // upstream
  NmpcSolver solver(c.mpc, c.cbf, c.solver, c.robot);
  const NmpcProblem p = PointOnTheLine(c);
  NmpcWarmStart still;
  still.states.assign(c.mpc.horizon + 1, p.initial);
  still.inputs.assign(c.mpc.horizon, UnicycleInput{});
  const NmpcSolution a = solver.Solve(p, &still);
  const NmpcSolution b = solver.Solve(p, nullptr);
  EXPECT_FALSE(a.warm_started);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.objective, b.objective);
}

TEST(PlanningCbfNmpc, HeadingErrorIsWrapped) {
  // Facing 3.1 rad with a goal heading of -3.1 rad (0.083 rad away across pi) and the goal
  // straight ahead: the plan barely turns instead of spinning 6.2 rad back.
  Configs c;
  c.mpc.q_theta = 5.0;
  c.mpc.qn_theta = 10.0;
  NmpcSolver solver(c.mpc, c.cbf, c.solver, c.robot);
  NmpcProblem p;
  p.initial = {0.0, 0.0, 3.1};
  p.goal = {-5.0, 0.2, -3.1};
  const NmpcSolution s = solver.Solve(p, nullptr);
  ASSERT_TRUE(s.success);
  for (const UnicycleState& x : s.states) EXPECT_NEAR(x.theta_rad, 3.1, 0.3);
}

TEST(PlanningCbfNmpc, SolvePrintsNothing) {
  Configs c;
  ::testing::internal::CaptureStdout();
  NmpcSolver solver(c.mpc, c.cbf, c.solver, c.robot);
  const NmpcSolution s = solver.Solve(PointOnTheLine(c), nullptr);
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "");
  EXPECT_TRUE(s.success);
}

}  // namespace
}  // namespace pccbf::pipeline
