#pragma once

/// @file
/// The Depth-CBF-QP baseline of the paper's Table I: a point-cloud CBF safety filter on the
/// depth camera, behind the planner interface (pipeline/planning/planner.hpp),
/// `planner.method: depth_cbf_qp`. It has no map, no prediction and no horizon: each tick it
/// filters a go-to-goal command through one quadratic programme whose barriers are the
/// nearest points of the current depth frame.
///
/// Each tick, with the robot at (p, theta) and the goal g:
///   1. nominal command (depth_cbf_qp.k_v_hz, k_omega_hz): e = wrap(angle(g - p) - theta),
///      omega_nom = k_omega e, v_nom = min(v_max, k_v |g - p|) max(0, cos e), within the limits;
///   2. barriers: the perception output's frame points (PerceptionOutput::frame_points_W: the
///      current frame after the detectors' voxel filter) in the height band
///      [risk.band_min_z_m, risk.band_max_z_m], projected onto the floor, within max_range_m of
///      p; the num_points nearest. Dynamic obstacles are points like any other (no velocity);
///   3. the look-ahead point p_l = p + l (cos theta, sin theta) (l = lookahead_m) moves as
///      dp_l/dt = J(theta) u, J = [cos -l sin; sin l cos], u = (v, omega); each point o gives
///      h = |p_l - o|^2 - delta_s^2 (cbf.delta_s_m) and the row 2 (p_l - o)^T J u >= -alpha h;
///   4. QP: min (v - v_nom)^2 + weight_omega (omega - omega_nom)^2 over those rows and the
///      bounds of section `robot`, solved exactly (qp_2d.hpp). Feasible: the command is its u
///      (CommandSource kSolution). Infeasible (the robot already inside a barrier it cannot
///      leave within the bounds): zero (kNoSolution, fallback_used). Within mpc.goal_tolerance_m
///      of the goal the command is zero (kGoalReached).
/// The plan drawn is the command held over the horizon (mpc.horizon steps of mpc.dt_s); the
/// risk points are the barrier points (RiskSource kDepthPoint) and each row's CbfValue holds
/// h at p_l and margin a^T u - b (>= 0 when it holds). The FTD map is kept for pictures only.
///
/// Usage:
///   DepthCbfQp planner(planning_configs, qp_config);
///   PlanResult plan = planner.Step({now_ns, odometry, perception_output});

#include <memory>
#include <vector>

#include "pipeline/baselines/qp_2d.hpp"
#include "pipeline/depth_cbf_qp_config.hpp"
#include "pipeline/planning/planner.hpp"
#include "pipeline/planning/planning_stage.hpp"

namespace pccbf::pipeline {

/// The nominal go-to-goal command of step 1 (file comment) for the robot at `x` and the goal
/// `goal_m`, within the limits of `robot`.
UnicycleInput NominalCommand(const UnicycleState& x, const Eigen::Vector2d& goal_m, const DepthCbfQpConfig& config,
                             const RobotConfig& robot);

/// The CBF row of step 3 for point `o` ((x, y) in W) and the robot at `x`, with delta in m.
HalfPlane DepthBarrierRow(const UnicycleState& x, const Eigen::Vector2d& o, double delta_m,
                          const DepthCbfQpConfig& config);

/// The planner. Move-only.
class DepthCbfQp final : public Planner {
 public:
  /// The configs must have passed their Validate().
  DepthCbfQp(const PlanningConfigs& planning, const DepthCbfQpConfig& config);
  ~DepthCbfQp() override;
  DepthCbfQp(DepthCbfQp&&) noexcept;
  DepthCbfQp& operator=(DepthCbfQp&&) noexcept;

 private:
  PlanResult DoStep(const PlanningInputs& inputs) final;
  const FtdMap& DoFtdMap() const final;

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pccbf::pipeline
