#include "pipeline/baselines/dcbf_nmpc.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/error.hpp"
#include "pipeline/perception/dbscan.hpp"
#include "pipeline/planning/cbf_nmpc.hpp"
#include "pipeline/planning/receding_horizon.hpp"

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

}  // namespace

std::vector<Ellipse> StaticEllipses(const std::vector<Eigen::Vector3d>& points_m, const Eigen::Vector2d& robot_m,
                                    const DcbfNmpcConfig& config, double pad_m) {
  std::vector<Eigen::Vector3d> near;
  for (const Eigen::Vector3d& p : points_m) {
    if ((p.head<2>() - robot_m).norm() <= config.max_range_m) near.push_back(p);
  }
  std::vector<Ellipse> ellipses;
  for (const std::vector<int>& cluster : DbscanClusters(near, config.cluster_radius_m, config.cluster_min_points)) {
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
  RecedingHorizon horizon;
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
  const int m = s.horizon.ShiftAt(in.now_ns, c.mpc.dt_s);
  problem.reference_m = s.horizon.Reference(s.horizon.Aligned(m, x0, N));
  const NmpcWarmStart start = s.horizon.WarmStart(problem, m, c.mpc);
  s.horizon.Finish(s.solver.Solve(problem, &start), problem, in.now_ns, m, c.cbf, c.mpc, &result);
  return result;
}

}  // namespace pccbf::pipeline
