#include "pipeline/planning/cbf_nmpc.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

#include <IpIpoptApplication.hpp>
#include <IpIpoptData.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTimingStatistics.hpp>

#include "common/error.hpp"
#include "pipeline/planning/internal/ipopt_block_ldlt.hpp"
#include "pipeline/planning/internal/ipopt_cpu_clock.hpp"
#include "pipeline/planning/nmpc_tnlp.hpp"

namespace pccbf::pipeline {
namespace {

constexpr double kTwoPi = 6.283185307179586;

// An application with the options every solve shares. Initialised from an empty stream so
// that an ipopt.opt in the working folder cannot change a replay. A non-empty `log_path` gets
// Ipopt's log (it is opened by Initialize).
Ipopt::SmartPtr<Ipopt::IpoptApplication> MakeApplication(const SolverConfig& solver,
                                                         const std::string& log_path) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  Ipopt::OptionsList& o = *app->Options();
  o.SetStringValue("sb", "yes");
  o.SetIntegerValue("print_level", solver.print_level);
  o.SetIntegerValue("max_iter", solver.max_iter);
  o.SetNumericValue("tol", solver.tol);
  o.SetNumericValue("acceptable_tol", solver.acceptable_tol);
  o.SetNumericValue("acceptable_obj_change_tol", solver.acceptable_obj_change_tol);
  o.SetIntegerValue("acceptable_iter", solver.acceptable_iter);
  if (solver.linear_solver == LinearSolver::kBlockLdlt) {
    internal::RegisterBlockLdltAsMa27();
    o.SetStringValue("linear_solver", "ma27");
    o.SetStringValue("linear_system_scaling", "none");  // MC19 is HSL's
  } else {
    o.SetStringValue("linear_solver", "mumps");
    o.SetIntegerValue("mumps_scaling", solver.mumps_scaling);
    o.SetIntegerValue("mumps_mem_percent", solver.mumps_mem_percent);
  }
  o.SetStringValue("hessian_approximation", "exact");
  if (solver.time_budget_s > 0.0) o.SetNumericValue("max_cpu_time", solver.time_budget_s);
  if (!log_path.empty()) {
    o.SetStringValue("output_file", log_path);
    o.SetIntegerValue("file_print_level", 5);
  }
  std::istringstream no_options_file;
  const Ipopt::ApplicationReturnStatus status = app->Initialize(no_options_file);
  PCCBF_DEMAND(status == Ipopt::Solve_Succeeded);
  return app;
}

// The warm-start options of nmpc-anchor.md §1 (3-4 iterations per warm solve there), or
// Ipopt's defaults for a start without multipliers.
void SetStartOptions(Ipopt::OptionsList* o, bool with_multipliers) {
  o->SetStringValue("warm_start_init_point", with_multipliers ? "yes" : "no");
  o->SetStringValue("mu_strategy", with_multipliers ? "adaptive" : "monotone");
  o->SetNumericValue("mu_init", with_multipliers ? 1e-3 : 0.1);
  const double push = 1e-6;
  o->SetNumericValue("warm_start_bound_push", push);
  o->SetNumericValue("warm_start_bound_frac", push);
  o->SetNumericValue("warm_start_slack_bound_push", push);
  o->SetNumericValue("warm_start_slack_bound_frac", push);
  o->SetNumericValue("warm_start_mult_bound_push", push);
}

bool IsFinite(const NmpcSolution& s) {
  for (const UnicycleState& x : s.states) {
    if (!std::isfinite(x.x_m) || !std::isfinite(x.y_m) || !std::isfinite(x.theta_rad)) return false;
  }
  for (const UnicycleInput& u : s.inputs) {
    if (!std::isfinite(u.v_mps) || !std::isfinite(u.omega_radps)) return false;
  }
  return std::isfinite(s.objective);
}

}  // namespace

double BarrierValue(const CbfConfig& cbf, const Eigen::Vector2d& p, const Eigen::Vector2d& o,
                    double delta_m, const Eigen::Matrix2d& metric) {
  const Eigen::Vector2d d = p - o;
  const double d2 = d.dot(metric * d);
  if (cbf.barrier == BarrierForm::kSquared) return d2 - delta_m * delta_m;
  return std::sqrt(d2 + kLinearBarrierEpsilonM2) - delta_m;
}

double CbfRowLowerBound(const CbfConfig& cbf, const CbfRow& row, const Eigen::Vector2d& p0) {
  if (!cbf.use_inside_recovery) return 0.0;
  const double held = BarrierValue(cbf, p0, row.next_point_m, row.delta_m, row.metric) -
                      (1.0 - cbf.gamma) * BarrierValue(cbf, p0, row.point_m, row.delta_m, row.metric);
  return std::min(0.0, held);
}

