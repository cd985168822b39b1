#include "pipeline/baselines/dcbf_nmpc.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "common/error.hpp"
#include "pipeline/perception/dbscan.hpp"
#include "pipeline/planning/cbf_nmpc.hpp"

namespace pccbf::pipeline {
namespace {

// Keys of static ellipses: the 0.25 m cell of the centre, so that the multipliers of an
// ellipse seen again warm-start; dynamic ellipses are keyed by track id, apart from those.
constexpr double kKeyCellM = 0.25;
constexpr std::int64_t kDynamicKeyBase = std::int64_t{1} << 40;

std::int64_t CellKey(const Eigen::Vector2d& p) {
  const std::int64_t ix = static_cast<std::int64_t>(std::floor(p.x() / kKeyCellM));
  const std::int64_t iy = static_cast<std::int64_t>(std::floor(p.y() / kKeyCellM));
  return (ix + (1 << 19)) * (std::int64_t{1} << 20) + (iy + (1 << 19));
}

// The states of `states` read m steps later, the last one repeated.
std::vector<UnicycleState> Shifted(const std::vector<UnicycleState>& states, int m) {
  const int N = static_cast<int>(states.size()) - 1;
  std::vector<UnicycleState> out(N + 1);
  for (int k = 0; k <= N; ++k) out[k] = states[std::min(k + m, N)];
  return out;
}

}  // namespace

std::vector<Ellipse> StaticEllipses(const std::vector<Eigen::Vector3d>& points_m,
                                    const Eigen::Vector2d& robot_m, const DcbfNmpcConfig& config,
                                    double pad_m) {
  std::vector<Eigen::Vector3d> near;
  for (const Eigen::Vector3d& p : points_m) {
    if ((p.head<2>() - robot_m).norm() <= config.max_range_m) near.push_back(p);
  }
  std::vector<Ellipse> ellipses;
  for (const std::vector<int>& cluster :
       DbscanClusters(near, config.cluster_radius_m, config.cluster_min_points)) {
    std::vector<Eigen::Vector2d> points;
    for (const int i : cluster) points.push_back(near[i].head<2>());
    ellipses.push_back(FitEllipse(points, pad_m));
  }
  std::stable_sort(ellipses.begin(), ellipses.end(), [&](const Ellipse& a, const Ellipse& b) {
    return (a.centre_m - robot_m).squaredNorm() < (b.centre_m - robot_m).squaredNorm();
  });
  if (static_cast<int>(ellipses.size()) > config.max_ellipses) ellipses.resize(config.max_ellipses);
  return ellipses;
}

struct DcbfNmpc::Impl {
  Impl(const PlanningConfigs& c, const DcbfNmpcConfig& d)
      : configs(c), dcbf(d), ftd(c.ftd, c.risk), solver(c.mpc, c.cbf, c.solver, c.robot) {}

