#pragma once

/// @file
/// The CBF-NMPC of paper §III-C/D (eqs. 4, 7, 8a-8f, 10, 12) solved by Ipopt with exact sparse
/// derivatives. Ipopt stays behind the pimpl; this header only speaks plain data.
///
/// Problem, with N = mpc.horizon, dt = mpc.dt_s, x = (x, y, theta), u = (v, omega):
///   min  sum_{k<N} |x_k - g|^2_Q + |u_k|^2_R + |p_k - p^_k|^2_W  +  |x_N - g|^2_QN      (8a)
///   s.t. x_{k+1} = x_k + dt (v_k cos theta_k, v_k sin theta_k, omega_k)                (7, 8b)
///        robot.min_linear_mps <= v_k <= robot.max_linear_mps, |omega_k| <= max_angular   (8c)
///        x_0 = the odometry state                                                        (8d)
///        |p_N - g_p|^2 <= terminal_radius_m^2, when mpc.use_terminal_set                 (8e)
///        h(p_{k+1}; o') - (1 - gamma) h(p_k; o) >= 0 for every CbfRow (k, o, o')           (8f)
/// with h(p; o) = |p - o|^2 - delta^2 (cbf.barrier squared) or sqrt(|p - o|^2 + eps) - delta
/// (linear; eps = kLinearBarrierEpsilonM2 keeps the gradient finite at p = o).
///
/// Headings: the heading error to the goal is wrapped to (-pi, pi] once, against x_0: the
/// goal heading used is theta_0 + wrap(goal - theta_0), so the cost stays smooth while the
/// predicted heading is continuous. The W term is dropped when no reference p^ is given.
///
/// Usage:
///   NmpcSolver solver(mpc, cbf, solver_config, robot);
///   NmpcSolution cold = solver.Solve(problem, nullptr);
///   NmpcWarmStart warm = ShiftSolution(cold, 1, next_problem, mpc.dt_s);
///   NmpcSolution next = solver.Solve(next_problem, &warm);

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pipeline/cbf_config.hpp"
#include "pipeline/mpc_config.hpp"
#include "pipeline/planning/planning_types.hpp"
#include "pipeline/robot_config.hpp"
#include "pipeline/solver_config.hpp"

