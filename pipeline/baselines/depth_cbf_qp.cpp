#include "pipeline/baselines/depth_cbf_qp.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "pipeline/planning/heading.hpp"

namespace pccbf::pipeline {

UnicycleInput NominalCommand(const UnicycleState& x, const Eigen::Vector2d& goal_m, const DepthCbfQpConfig& config,
                             const RobotConfig& robot) {
  const Eigen::Vector2d to_goal = goal_m - x.position_m();
  const double e = WrapAngle(std::atan2(to_goal.y(), to_goal.x()) - x.theta_rad);
  UnicycleInput u;
  u.omega_radps = std::clamp(config.k_omega_hz * e, -robot.max_angular_radps, robot.max_angular_radps);
  u.v_mps = std::min(robot.max_linear_mps, config.k_v_hz * to_goal.norm()) * std::max(0.0, std::cos(e));
  u.v_mps = std::clamp(u.v_mps, robot.min_linear_mps, robot.max_linear_mps);
  return u;
}

HalfPlane DepthBarrierRow(const UnicycleState& x, const Eigen::Vector2d& o, double delta_m,
                          const DepthCbfQpConfig& config) {
  const double c = std::cos(x.theta_rad);
  const double s = std::sin(x.theta_rad);
  const double l = config.lookahead_m;
  const Eigen::Vector2d d = x.position_m() + l * Eigen::Vector2d(c, s) - o;
  Eigen::Matrix2d J;
  J << c, -l * s, s, l * c;
  HalfPlane row;
  row.a = 2.0 * J.transpose() * d;
  row.b = -config.alpha_hz * (d.squaredNorm() - delta_m * delta_m);
  return row;
}

struct DepthCbfQp::Impl {
  Impl(const PlanningConfigs& c, const DepthCbfQpConfig& q) : configs(c), qp(q), ftd(c.ftd, c.risk) {}

  PlanningConfigs configs;
  DepthCbfQpConfig qp;
  FtdMap ftd;
};

DepthCbfQp::DepthCbfQp(const PlanningConfigs& planning, const DepthCbfQpConfig& config)
    : impl_(std::make_unique<Impl>(planning, config)) {}
DepthCbfQp::~DepthCbfQp() = default;
DepthCbfQp::DepthCbfQp(DepthCbfQp&&) noexcept = default;
DepthCbfQp& DepthCbfQp::operator=(DepthCbfQp&&) noexcept = default;

const FtdMap& DepthCbfQp::DoFtdMap() const { return impl_->ftd; }

PlanResult DepthCbfQp::DoStep(const PlanningInputs& in) {
  Impl& s = *impl_;
  const PlanningConfigs& c = s.configs;
  const auto begin = std::chrono::steady_clock::now();
  s.ftd.Update(in.now_ns, in.perception);
  const UnicycleState x0 = StateFromPose(in.odometry.X_WB);
  const Eigen::Vector2d goal(c.mpc.goal_x_m, c.mpc.goal_y_m);

  // The nearest frame points in the band, nearest first (ties by index: deterministic).
  std::vector<std::pair<double, Eigen::Vector2d>> near;
  for (const Eigen::Vector3d& p : in.perception.frame_points_W) {
    if (p.z() < c.risk.band_min_z_m || p.z() > c.risk.band_max_z_m) continue;
    const double d = (p.head<2>() - x0.position_m()).norm();
    if (d <= s.qp.max_range_m) near.emplace_back(d, p.head<2>());
  }
  const std::size_t count = std::min<std::size_t>(near.size(), s.qp.num_points);
  std::partial_sort(near.begin(), near.begin() + count, near.end(),
                    [](const auto& a, const auto& b) { return a.first < b.first; });
  near.resize(count);

  PlanResult result;
  result.stamp_ns = in.now_ns;
  std::vector<HalfPlane> rows;
  for (const auto& [distance_m, o] : near) {
    RiskPoint point;
    point.source = RiskSource::kDepthPoint;
    point.step = 0;
    point.position_m = o;
    point.next_position_m = o;
    point.key = static_cast<std::int64_t>(result.risk_points.size());
    result.risk_points.push_back(point);
    rows.push_back(DepthBarrierRow(x0, o, c.cbf.delta_s_m, s.qp));
  }
  const int num_barriers = static_cast<int>(rows.size());
  rows.push_back({{1.0, 0.0}, c.robot.min_linear_mps});
  rows.push_back({{-1.0, 0.0}, -c.robot.max_linear_mps});
  rows.push_back({{0.0, 1.0}, -c.robot.max_angular_radps});
  rows.push_back({{0.0, -1.0}, -c.robot.max_angular_radps});

  const UnicycleInput nominal = NominalCommand(x0, goal, s.qp, c.robot);
  const Qp2dSolution qp = SolveQp2d({nominal.v_mps, nominal.omega_radps}, {1.0, s.qp.weight_omega}, rows);
  result.status = qp.feasible ? SolveStatus::kSucceeded : SolveStatus::kInfeasible;
  result.warm_started = false;
  if (qp.feasible) {
    result.command = {qp.u.x(), qp.u.y()};
    result.command_source = CommandSource::kSolution;
  } else {
    result.command_source = CommandSource::kNoSolution;
    result.fallback_used = true;
  }
  const Eigen::Vector2d u(result.command.v_mps, result.command.omega_radps);
  const double l = s.qp.lookahead_m;
  const Eigen::Vector2d p_l = x0.position_m() + l * Eigen::Vector2d(std::cos(x0.theta_rad), std::sin(x0.theta_rad));
  for (int i = 0; i < num_barriers; ++i) {
    CbfValue v;
    v.risk_index = i;
    v.h = (p_l - near[i].second).squaredNorm() - c.cbf.delta_s_m * c.cbf.delta_s_m;
    v.h_next = v.h;
    v.margin = rows[i].a.dot(u) - rows[i].b;
    result.cbf_values.push_back(v);
  }
  result.objective = (u - Eigen::Vector2d(nominal.v_mps, nominal.omega_radps))
                         .cwiseAbs2()
                         .dot(Eigen::Vector2d(1.0, s.qp.weight_omega));

  // The command held over the horizon, for pictures.
  const int N = c.mpc.horizon;
  result.states.assign(1, x0);
  result.inputs.assign(N, result.command);
  for (int k = 0; k < N; ++k) {
    const UnicycleState& x = result.states.back();
    result.states.push_back({x.x_m + c.mpc.dt_s * u.x() * std::cos(x.theta_rad),
                             x.y_m + c.mpc.dt_s * u.x() * std::sin(x.theta_rad), x.theta_rad + c.mpc.dt_s * u.y()});
  }
  if (std::abs(x0.x_m - goal.x()) < c.mpc.goal_tolerance_m && std::abs(x0.y_m - goal.y()) < c.mpc.goal_tolerance_m) {
    result.command = UnicycleInput{};
    result.command_source = CommandSource::kGoalReached;
  }
  result.solve_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  return result;
}

}  // namespace pccbf::pipeline