double MinBindingDistance(const CbfConfig& cbf, double delta_m, double step_m) {
  const double beta = 1.0 - cbf.gamma;
  const double keep = 1.0 - beta;  // gamma > 0
  if (cbf.barrier == BarrierForm::kLinear) return delta_m + step_m / keep;
  return (step_m + std::sqrt(beta * step_m * step_m + keep * keep * delta_m * delta_m)) / keep;
}

double PlanCost(const MpcConfig& mpc, const NmpcProblem& problem,
                const std::vector<UnicycleState>& states, const std::vector<UnicycleInput>& inputs) {
  const CbfConfig cbf;
  const RobotConfig robot;
  internal::NmpcTnlp tnlp(mpc, cbf, robot, problem, nullptr, nullptr);
  std::vector<double> x(tnlp.NumVariables());
  for (int k = 0; k <= mpc.horizon; ++k) {
    x[3 * k] = states[k].x_m;
    x[3 * k + 1] = states[k].y_m;
    x[3 * k + 2] = states[k].theta_rad;
  }
  for (int k = 0; k < mpc.horizon; ++k) {
    x[3 * (mpc.horizon + 1) + 2 * k] = inputs[k].v_mps;
    x[3 * (mpc.horizon + 1) + 2 * k + 1] = inputs[k].omega_radps;
  }
  return tnlp.Cost(x.data());
}

NmpcWarmStart ShiftSolution(const NmpcSolution& previous, int shift_steps, const NmpcProblem& next,
                            double dt_s) {
  const int N = static_cast<int>(previous.inputs.size());
  PCCBF_DEMAND(static_cast<int>(previous.states.size()) == N + 1 && shift_steps >= 0 && N > 0);
  NmpcWarmStart warm;
  const int first = std::min(shift_steps, N);
  // Headings are continuous; move the shifted plan by whole turns to meet the new x_0.
  const double turns =
      std::round((next.initial.theta_rad - previous.states[first].theta_rad) / kTwoPi);
  const double offset = turns * kTwoPi;
  warm.states.resize(N + 1);
  warm.inputs.resize(N);
  for (int k = 0; k < N; ++k) warm.inputs[k] = previous.inputs[std::min(k + shift_steps, N - 1)];
  // The plan starts at the new x_0; past the end of the shifted plan (a shift longer than the
  // horizon begins there) the last input is rolled out.
  warm.states[0] = next.initial;
  for (int k = 1; k <= N; ++k) {
    const int src = k + shift_steps;
    if (src <= N) {
      warm.states[k] = previous.states[src];
      warm.states[k].theta_rad += offset;
      continue;
    }
    const UnicycleState& s = warm.states[k - 1];
    const UnicycleInput& u = warm.inputs[k - 1];
    warm.states[k] = {s.x_m + dt_s * u.v_mps * std::cos(s.theta_rad),
                      s.y_m + dt_s * u.v_mps * std::sin(s.theta_rad),
                      s.theta_rad + dt_s * u.omega_radps};
  }
  if (previous.lambda.empty()) return warm;

  const int num_rows = static_cast<int>(next.rows.size());
  const bool has_terminal_row = static_cast<int>(previous.lambda.size()) ==
                                 3 * N + static_cast<int>(previous.rows.size()) + 1;
  warm.lambda.assign(3 * N + num_rows, 0.0);
  for (int k = 0; k < N; ++k) {
    const int src = std::min(k + shift_steps, N - 1);
    for (int j = 0; j < 3; ++j) warm.lambda[3 * k + j] = previous.lambda[3 * src + j];
  }
  std::map<std::pair<std::int64_t, int>, double> row_lambda;
  for (std::size_t r = 0; r < previous.rows.size(); ++r) {
    row_lambda[{previous.rows[r].key, previous.rows[r].step}] = previous.lambda[3 * N + r];
  }
  for (int r = 0; r < num_rows; ++r) {
    const auto found = row_lambda.find({next.rows[r].key, next.rows[r].step + shift_steps});
    if (found != row_lambda.end()) warm.lambda[3 * N + r] = found->second;
  }
  if (has_terminal_row) warm.lambda.push_back(previous.lambda.back());
  const int n = 5 * N + 3;
  warm.z_lower.assign(n, 0.0);
  warm.z_upper.assign(n, 0.0);
  for (int k = 0; k <= N; ++k) {
    const int src = std::min(k + shift_steps, N);
    for (int j = 0; j < 3; ++j) {
      warm.z_lower[3 * k + j] = previous.z_lower[3 * src + j];
      warm.z_upper[3 * k + j] = previous.z_upper[3 * src + j];
    }
  }
  for (int k = 0; k < N; ++k) {
    const int src = std::min(k + shift_steps, N - 1);
    for (int j = 0; j < 2; ++j) {
      warm.z_lower[3 * (N + 1) + 2 * k + j] = previous.z_lower[3 * (N + 1) + 2 * src + j];
      warm.z_upper[3 * (N + 1) + 2 * k + j] = previous.z_upper[3 * (N + 1) + 2 * src + j];
    }
  }
  return warm;
}

