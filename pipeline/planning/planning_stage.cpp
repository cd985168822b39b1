#include "pipeline/planning/planning_stage.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "common/error.hpp"
#include "pipeline/planning/cbf_nmpc.hpp"
#include "pipeline/planning/heading.hpp"

namespace pccbf::pipeline {
namespace {

// The plan of `solution` read m steps later: state k is state k + m (the last one repeated).
std::vector<UnicycleState> ShiftedStates(const std::vector<UnicycleState>& states, int m) {
  const int N = static_cast<int>(states.size()) - 1;
  std::vector<UnicycleState> out(N + 1);
  for (int k = 0; k <= N; ++k) out[k] = states[std::min(k + m, N)];
  return out;
}

// One row per dynamic point, and one per static point and step unless it cannot bind
// (MinBindingDistance: the robot, at most k steps from x_0, is still too far away).
std::vector<CbfRow> MakeRows(const std::vector<RiskPoint>& points, const UnicycleState& x0,
                             const PlanningConfigs& c) {
  const int N = c.mpc.horizon;
  const CbfConfig& cbf = c.cbf;
  const double step_m =
      std::max(std::abs(c.robot.min_linear_mps), std::abs(c.robot.max_linear_mps)) * c.mpc.dt_s;
  // A millimetre of margin covers the linear barrier's eps.
  const double binding_m = MinBindingDistance(cbf, cbf.delta_s_m, step_m) + 1e-3;
  std::vector<CbfRow> rows;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const RiskPoint& p = points[i];
    CbfRow row;
    row.point_m = p.position_m;
    row.next_point_m = p.next_position_m;
    row.risk_index = static_cast<int>(i);
    row.key = p.key;
    if (p.kind == RiskKind::kDynamic) {
      row.step = p.step;
      row.delta_m = cbf.delta_d_m;
      rows.push_back(row);
      continue;
    }
    row.delta_m = cbf.delta_s_m;
    const double distance_m = (p.position_m - x0.position_m()).norm();
    for (int k = 0; k < N; ++k) {
      if (distance_m - k * step_m >= binding_m) continue;
      row.step = k;
      rows.push_back(row);
    }
  }
  return rows;
}

}  // namespace

UnicycleState StateFromPose(const Eigen::Isometry3d& X_WB) {
  const Eigen::Matrix3d R = X_WB.rotation();
  return {X_WB.translation().x(), X_WB.translation().y(), WrapAngle(std::atan2(R(1, 0), R(0, 0)))};
}

struct PlanningStage::Impl {
  explicit Impl(const PlanningConfigs& c)
      : configs(c),
        ftd(c.ftd, c.risk),
        history(c.risk),
        solver(c.mpc, c.cbf, c.solver, c.robot),
        detour(c.detour, c.cbf.delta_s_m) {}

  PlanningConfigs configs;
  FtdMap ftd;
  RiskHistory history;
  NmpcSolver solver;
  Detour detour;
  std::optional<NmpcSolution> last_success;
  TimeNs last_success_ns = 0;
};

PlanningStage::PlanningStage(const PlanningConfigs& configs) {
  PCCBF_THROW_UNLESS(configs.ftd.num_steps >= configs.mpc.horizon, kConfig,
                     "ftd.num_steps (" + std::to_string(configs.ftd.num_steps) +
                         ") must be >= mpc.horizon (" + std::to_string(configs.mpc.horizon) + ")");
  PCCBF_THROW_UNLESS(configs.ftd.step_s == configs.mpc.dt_s, kConfig,
                     "ftd.step_s (" + std::to_string(configs.ftd.step_s) +
                         ") must equal mpc.dt_s (" + std::to_string(configs.mpc.dt_s) +
                         "): step k of the FTD map is step k of the NMPC");
  impl_ = std::make_unique<Impl>(configs);
}

PlanningStage::~PlanningStage() = default;
PlanningStage::PlanningStage(PlanningStage&&) noexcept = default;
PlanningStage& PlanningStage::operator=(PlanningStage&&) noexcept = default;

const FtdMap& PlanningStage::ftd_map() const { return impl_->ftd; }
const RiskHistory& PlanningStage::history() const { return impl_->history; }

