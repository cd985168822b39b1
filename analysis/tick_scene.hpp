#pragma once

/// @file
/// The picture of a planner tick: a render::PanelScene filled from a
/// PlannerTick (planner_tick.hpp) and the run's parameters, for the replay's
/// frames and video (panel_recorder.hpp) and for `pccbf render --at`
/// (render_tick.hpp).
///
/// The scene holds the robot at the tick's pose (the last pose known when the
/// tick was skipped), the footprint (half the robot's diagonal) with
/// cbf.delta_s_m and cbf.delta_d_m, the goal mpc.goal_{x,y}_m, the map, the
/// tracks and P_dyn,0 of the latest detection tick, the FTD clouds, the plan
/// and the previous tick's plan, the latest colour frame with the person boxes
/// the detector used, and the field command. The solve's wall time is left
/// unknown unless render.show_solve_time asks for it, so that the same bag
/// gives the same pixels.
///
/// Usage:
/// @code
///   TickSceneBuilder scenes(parameters);
///   hooks.planner = [&](const PlannerTick& tick) {
///   renderer.Render(scenes.Build(tick), &panel); };
/// @endcode

#include <vector>

#include "analysis/parameters.hpp"
#include "analysis/planner_tick.hpp"
#include "render/panel_scene.hpp"

namespace pccbf::analysis {

/// Builds one scene per tick, in tick order; remembers the previous plan and
/// the last pose.
class TickSceneBuilder {
 public:
  /// Borrows `parameters`, which must outlive the builder.
  explicit TickSceneBuilder(const Parameters& parameters);

  render::PanelScene Build(const PlannerTick& tick);

 private:
  const Parameters& parameters_;
  std::vector<pipeline::UnicycleState> previous_states_;
  Eigen::Isometry3d last_X_WB_ = Eigen::Isometry3d::Identity();
};

}  // namespace pccbf::analysis
