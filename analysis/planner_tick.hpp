#pragma once

/// @file
/// One planner tick of a replay run, as the run's hooks, ticks.csv, reports and the closed loop
/// see it (DESIGN.md §2, §5). The planner timer fires every scheduler.planner_period_s (or at
/// the recorded /cmd_vel receive times with scheduler.timing recorded); at each tick the run
/// takes the latest perception output, the static map's occupied centres and the pose at the
/// tick (scheduler.pose_lookup), and runs the planner of planner.method
/// (pipeline/planning/planner.hpp). A tick that cannot
/// plan (no perception output yet, no pose) is still a tick: it commands zero and says why.
///
/// Everything here is deterministic except PlanResult::solve_wall_s (reports only).

#include <cstdint>
#include <limits>
#include <string>

#include "analysis/truth_clearance.hpp"
#include "pipeline/inputs.hpp"
#include "pipeline/perception/perception_stage.hpp"
#include "pipeline/planning/planner.hpp"
#include "pipeline/planning/planning_types.hpp"

namespace pccbf::analysis {

/// Figures of one tick's plan, for ticks.csv and the summary. A figure with nothing to measure
/// is +infinity (no CBF row, no static or dynamic point).
struct PlanFigures {
  int num_static_risk_points = 0;
  int num_dynamic_risk_points = 0;
  int num_cbf_rows = 0;
  /// The smallest g = h(x_{k+1}) - (1 - gamma) h(x_k) over the tick's CBF rows at the solution.
  double min_cbf_margin = std::numeric_limits<double>::infinity();
  /// Ground-plane distance from x_0 to the nearest point of the FTD map's P_static, m.
  double static_distance_m = std::numeric_limits<double>::infinity();
  /// Ground-plane distance from x_0 to the nearest point of P_dyn,0, m.
  double dynamic_distance_m = std::numeric_limits<double>::infinity();
};

/// Counts the plan's risk points and rows, and measures its margins and distances.
PlanFigures MeasurePlan(const pipeline::PlanResult& plan, const pipeline::Planner& stage,
                        const OdometrySample& pose);

/// One planner tick. References and pointers are valid during the hook call only.
struct PlannerTick {
  TimeNs time_ns = 0;       ///< The tick's bag time.
  std::uint64_t index = 0;  ///< Planner ticks before this one.
  /// False: the planner did not run (see skip_reason); the command is zero and `plan` is a
  /// default PlanResult (status not_run).
  bool planned = false;
  std::string skip_reason;               ///< "no perception output yet", "no pose at the tick", or "".
  const OdometrySample* pose = nullptr;  ///< The pose the plan started from; null when skipped.
  const pipeline::PlanResult& plan;
  const pipeline::Planner* stage = nullptr;  ///< The planner, for its FTD map; null when skipped.
  PlanFigures figures{};
  /// The command the tick gives (the plan's, or zero when skipped), stamped time_ns.
  VelocityCommand command{};
  /// The bag's /cmd_vel received last at or before the tick (with --timing recorded: the one at
  /// the tick), or null when the bag has none yet.
  const VelocityCommand* field_command = nullptr;
  /// What else the tick's picture shows (analysis/tick_scene.hpp); each null until known.
  /// The latest detection tick's output with this tick's static occupied centres (the planner's
  /// input when it planned).
  const pipeline::PerceptionOutput* perception = nullptr;
  const pipeline::PerceptionStage* perception_stage = nullptr;  ///< Its map and its person boxes.
  const ColorFrame* color = nullptr;  ///< The latest colour frame; null unless ReplayHooks::planner_draws_color.
  const CameraModel* camera = nullptr;                          ///< The settled camera model.
  /// Ground-truth clearance (truth_clearance.hpp) at the bag's pose at the tick, planned or
  /// not; null when the bag has no /sim/ ground truth or there is no pose at the tick.
  const TruthClearance* truth = nullptr;
};

}  // namespace pccbf::analysis
