#include "analysis/tick_scene.hpp"

#include <cmath>
#include <limits>

#include "analysis/internal/unknown_numbers.hpp"
#include "render/panel_scene_fill.hpp"

namespace pccbf::analysis {

using internal::KnownOrNan;

TickSceneBuilder::TickSceneBuilder(const Parameters& parameters) : parameters_(parameters) {}

render::PanelScene TickSceneBuilder::Build(const PlannerTick& tick) {
  const Parameters& p = parameters_;
  render::PanelScene scene;
  scene.bag_time_ns = tick.time_ns;
  scene.tick = static_cast<std::int64_t>(tick.index);
  if (tick.pose != nullptr) last_X_WB_ = tick.pose->X_WB;
  scene.X_WB = last_X_WB_;
  scene.footprint_radius_m = p.robot.circumscribed_radius_m();
  scene.delta_s_m = p.cbf.delta_s_m;
  scene.delta_d_m = p.cbf.delta_d_m;
  scene.goal_W = Eigen::Vector2d(p.mpc.goal_x_m, p.mpc.goal_y_m);

  if (tick.perception != nullptr) render::FillPerception(*tick.perception, &scene);
  if (tick.perception_stage != nullptr) scene.detections = tick.perception_stage->last_people();
  if (tick.stage != nullptr) render::FillFtdClouds(tick.stage->ftd_map(), &scene);
  render::FillPlan(tick.plan, nullptr, &scene);
  scene.previous_trajectory = previous_states_;
  if (!p.render.show_solve_time) scene.solve_wall_s = std::numeric_limits<double>::quiet_NaN();
  scene.nearest_static_m = KnownOrNan(tick.figures.static_distance_m);
  scene.nearest_dynamic_m = KnownOrNan(tick.figures.dynamic_distance_m);
  if (tick.field_command != nullptr) {
    scene.field_command = pipeline::UnicycleInput{tick.field_command->linear_mps, tick.field_command->angular_radps};
  }
  if (tick.color != nullptr) scene.color = *tick.color;
  if (tick.camera != nullptr) scene.camera = *tick.camera;

  if (tick.planned) previous_states_ = tick.plan.states;
  return scene;
}

}  // namespace pccbf::analysis
