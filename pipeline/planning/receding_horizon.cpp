#include "pipeline/planning/receding_horizon.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace pccbf::pipeline {
namespace {

// The plan of `states` read m steps later: state k is state k + m (the last one repeated).
std::vector<UnicycleState> ShiftedStates(const std::vector<UnicycleState>& states, int m) {
  const int N = static_cast<int>(states.size()) - 1;
  std::vector<UnicycleState> out(N + 1);
  for (int k = 0; k <= N; ++k) out[k] = states[std::min(k + m, N)];
  return out;
}

}  // namespace

int RecedingHorizon::ShiftAt(TimeNs now_ns, double dt_s) const {
  if (!last_success_) return 0;
  return std::max(0, static_cast<int>(std::lround((now_ns - last_success_ns_) * 1e-9 / dt_s)));
}

std::vector<UnicycleState> RecedingHorizon::Aligned(int m, const UnicycleState& x0, int N) const {
  if (!last_success_) return std::vector<UnicycleState>(N + 1, x0);
  return ShiftedStates(last_success_->states, m);
}

std::vector<Eigen::Vector2d> RecedingHorizon::Reference(const std::vector<UnicycleState>& aligned) const {
  std::vector<Eigen::Vector2d> reference;
  if (!last_success_) return reference;
  for (std::size_t k = 0; k + 1 < aligned.size(); ++k) reference.push_back(aligned[k].position_m());
  return reference;
}

NmpcWarmStart RecedingHorizon::WarmStart(const NmpcProblem& problem, int m, const MpcConfig& mpc) const {
  if (last_success_) return ShiftSolution(*last_success_, m, problem, mpc.dt_s);
  NmpcWarmStart start;
  start.states.assign(mpc.horizon + 1, problem.initial);  // First tick: the robot held still.
  start.inputs.assign(mpc.horizon, UnicycleInput{});
  return start;
}

void RecedingHorizon::Finish(NmpcSolution solution, const NmpcProblem& problem, TimeNs now_ns, int m,
                             const CbfConfig& cbf, const MpcConfig& mpc, PlanResult* result) {
  const int N = mpc.horizon;
  const UnicycleState& x0 = problem.initial;
  result->status = solution.status;
  result->iterations = solution.iterations;
  result->objective = solution.objective;
  result->warm_started = solution.warm_started;
  result->solve_wall_s = solution.wall_s;
  result->solve_linear_solver_wall_s = solution.linear_solver_wall_s;
  for (const CbfRow& row : problem.rows) {
    CbfValue v;
    v.risk_index = row.risk_index;
    v.step = row.step;
    if (!solution.states.empty()) {
      v.h = BarrierValue(cbf, solution.states[row.step].position_m(), row.point_m, row.delta_m, row.metric);
      v.h_next =
          BarrierValue(cbf, solution.states[row.step + 1].position_m(), row.next_point_m, row.delta_m, row.metric);
      v.margin = v.h_next - (1.0 - cbf.gamma) * v.h - CbfRowLowerBound(cbf, row, x0.position_m());
    }
    result->cbf_values.push_back(v);
  }

  if (solution.success) {
    result->states = solution.states;
    result->inputs = solution.inputs;
    result->command = solution.inputs.front();
    result->command_source = CommandSource::kSolution;
    last_success_ = std::move(solution);
    last_success_ns_ = now_ns;
  } else if (last_success_) {
    // §III-D: the input planned for now by the last success; braking keeps only its turns.
    result->inputs.resize(N);
    for (int k = 0; k < N; ++k) result->inputs[k] = last_success_->inputs[std::min(k + m, N - 1)];
    if (mpc.fallback == FallbackRule::kBrake) {
      result->states.assign(1, x0);
      for (int k = 0; k < N; ++k) {
        result->inputs[k].v_mps = 0.0;
        const double theta_rad = result->states.back().theta_rad + mpc.dt_s * result->inputs[k].omega_radps;
        result->states.push_back({x0.x_m, x0.y_m, theta_rad});
      }
    } else {
      result->states = ShiftedStates(last_success_->states, m);
    }
    result->command = result->inputs.front();
    result->command_source = CommandSource::kFallback;
    result->fallback_used = true;
  } else {
    result->states.assign(N + 1, x0);
    result->inputs.assign(N, UnicycleInput{});
    result->command_source = CommandSource::kNoSolution;
    result->fallback_used = true;
  }
  if (std::abs(x0.x_m - mpc.goal_x_m) < mpc.goal_tolerance_m &&
      std::abs(x0.y_m - mpc.goal_y_m) < mpc.goal_tolerance_m) {
    result->command = UnicycleInput{};
    result->command_source = CommandSource::kGoalReached;
  }
}

}  // namespace pccbf::pipeline
