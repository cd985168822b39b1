#include "pipeline/planning/planning_stage.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/error.hpp"
#include "pipeline/planning/cbf_nmpc.hpp"
#include "pipeline/planning/heading.hpp"
#include "pipeline/planning/receding_horizon.hpp"

namespace pccbf::pipeline {
namespace {

// A detour turn in place ends within this of the sub-goal's heading, rad.
constexpr double kTurnMetRad = 1e-3;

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

std::vector<Eigen::Vector2d> PositionsOf(const std::vector<UnicycleState>& states) {
  std::vector<Eigen::Vector2d> positions(states.size());
  for (std::size_t k = 0; k < states.size(); ++k) positions[k] = states[k].position_m();
  return positions;
}

// The points a solved plan meets that none of `constrained` is: its forward and inverse static
// hits and its dynamic points, found as on the previous prediction (risk.plan_rechecks).
std::vector<RiskPoint> RisksThePlanMeets(const std::vector<UnicycleState>& plan, const FtdMap& ftd,
                                         const std::vector<std::int64_t>& held_tracks,
                                         const std::vector<RiskPoint>& constrained,
                                         const PlanningConfigs& c) {
  const std::vector<Eigen::Vector2d> path = PositionsOf(plan);
  const auto known = [&](const RiskPoint& p) {
    return std::any_of(constrained.begin(), constrained.end(), [&](const RiskPoint& q) {
      return q.kind == p.kind && q.key == p.key && (p.kind == RiskKind::kStatic || q.step == p.step);
    });
  };
  std::vector<RiskPoint> met;
  for (const RiskPoint& p : DetectStaticRiskPoints(path, ftd.static_tree(), c.risk, c.cbf, c.map.resolution_m)) {
    if (p.source != RiskSource::kNearestStep1 && !known(p)) met.push_back(p);
  }
  for (const RiskPoint& p : DetectDynamicRiskPoints(path, ftd, c.mpc.horizon, c.risk, c.cbf, held_tracks)) {
    if (!known(p)) met.push_back(p);
  }
  return met;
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
        dynamic_memory(c.risk),
        solver(c.mpc, c.cbf, c.solver, c.robot),
        detour(c.detour, c.cbf.delta_s_m) {}

  PlanningConfigs configs;
  FtdMap ftd;
  RiskHistory history;
  DynamicTrackMemory dynamic_memory;
  NmpcSolver solver;
  Detour detour;
  RecedingHorizon horizon;
  bool turning_in_place = false;  ///< A detour turn in place is under way.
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
  const int m = s.horizon.ShiftAt(in.now_ns, c.mpc.dt_s);
  const std::vector<UnicycleState> aligned = s.horizon.Aligned(m, x0, N);
  const std::vector<Eigen::Vector2d> previous = PositionsOf(aligned);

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
  s.dynamic_memory.Note(TracksBreakingEq11(previous, s.ftd, N, c.cbf), in.now_ns);
  const std::vector<std::int64_t> held = s.dynamic_memory.Held(in.now_ns);
  const std::vector<RiskPoint> dynamic = DetectDynamicRiskPoints(previous, s.ftd, N, c.risk, c.cbf, held);
  result.risk_points.insert(result.risk_points.end(), dynamic.begin(), dynamic.end());

  NmpcProblem problem;
  problem.initial = x0;
  const UnicycleState goal{c.mpc.goal_x_m, c.mpc.goal_y_m, c.mpc.goal_yaw_rad};
  problem.goal = s.detour.GoalFor(in.now_ns, x0, goal, s.ftd.static_tree().points());
  result.goal = problem.goal;
  result.detour_active = s.detour.active();
  problem.reference_m = s.horizon.Reference(aligned);
  problem.rows = MakeRows(result.risk_points, x0, c);
  const NmpcWarmStart start = s.horizon.WarmStart(problem, m, c.mpc);
  NmpcSolution solution = s.solver.Solve(problem, &start);
  int iterations = solution.iterations;
  double wall_s = solution.wall_s;
  double linear_solver_wall_s = solution.linear_solver_wall_s;
  for (; solution.success && result.plan_rechecks < c.risk.plan_rechecks; ++result.plan_rechecks) {
    std::vector<RiskPoint> met = RisksThePlanMeets(solution.states, s.ftd, held, result.risk_points, c);
    if (met.empty()) break;
    s.history.Add(met);
    s.dynamic_memory.Note(TracksBreakingEq11(PositionsOf(solution.states), s.ftd, N, c.cbf), in.now_ns);
    result.risk_points.insert(result.risk_points.end(), met.begin(), met.end());
    problem.rows = MakeRows(result.risk_points, x0, c);
    const NmpcWarmStart again = s.horizon.WarmStart(problem, m, c.mpc);
    solution = s.solver.Solve(problem, &again);
    iterations += solution.iterations;
    wall_s += solution.wall_s;
    linear_solver_wall_s += solution.linear_solver_wall_s;
  }
  solution.iterations = iterations;
  solution.wall_s = wall_s;
  solution.linear_solver_wall_s = linear_solver_wall_s;
  s.horizon.Finish(std::move(solution), problem, in.now_ns, m, c.cbf, c.mpc, &result);
  if (result.fallback_used) s.detour.RestartStallWatch();
  // A stalled robot facing what stopped it turns in place to the detour first: from rest the
  // NMPC's gradient in omega is only the small heading weight (its plan of standing is a KKT
  // point), so it would turn at a few hundredths of a rad/s. A turn once begun ends on the
  // heading (its last step the rate that meets it): left a little off it, the NMPC may still
  // face the barrier and stand.
  const double heading_error = WrapAngle(problem.goal.theta_rad - x0.theta_rad);
  const double stop_turning_rad = s.turning_in_place ? kTurnMetRad : c.detour.turn_in_place_rad;
  s.turning_in_place = result.detour_active && result.command_source != CommandSource::kGoalReached &&
                       std::abs(heading_error) > stop_turning_rad;
  if (s.turning_in_place) {
    const double max_rate = c.robot.max_angular_radps;
    result.command = {0.0, std::clamp(heading_error / c.mpc.dt_s, -max_rate, max_rate)};
    result.command_source = CommandSource::kDetourTurn;
  }
  return result;
}

}  // namespace pccbf::pipeline