struct NmpcSolver::Impl {
  ~Impl() {
    if (uses_cpu_clock) internal::UseIpoptCpuClock(false);
  }

  MpcConfig mpc;
  CbfConfig cbf;
  SolverConfig solver;
  RobotConfig robot;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  // max_cpu_time needs Ipopt's CPU clock (internal/ipopt_cpu_clock.hpp).
  bool uses_cpu_clock = false;
};

NmpcSolver::NmpcSolver(const MpcConfig& mpc, const CbfConfig& cbf, const SolverConfig& solver,
                       const RobotConfig& robot)
    : impl_(std::make_unique<Impl>()) {
  impl_->mpc = mpc;
  impl_->cbf = cbf;
  impl_->solver = solver;
  impl_->robot = robot;
  impl_->app = MakeApplication(solver, "");
  impl_->uses_cpu_clock = solver.time_budget_s > 0.0;
  if (impl_->uses_cpu_clock) internal::UseIpoptCpuClock(true);
}

NmpcSolver::~NmpcSolver() = default;
NmpcSolver::NmpcSolver(NmpcSolver&&) noexcept = default;
NmpcSolver& NmpcSolver::operator=(NmpcSolver&&) noexcept = default;

NmpcSolution NmpcSolver::Solve(const NmpcProblem& problem, const NmpcWarmStart* warm) {
  const Impl& s = *impl_;
  const NmpcWarmStart* start = s.solver.use_warm_start ? warm : nullptr;
  const bool with_multipliers =
      start != nullptr && s.solver.warm_start_multipliers && !start->lambda.empty();
  SetStartOptions(GetRawPtr(s.app->Options()), with_multipliers);

  NmpcSolution solution;
  solution.warm_started = start != nullptr;
  solution.rows = problem.rows;
  Ipopt::SmartPtr<Ipopt::TNLP> tnlp =
      new internal::NmpcTnlp(s.mpc, s.cbf, s.robot, problem, start, &solution);
  const auto begin = std::chrono::steady_clock::now();
  const Ipopt::ApplicationReturnStatus status = s.app->OptimizeTNLP(tnlp);
  solution.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  if (Ipopt::IsValid(s.app->IpoptDataObject())) {
    Ipopt::TimingStatistics& timing = s.app->IpoptDataObject()->TimingStats();
    solution.linear_solver_wall_s = timing.LinearSystemScaling().TotalWallclockTime() +
                                    timing.LinearSystemSymbolicFactorization().TotalWallclockTime() +
                                    timing.LinearSystemFactorization().TotalWallclockTime() +
                                    timing.LinearSystemBackSolve().TotalWallclockTime();
  }

  solution.status = internal::ToSolveStatus(status);
  const Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = s.app->Statistics();
  if (Ipopt::IsValid(stats)) solution.iterations = stats->IterationCount();
  const bool converged = solution.status == SolveStatus::kSucceeded ||
                         (solution.status == SolveStatus::kAcceptable && s.solver.accept_acceptable);
  if (converged && !IsFinite(solution)) solution.status = SolveStatus::kFailed;
  solution.success = converged && solution.status != SolveStatus::kFailed;
  return solution;
}

std::string NmpcSolver::CheckDerivatives(const NmpcProblem& problem, const NmpcWarmStart& at,
                                         double perturbation_radius, const std::string& log_path) {
  const Impl& s = *impl_;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = MakeApplication(s.solver, log_path);
  Ipopt::OptionsList& o = *app->Options();
  o.SetStringValue("derivative_test", "second-order");
  o.SetNumericValue("derivative_test_perturbation", 1e-6);
  o.SetNumericValue("derivative_test_tol", 1e-4);
  o.SetNumericValue("point_perturbation_radius", perturbation_radius);
  o.SetIntegerValue("max_iter", 0);
  NmpcSolution ignored;
  NmpcWarmStart primal = at;
  primal.lambda.clear();
  primal.z_lower.clear();
  primal.z_upper.clear();
  Ipopt::SmartPtr<Ipopt::TNLP> tnlp =
      new internal::NmpcTnlp(s.mpc, s.cbf, s.robot, problem, &primal, &ignored);
  app->OptimizeTNLP(tnlp);
  app = nullptr;  // Closes the log file.
  std::ifstream file(log_path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

}  // namespace pccbf::pipeline
