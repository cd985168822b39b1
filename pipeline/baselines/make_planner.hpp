#pragma once

/// @file
/// The planner `planner.method` names (pipeline/planner_config.hpp), built from the configs
/// every method reads.
///
/// Usage:
///   std::unique_ptr<Planner> planner = MakePlanner(configs);

#include <memory>

#include "pipeline/dcbf_nmpc_config.hpp"
#include "pipeline/depth_cbf_qp_config.hpp"
#include "pipeline/planner_config.hpp"
#include "pipeline/planning/planner.hpp"
#include "pipeline/planning/planning_stage.hpp"

namespace pccbf::pipeline {

/// The config sections of every planner.
struct PlannerConfigs {
  PlannerConfig planner;
  PlanningConfigs planning;       ///< The NMPC's, the FTD map's and the robot's: every method reads these.
  DcbfNmpcConfig dcbf_nmpc;       ///< planner.method dcbf_nmpc only.
  DepthCbfQpConfig depth_cbf_qp;  ///< planner.method depth_cbf_qp only.
};

/// PlanningStage, DcbfNmpc or DepthCbfQp, by configs.planner.method.
/// @throws pccbf::Error (kConfig) as the chosen planner's constructor does.
std::unique_ptr<Planner> MakePlanner(const PlannerConfigs& configs);

}  // namespace pccbf::pipeline