PlanResult PlanningStage::Step(const PlanningInputs& in) {
  Impl& s = *impl_;
  const PlanningConfigs& c = s.configs;
  const int N = c.mpc.horizon;
  const UnicycleState x0 = StateFromPose(in.odometry.X_WB);

  s.ftd.Update(in.now_ns, in.perception);

  // The last success aligned to now: m steps later.
  int m = 0;
  std::vector<UnicycleState> aligned(N + 1, x0);
  if (s.last_success) {
    m = std::max(0, static_cast<int>(std::lround((in.now_ns - s.last_success_ns) * 1e-9 / c.mpc.dt_s)));
    aligned = ShiftedStates(s.last_success->states, m);
  }
  std::vector<Eigen::Vector2d> previous(N + 1);
  for (int k = 0; k <= N; ++k) previous[k] = aligned[k].position_m();

  const std::vector<RiskPoint> detected =
      DetectStaticRiskPoints(previous, s.ftd.static_tree(), c.risk, c.cbf, c.map.resolution_m);
  s.history.Add(detected);
  s.history.Prune(x0);

  PlanResult result;
  result.stamp_ns = in.now_ns;
  result.risk_points = s.history.points();
  for (const RiskPoint& p : detected) {
    if (p.source == RiskSource::kNearestStep1 && IsHistoryPointValid(p.position_m, x0, c.risk)) {
      result.risk_points.push_back(p);
    }
  }
  const std::vector<RiskPoint> dynamic = DetectDynamicRiskPoints(previous, s.ftd, N, c.risk, c.cbf);
  result.risk_points.insert(result.risk_points.end(), dynamic.begin(), dynamic.end());

  NmpcProblem problem;
  problem.initial = x0;
  const UnicycleState goal{c.mpc.goal_x_m, c.mpc.goal_y_m, c.mpc.goal_yaw_rad};
  problem.goal = s.detour.GoalFor(in.now_ns, x0, goal, s.ftd.static_tree().points());
  result.goal = problem.goal;
  result.detour_active = s.detour.active();
  if (s.last_success) {
    problem.reference_m.assign(previous.begin(), previous.end() - 1);
  }
  problem.rows = MakeRows(result.risk_points, x0, c);

  NmpcWarmStart start;
  if (s.last_success) {
    start = ShiftSolution(*s.last_success, m, problem, c.mpc.dt_s);
  } else {
    start.states.assign(N + 1, x0);  // First tick: the robot held still.
    start.inputs.assign(N, UnicycleInput{});
  }
  NmpcSolution solution = s.solver.Solve(problem, &start);

  result.status = solution.status;
  result.iterations = solution.iterations;
  result.objective = solution.objective;
  result.warm_started = solution.warm_started;
  result.solve_wall_s = solution.wall_s;
  result.solve_linear_solver_wall_s = solution.linear_solver_wall_s;
  for (const CbfRow& row : problem.rows) {
    CbfValue v;
    v.risk_index = row.risk_index;
    v.step = row.step;
    if (!solution.states.empty()) {
      v.h = BarrierValue(c.cbf, solution.states[row.step].position_m(), row.point_m, row.delta_m);
      v.h_next = BarrierValue(c.cbf, solution.states[row.step + 1].position_m(), row.next_point_m,
                              row.delta_m);
      v.margin = v.h_next - (1.0 - c.cbf.gamma) * v.h - CbfRowLowerBound(c.cbf, row, problem.initial.position_m());
    }
    result.cbf_values.push_back(v);
  }

  if (solution.success) {
    result.states = solution.states;
    result.inputs = solution.inputs;
    result.command = solution.inputs.front();
    result.command_source = CommandSource::kSolution;
    s.last_success = std::move(solution);
    s.last_success_ns = in.now_ns;
  } else if (s.last_success) {
    // §III-D: the input planned for now by the last success.
    result.states = ShiftedStates(s.last_success->states, m);
    result.inputs.resize(N);
    for (int k = 0; k < N; ++k) result.inputs[k] = s.last_success->inputs[std::min(k + m, N - 1)];
    result.command = result.inputs.front();
    result.command_source = CommandSource::kFallback;
    result.fallback_used = true;
  } else {
    result.states.assign(N + 1, x0);
    result.inputs.assign(N, UnicycleInput{});
    result.command_source = CommandSource::kNoSolution;
    result.fallback_used = true;
  }
  // A stalled robot facing what stopped it turns in place to the detour first: from rest the
  // NMPC's gradient in omega is only the small heading weight (its plan of standing is a KKT
  // point), so it would turn at a few hundredths of a rad/s.
  const double heading_error = WrapAngle(problem.goal.theta_rad - x0.theta_rad);
  if (result.detour_active && std::abs(heading_error) > c.detour.turn_in_place_rad) {
    result.command = {0.0, std::copysign(c.robot.max_angular_radps, heading_error)};
    result.command_source = CommandSource::kDetourTurn;
  }
  if (std::abs(x0.x_m - c.mpc.goal_x_m) < c.mpc.goal_tolerance_m &&
      std::abs(x0.y_m - c.mpc.goal_y_m) < c.mpc.goal_tolerance_m) {
    result.command = UnicycleInput{};
    result.command_source = CommandSource::kGoalReached;
  }
  return result;
}

}  // namespace pccbf::pipeline
