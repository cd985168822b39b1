#pragma once

/// @file
/// Plain data of the planning stages (paper §III-B to §III-E; DESIGN.md §3, stages 3-5): the
/// robot state of the unicycle model (7), risk points, CBF constraint rows, and one tick's plan.
/// No algorithm lives here.
///
/// Everything is in the world frame W of pipeline/inputs.hpp, in the ground plane (x, y); the
/// heading theta is measured from W's x axis, counter-clockwise, in radians. Step k of the
/// horizon is the time t + k * mpc.dt_s of the tick at time t.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pipeline/inputs.hpp"

namespace pccbf::pipeline {

/// State x = (x, y, theta) of the unicycle model (7): position in W (m) and heading (rad).
/// Predicted headings are continuous (not wrapped), so they may leave (-pi, pi].
struct UnicycleState {
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;

  Eigen::Vector2d position_m() const { return {x_m, y_m}; }
};

/// Input u = (v, omega) of the unicycle model (7).
struct UnicycleInput {
  double v_mps = 0.0;
  double omega_radps = 0.0;
};

/// Whether a risk point is static (eqs. 9-10) or dynamic (eqs. 11-12).
enum class RiskKind { kStatic, kDynamic };

/// Where a risk point came from.
enum class RiskSource {
  kForward,          ///< Static forward detection: first predicted collision (eq. 9 or upstream §5).
  kInverse,          ///< Static inverse detection: last predicted collision.
  kNearestStep1,     ///< Upstream §5 slot 1: the static point nearest to predicted step 1.
  kOccupiedState,    ///< Upstream §5: a predicted state inside an occupied voxel.
  kHistory,          ///< Kept in the historical set from an earlier tick.
  kDynamicCloud,     ///< Eq. (11): a point of P_dyn,k too near predicted step k.
  kDynamicTrack,     ///< risk.dynamic_rows whole_track: a conflicting track's point nearest step k.
  kKfCentre,         ///< Upstream §6.3: a KF-predicted obstacle centre.
  kEllipse,          ///< DCBF-NMPC baseline: the centre of an ellipse fitted to a cluster or a box.
  kDepthPoint,       ///< Depth-CBF-QP baseline: a point of the current depth frame.
};

/// Short lower-case name of a source ("forward", "kf_centre", ...), for reports.
const char* RiskSourceName(RiskSource source);

/// One risk point and the CBF rows it gives.
///
/// A static point o is fixed: it constrains every step k = 0..N-1 with
/// h(x_{k+1}; o) >= (1 - gamma) h(x_k; o). A dynamic point moves: it constrains only its own
/// step k, with position_m at step k and next_position_m at step k + 1.
struct RiskPoint {
  RiskKind kind = RiskKind::kStatic;
  RiskSource source = RiskSource::kForward;
  /// Horizon step of the detection (static: the collision step of eq. 9; dynamic: the step k of
  /// eq. 11 whose CBF row it is). -1 for historical points.
  int step = -1;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();       ///< In W at `step` (static: always).
  Eigen::Vector2d next_position_m = Eigen::Vector2d::Zero();  ///< In W at step + 1 (= position_m if static).
  /// Identifies the point across ticks (static: its de-duplication cell; dynamic: the track id),
  /// so that multipliers of its rows can be warm-started.
  std::int64_t key = 0;
};

/// One discrete-time CBF row of (8f): g = h(x_{k+1}; o_next) - (1 - gamma) h(x_k; o) >= 0.
struct CbfRow {
  int step = 0;                      ///< k in [0, N - 1].
  Eigen::Vector2d point_m = Eigen::Vector2d::Zero();       ///< o at step k.
  Eigen::Vector2d next_point_m = Eigen::Vector2d::Zero();  ///< o at step k + 1.
  double delta_m = 0.0;              ///< delta_s or delta_d, m.
  int risk_index = -1;               ///< Index into PlanResult::risk_points.
  std::int64_t key = 0;              ///< RiskPoint::key, for warm-starting its multiplier.
  /// The barrier's metric M, symmetric positive definite: h measures |p - o|_M^2 =
  /// (p - o)^T M (p - o) in place of |p - o|^2. The identity for a point (the paper's rows); for
  /// an ellipse (DCBF-NMPC baseline) R diag(1/a^2, 1/b^2) R^T with delta_m = 1, unitless.
  Eigen::Matrix2d metric = Eigen::Matrix2d::Identity();
};

/// How a solve ended.
enum class SolveStatus {
  kNotRun,        ///< No solve (yet).
  kSucceeded,     ///< Ipopt Solve_Succeeded.
  kAcceptable,    ///< Solved_To_Acceptable_Level (success when solver.accept_acceptable).
  kMaxIterations, ///< Maximum_Iterations_Exceeded.
  kTimeBudget,    ///< Maximum_CpuTime_Exceeded (only with solver.time_budget_s).
  kInfeasible,    ///< Infeasible_Problem_Detected or a restoration failure.
  kFailed,        ///< Any other Ipopt outcome, or a non-finite solution.
};

/// Short lower-case name of a status ("succeeded", "max_iterations", ...).
const char* SolveStatusName(SolveStatus status);

/// The CBF value of one row at the returned plan.
struct CbfValue {
  int risk_index = -1;     ///< Index into PlanResult::risk_points.
  int step = 0;            ///< k.
  double h = 0.0;          ///< h(x_k; o) (m^2 squared, m linear).
  double h_next = 0.0;     ///< h(x_{k+1}; o_next).
  double margin = 0.0;     ///< g - its lower bound (CbfRowLowerBound), >= 0 when the row holds.
};

/// Which command a tick gives.
enum class CommandSource {
  kSolution,       ///< The first input of this tick's solution.
  kFallback,       ///< §III-D: input round(dT / dt) of the last successful solution.
  kNoSolution,     ///< Failure before any success: zero command.
  kGoalReached,    ///< Within mpc.goal_tolerance_m of the goal: zero command.
  /// A detour's first move: turning in place to its sub-goal (detour.hpp), from standing.
  kDetourTurn,
};

/// One planner tick, as data.
struct PlanResult {
  TimeNs stamp_ns = 0;
  /// x_0..x_N of the plan given (this tick's solution, or the last success shifted on fallback).
  std::vector<UnicycleState> states;
  std::vector<UnicycleInput> inputs;  ///< u_0..u_{N-1}.
  UnicycleInput command;              ///< (v, omega) to apply now.
  CommandSource command_source = CommandSource::kNoSolution;
  std::vector<RiskPoint> risk_points; ///< Every risk point constrained this tick.
  /// One per CBF row, at this tick's solve (Ipopt's last iterate, also when it failed).
  std::vector<CbfValue> cbf_values;
  SolveStatus status = SolveStatus::kNotRun;
  int iterations = 0;                 ///< Ipopt iterations, over every solve of the tick.
  /// Solves repeated because the plan met a risk point its rows lacked (risk.plan_rechecks).
  int plan_rechecks = 0;
  double objective = 0.0;             ///< Cost (8a) at the solution.
  /// Ipopt started from a given point: the last success shifted, or on the first tick the robot
  /// held still (solver.use_warm_start); false for upstream's cold start from zeros.
  bool warm_started = false;
  /// Wall time of the tick's solves, s: measured for reports only; no result depends on it.
  double solve_wall_s = 0.0;
  /// Of that, the wall time in Ipopt's linear solver (solver.linear_solver), s; reports only.
  double solve_linear_solver_wall_s = 0.0;
  bool fallback_used = false;         ///< command_source is kFallback or kNoSolution.
  UnicycleState goal;                 ///< The goal the NMPC was given: mpc's, or a detour's.
  bool detour_active = false;         ///< goal is a detour's sub-goal (detour.hpp).
};

}  // namespace pccbf::pipeline
