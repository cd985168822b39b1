#pragma once

/// @file
/// The planner interface (DESIGN.md §1, §3 stage 5): what the replay run, what-if replays and
/// the closed loop call once per planner tick, whichever method plans. The paper's CBF-NMPC
/// (PlanningStage) and the baselines of pipeline/baselines/ (DCBF-NMPC, Depth-CBF-QP) implement
/// it; `planner.method` picks one (pipeline/planner_config.hpp, baselines/make_planner.hpp).
///
/// Every planner sees the same tick inputs (PlanningInputs: time, odometry, the perception
/// output) and gives one PlanResult, with the same command conventions (CommandSource) and the
/// same fields, so that ticks.csv, reports and pictures need not know which method ran. Each
/// planner also keeps an FTD map of what it was given (static points in the height band and the
/// predicted dynamic clouds), for pictures and the near-collision causes.
///
/// Usage:
///   std::unique_ptr<Planner> planner = MakePlanner(configs);
///   PlanResult plan = planner->Step({now_ns, odometry, perception_output});

#include "pipeline/planning/ftd_map.hpp"
#include "pipeline/planning/planning_types.hpp"

namespace pccbf::pipeline {

struct PlanningInputs;

/// A planner: configured at construction, one Step() per tick. Deterministic: the same sequence
/// of inputs gives bit-identical results (only PlanResult::solve_wall_s reads a clock).
class Planner {
 public:
  virtual ~Planner() = default;
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  /// Plans one tick; ticks come in non-decreasing time.
  PlanResult Step(const PlanningInputs& inputs) { return DoStep(inputs); }
  /// The FTD map of the last Step(), for drawing and reports.
  const FtdMap& ftd_map() const { return DoFtdMap(); }

 protected:
  Planner() = default;
  Planner(Planner&&) noexcept = default;
  Planner& operator=(Planner&&) noexcept = default;

 private:
  virtual PlanResult DoStep(const PlanningInputs& inputs) = 0;
  virtual const FtdMap& DoFtdMap() const = 0;
};

}  // namespace pccbf::pipeline