namespace pccbf::pipeline {

/// The eps of the linear barrier sqrt(d^2 + eps) - delta, m^2 (a 0.1 mm floor on the distance).
inline constexpr double kLinearBarrierEpsilonM2 = 1e-8;

/// One NMPC instance.
struct NmpcProblem {
  UnicycleState initial;   ///< x_0 from odometry, heading in any range.
  UnicycleState goal;      ///< x_tar.
  /// p^_0..p^_{N-1} of the W term (the previous prediction aligned to this tick), or empty.
  std::vector<Eigen::Vector2d> reference_m;
  std::vector<CbfRow> rows;  ///< The CBF rows (8f), in any order; each step in [0, N - 1].
};

/// A starting point: primal values and, optionally, multipliers.
struct NmpcWarmStart {
  std::vector<UnicycleState> states;  ///< x_0..x_N.
  std::vector<UnicycleInput> inputs;  ///< u_0..u_{N-1}.
  /// Multipliers in the solver's order (see NmpcSolution); empty to start them afresh.
  std::vector<double> lambda;
  std::vector<double> z_lower;
  std::vector<double> z_upper;
};

/// The outcome of one solve.
struct NmpcSolution {
  SolveStatus status = SolveStatus::kNotRun;
  bool success = false;               ///< kSucceeded, or kAcceptable with accept_acceptable.
  std::vector<UnicycleState> states;  ///< x_0..x_N at Ipopt's last iterate.
  std::vector<UnicycleInput> inputs;  ///< u_0..u_{N-1}.
  double objective = 0.0;
  int iterations = 0;
  bool warm_started = false;
  double wall_s = 0.0;                ///< Measured wall time of the solve, for reports only.
  /// Of that, Ipopt's own wall time in the linear solver (MUMPS: scaling, symbolic and numeric
  /// factorisation, back solves), s, for reports only.
  double linear_solver_wall_s = 0.0;
  /// Constraint multipliers: 3N dynamics rows (k-major, then x, y, theta), then one per CbfRow
  /// in the problem's order, then the terminal row if any.
  std::vector<double> lambda;
  std::vector<double> z_lower;        ///< Bound multipliers, variables x_0..x_N then u_0..u_{N-1}.
  std::vector<double> z_upper;
  std::vector<CbfRow> rows;           ///< The problem's rows, to map multipliers next tick.
};

/// h(p; o) of the configured barrier form, with delta in m, and |p - o| measured in `metric`
/// (CbfRow::metric; the identity for a point).
double BarrierValue(const CbfConfig& cbf, const Eigen::Vector2d& p, const Eigen::Vector2d& o,
                    double delta_m, const Eigen::Matrix2d& metric = Eigen::Matrix2d::Identity());

/// The lower bound of a row's g = h(x_{k+1}; o') - (1 - gamma) h(x_k; o): 0 (eq. 4), or, with
/// cbf.use_inside_recovery, min(0, g of the robot held at x_0 = `p0`), so that standing still
/// is always feasible. For a static point that is gamma h0 when x_0 is already inside its
/// barrier (h0 = h(x_0) < 0): eq. (4) for the shifted barrier h - h0, so the robot may turn
/// away but never gets closer than it is. For a dynamic point it is negative only where the
/// point closes in on a robot at rest faster than eq. (4) allows (near delta_d): the plan
/// must then do at least as well as stopping, instead of the problem having no solution.
double CbfRowLowerBound(const CbfConfig& cbf, const CbfRow& row, const Eigen::Vector2d& p0);

/// The distance D* from a fixed point o beyond which the row h(x_{k+1}; o) >= (1 - gamma) h(x_k; o)
/// holds for every move |x_{k+1} - x_k| <= step_m, so it cannot bind: with beta = 1 - gamma,
/// squared: D* = (s + sqrt(beta s^2 + (1 - beta)^2 delta^2)) / (1 - beta), the larger root of
/// (D - s)^2 - delta^2 = beta (D^2 - delta^2); linear: D* = delta + s / (1 - beta). Rows of a
/// static point at step k with |o - x_0| - k s >= D* (s the longest step, v_max dt) leave the
/// feasible set unchanged, so the planner leaves them out.
double MinBindingDistance(const CbfConfig& cbf, double delta_m, double step_m);

/// The cost (8a) of a plan, as the solver defines it.
double PlanCost(const MpcConfig& mpc, const NmpcProblem& problem,
                const std::vector<UnicycleState>& states, const std::vector<UnicycleInput>& inputs);

/// A warm start for `next` from `previous` moved `shift_steps` (>= 0) ahead: x_k and u_k take
/// the values of step k + shift_steps (the last ones repeated, the tail states rolled out with
/// the last input over dt_s), x_0 is next.initial, headings are moved by a multiple of 2 pi to match it.
/// Multipliers are shifted too: the dynamics rows by step, a CBF row of key K at step k takes
/// the multiplier of the previous row of key K at step k + shift_steps (0 if none).
/// `previous` must hold N + 1 states.
NmpcWarmStart ShiftSolution(const NmpcSolution& previous, int shift_steps, const NmpcProblem& next,
                            double dt_s);

/// The NMPC solver. Holds one Ipopt application, reused across solves. Move-only.
class NmpcSolver {
 public:
  /// The configs must have passed their Validate().
  NmpcSolver(const MpcConfig& mpc, const CbfConfig& cbf, const SolverConfig& solver,
             const RobotConfig& robot);
  ~NmpcSolver();
  NmpcSolver(NmpcSolver&&) noexcept;
  NmpcSolver& operator=(NmpcSolver&&) noexcept;

  /// Solves `problem`. With `warm` (and solver.use_warm_start) Ipopt starts from it, with its
  /// multipliers when they are given and solver.warm_start_multipliers is on; otherwise from
  /// upstream's cold start (all variables zero, x_0 fixed). Prints nothing.
  NmpcSolution Solve(const NmpcProblem& problem, const NmpcWarmStart* warm);

  /// Runs Ipopt's derivative_test second-order at `at` (perturbed by `perturbation_radius`, 0 =
  /// exactly there) and returns the checker's report (Ipopt's log, written to `log_path`).
  /// For tests.
  std::string CheckDerivatives(const NmpcProblem& problem, const NmpcWarmStart& at,
                               double perturbation_radius, const std::string& log_path);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pccbf::pipeline
