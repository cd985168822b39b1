#pragma once

/// @file
/// Stages 3-5 of the pipeline (DESIGN.md §3; paper §III-B to §III-E) wired together: the FTD
/// map, risk points (static detection, the historical set, dynamic risk points), the CBF-NMPC
/// and the failure fallback of §III-D. One Step() per planner tick.
///
/// Each tick, at time t with the robot at x_0:
///   1. the FTD map takes the perception output (static voxel centres, dynamic obstacles);
///   2. the last successful prediction is aligned to t: shifted by m = round((t - t_s) / dt)
///      steps, t_s the time of that solve (before any success: the robot held at x_0);
///   3. static risk points are detected on it and enter the historical set, which is pruned
///      around x_0; upstream's nearest-to-step-1 point constrains this tick only, while the
///      removal rule keeps it; dynamic risk points are detected per step;
///   4. the goal is mpc's, or a detour's sub-goal while the robot works out of a stall
///      (detour.hpp; not in the paper);
///   5. the NMPC is solved with one CBF row per static point and step (except the steps where
///      it cannot bind, MinBindingDistance), one per dynamic point, warm-started from the last
///      success shifted by m (solver.use_warm_start);
///   6. success: the command is u_0. Failure (§III-D): input m of the last success (the plan
///      shifted by m is returned), or zero before any success.
/// Within mpc.goal_tolerance_m of the goal (x and y) the command is zero; the solve still runs.
///
/// Deterministic: the same sequence of inputs gives bit-identical results. The wall clock is
/// read only for PlanResult::solve_wall_s.
///
/// Usage:
///   PlanningStage planner(configs);
///   PlanResult plan = planner.Step({now_ns, odometry, perception_output});

#include <memory>

#include "pipeline/cbf_config.hpp"
#include "pipeline/detour_config.hpp"
#include "pipeline/ftd_config.hpp"
#include "pipeline/inputs.hpp"
#include "pipeline/mpc_config.hpp"
#include "pipeline/occupancy_map_config.hpp"
#include "pipeline/perception/perception_types.hpp"
#include "pipeline/planning/detour.hpp"
#include "pipeline/planning/ftd_map.hpp"
#include "pipeline/planning/planner.hpp"
#include "pipeline/planning/planning_types.hpp"
#include "pipeline/planning/risk_points.hpp"
#include "pipeline/risk_points_config.hpp"
#include "pipeline/robot_config.hpp"
#include "pipeline/solver_config.hpp"

namespace pccbf::pipeline {

/// The config sections the planning stages read.
struct PlanningConfigs {
  FtdConfig ftd;
  RiskPointsConfig risk;
  CbfConfig cbf;
  MpcConfig mpc;
  SolverConfig solver;
  RobotConfig robot;
  OccupancyMapConfig map;  ///< Only resolution_m: upstream's occupied-state test.
  DetourConfig detour;
};

/// One tick's inputs. References are borrowed for the call only.
struct PlanningInputs {
  TimeNs now_ns = 0;               ///< The tick's time (bag time), >= the previous tick's.
  const OdometrySample& odometry;  ///< Robot pose X_WB at (or nearest before) now_ns.
  /// PerceptionStage::Step()'s latest output (stamp <= now_ns): static_occupied_W,
  /// dynamic_obstacles (with points_W, position_m, velocity_mps, track_id), dynamic_points_W.
  const PerceptionOutput& perception;
};

/// x_0 of the NMPC from an odometry pose: position and yaw (wrapped) of X_WB in the ground plane.
UnicycleState StateFromPose(const Eigen::Isometry3d& X_WB);

/// The paper's planner, `planner.method: pccbf` (planner.hpp).
class PlanningStage final : public Planner {
 public:
  /// @throws pccbf::Error (kConfig) unless ftd.num_steps >= mpc.horizon and
  /// ftd.step_s == mpc.dt_s. The configs must have passed their Validate().
  explicit PlanningStage(const PlanningConfigs& configs);
  ~PlanningStage();
  PlanningStage(PlanningStage&&) noexcept;
  PlanningStage& operator=(PlanningStage&&) noexcept;

  /// Plans one tick (see the file comment). Ipopt prints nothing.
  PlanResult Step(const PlanningInputs& inputs);

  /// The FTD map of the last Step(), for drawing and reports.
  const FtdMap& ftd_map() const;
  /// The historical static risk points after the last Step().
  const RiskHistory& history() const;

 private:
  PlanResult DoStep(const PlanningInputs& inputs) final { return Step(inputs); }
  const FtdMap& DoFtdMap() const final { return ftd_map(); }

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pccbf::pipeline
