#pragma once

/// @file
/// The DCBF-NMPC baseline of the paper's Table I (Zeng, Zhang, Sreenath, "Safety-critical model
/// predictive control with discrete-time control barrier function", ACC 2021), behind the
/// planner interface (pipeline/planning/planner.hpp), `planner.method: dcbf_nmpc`.
///
/// It is the paper's NMPC (cbf_nmpc.hpp: the same unicycle model, cost, bounds, Ipopt, warm
/// start and §III-D fallback) with another obstacle model: instead of risk points picked from
/// the point cloud, every obstacle is an ellipse, and each ellipse constrains every step with
/// the discrete-time CBF h(x_{k+1}) >= (1 - gamma) h(x_k) on its ellipse distance
/// h = |p - c_k|_M^2 - 1 (cbf.barrier squared; sqrt(.) - 1 linear), M the inflated ellipse's
/// metric (ellipse.hpp, CbfRow::metric). Each tick, at time t with the robot at x_0:
///   1. the FTD map takes the perception output (as for the paper's method: the static points
///      in the height band, and the dynamic obstacles' Kalman-predicted centre tracks);
///   2. static ellipses: the static points within dcbf_nmpc.max_range_m of x_0 are clustered by
///      DBSCAN (dcbf_nmpc.cluster_radius_m, cluster_min_points) and an ellipse fitted to each
///      cluster (FitEllipse, padded by half a voxel), inflated by cbf.delta_s_m; the nearest
///      dcbf_nmpc.max_ellipses (by centre) constrain steps 0..N-1;
///   3. dynamic ellipses: each tracked dynamic obstacle's box (x, y) gives an ellipse through
///      its corners (EllipseAroundRectangle), inflated by cbf.delta_d_m, whose centre moves
///      along the obstacle's predicted track c_0..c_N: the row of step k uses c_k and c_{k+1};
///   4. the NMPC is solved, warm-started from the last success shifted to t; success commands
///      u_0, failure the last success's input for t (or zero before any), and within
///      mpc.goal_tolerance_m of the goal the command is zero.
/// An ellipse is a convex over-approximation of its cluster: a table's legs are four small
/// ellipses, a box's visible faces one long one; free space between points of one cluster
/// (closer than cluster_radius_m) is lost.
///
/// Usage:
///   DcbfNmpc planner(planning_configs, dcbf_config);
///   PlanResult plan = planner.Step({now_ns, odometry, perception_output});

#include <memory>
#include <vector>

#include "pipeline/baselines/ellipse.hpp"
#include "pipeline/dcbf_nmpc_config.hpp"
#include "pipeline/planning/planner.hpp"
#include "pipeline/planning/planning_stage.hpp"

namespace pccbf::pipeline {

/// The DBSCAN clusters of `points_m` ((x, y, 0) in W) within `config.max_range_m` of
/// `robot_m`, as fitted ellipses (padded by `pad_m`), nearest centre first, at most
/// config.max_ellipses.
std::vector<Ellipse> StaticEllipses(const std::vector<Eigen::Vector3d>& points_m, const Eigen::Vector2d& robot_m,
                                    const DcbfNmpcConfig& config, double pad_m);

/// The planner. Move-only (it holds the Ipopt application and the FTD map).
class DcbfNmpc final : public Planner {
 public:
  /// The configs must have passed their Validate().
  /// @throws pccbf::Error (kConfig) as PlanningStage does for the FTD map and the NMPC steps.
  DcbfNmpc(const PlanningConfigs& planning, const DcbfNmpcConfig& config);
  ~DcbfNmpc() override;
  DcbfNmpc(DcbfNmpc&&) noexcept;
  DcbfNmpc& operator=(DcbfNmpc&&) noexcept;

  /// The static ellipses (uninflated) of the last Step(), nearest first.
  const std::vector<Ellipse>& static_ellipses() const;

 private:
  PlanResult DoStep(const PlanningInputs& inputs) final;
  const FtdMap& DoFtdMap() const final;

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pccbf::pipeline