  PlanningConfigs configs;
  DcbfNmpcConfig dcbf;
  FtdMap ftd;
  NmpcSolver solver;
  std::vector<Ellipse> static_ellipses;
  std::optional<NmpcSolution> last_success;
  TimeNs last_success_ns = 0;
};

DcbfNmpc::DcbfNmpc(const PlanningConfigs& planning, const DcbfNmpcConfig& config) {
  PCCBF_THROW_UNLESS(planning.ftd.num_steps >= planning.mpc.horizon && planning.ftd.step_s == planning.mpc.dt_s,
                     kConfig,
                     "planner.method dcbf_nmpc predicts the dynamic ellipses with the FTD map: ftd.num_steps (" +
                         std::to_string(planning.ftd.num_steps) + ") must be >= mpc.horizon (" +
                         std::to_string(planning.mpc.horizon) + ") and ftd.step_s must equal mpc.dt_s");
  impl_ = std::make_unique<Impl>(planning, config);
}

DcbfNmpc::~DcbfNmpc() = default;
DcbfNmpc::DcbfNmpc(DcbfNmpc&&) noexcept = default;
DcbfNmpc& DcbfNmpc::operator=(DcbfNmpc&&) noexcept = default;

const std::vector<Ellipse>& DcbfNmpc::static_ellipses() const { return impl_->static_ellipses; }
const FtdMap& DcbfNmpc::DoFtdMap() const { return impl_->ftd; }

PlanResult DcbfNmpc::DoStep(const PlanningInputs& in) {
  Impl& s = *impl_;
  const PlanningConfigs& c = s.configs;
  const int N = c.mpc.horizon;
  const UnicycleState x0 = StateFromPose(in.odometry.X_WB);
  s.ftd.Update(in.now_ns, in.perception);

  PlanResult result;
  result.stamp_ns = in.now_ns;
  NmpcProblem problem;
  problem.initial = x0;
  problem.goal = {c.mpc.goal_x_m, c.mpc.goal_y_m, c.mpc.goal_yaw_rad};

  // Obstacles as ellipses, one risk point at each centre, their rows.
  s.static_ellipses = StaticEllipses(s.ftd.static_tree().points(), x0.position_m(), s.dcbf, 0.5 * c.map.resolution_m);
  const auto add_rows = [&](const Ellipse& e, RiskKind kind, const std::vector<Eigen::Vector2d>* track,
                            std::int64_t key) {
    RiskPoint point;
    point.kind = kind;
    point.source = RiskSource::kEllipse;
    point.step = kind == RiskKind::kStatic ? -1 : 0;
    point.position_m = e.centre_m;
    point.next_position_m = track != nullptr ? (*track)[1] : e.centre_m;
    point.key = key;
    result.risk_points.push_back(point);
    CbfRow row;
    row.metric = EllipseMetric(e, kind == RiskKind::kStatic ? c.cbf.delta_s_m : c.cbf.delta_d_m);
    row.delta_m = 1.0;
    row.risk_index = static_cast<int>(result.risk_points.size()) - 1;
    row.key = key;
    for (int k = 0; k < N; ++k) {
      row.step = k;
      row.point_m = track != nullptr ? (*track)[k] : e.centre_m;
      row.next_point_m = track != nullptr ? (*track)[k + 1] : e.centre_m;
      problem.rows.push_back(row);
    }
  };
  for (const Ellipse& e : s.static_ellipses) add_rows(e, RiskKind::kStatic, nullptr, CellKey(e.centre_m));
  const double pad_m = 0.5 * c.map.resolution_m;
  for (const PredictedTrack& track : s.ftd.tracks()) {
    const DynamicObstacle& obstacle = in.perception.dynamic_obstacles[track.obstacle_index];
    const Ellipse e = EllipseAroundRectangle(track.centres_m.front(), obstacle.box.size_m.head<2>(), pad_m);
    add_rows(e, RiskKind::kDynamic, &track.centres_m, kDynamicKeyBase + track.track_id);
  }

  // The last success aligned to now (m steps later): the W term's reference and the warm start.
  int m = 0;
  NmpcWarmStart start;
  if (s.last_success) {
    m = std::max(0, static_cast<int>(std::lround((in.now_ns - s.last_success_ns) * 1e-9 / c.mpc.dt_s)));
    for (const UnicycleState& x : Shifted(s.last_success->states, m)) problem.reference_m.push_back(x.position_m());
    problem.reference_m.pop_back();
    start = ShiftSolution(*s.last_success, m, problem, c.mpc.dt_s);
  } else {
    start.states.assign(N + 1, x0);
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
      v.h = BarrierValue(c.cbf, solution.states[row.step].position_m(), row.point_m, 1.0, row.metric);
      v.h_next = BarrierValue(c.cbf, solution.states[row.step + 1].position_m(), row.next_point_m, 1.0, row.metric);
      v.margin = v.h_next - (1.0 - c.cbf.gamma) * v.h - CbfRowLowerBound(c.cbf, row, x0.position_m());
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
  } else {
    result.fallback_used = true;
    result.command_source = s.last_success ? CommandSource::kFallback : CommandSource::kNoSolution;
    result.states = s.last_success ? Shifted(s.last_success->states, m) : std::vector<UnicycleState>(N + 1, x0);
    result.inputs.assign(N, UnicycleInput{});
    for (int k = 0; s.last_success && k < N; ++k) result.inputs[k] = s.last_success->inputs[std::min(k + m, N - 1)];
    result.command = result.inputs.front();
  }
  if (std::abs(x0.x_m - c.mpc.goal_x_m) < c.mpc.goal_tolerance_m &&
      std::abs(x0.y_m - c.mpc.goal_y_m) < c.mpc.goal_tolerance_m) {
    result.command = UnicycleInput{};
    result.command_source = CommandSource::kGoalReached;
  }
  return result;
}

}  // namespace pccbf::pipeline
