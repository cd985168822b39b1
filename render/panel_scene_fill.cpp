#include "render/panel_scene_fill.hpp"

#include "pipeline/perception/perception_types.hpp"
#include "pipeline/planning/ftd_map.hpp"
#include "pipeline/planning/planning_types.hpp"
#include "render/panel_scene.hpp"

namespace pccbf::render {

void FillPerception(const pipeline::PerceptionOutput& perception, PanelScene* scene) {
  scene->static_voxels_W = perception.static_occupied_W;
  scene->dynamic_points_W = perception.dynamic_points_W;
  scene->tracks.clear();
  for (const pipeline::DynamicObstacle& obstacle : perception.dynamic_obstacles) {
    scene->tracks.push_back({obstacle.track_id, obstacle.box, obstacle.velocity_mps, obstacle.is_human});
  }
}

void FillFtdClouds(const pipeline::FtdMap& ftd, PanelScene* scene) {
  scene->predicted_clouds_W.resize(static_cast<std::size_t>(ftd.num_steps()));
  for (int k = 0; k < ftd.num_steps(); ++k) scene->predicted_clouds_W[k] = ftd.dynamic_cloud(k).points_m;
}

void FillPlan(const pipeline::PlanResult& plan, const pipeline::PlanResult* previous,
              PanelScene* scene) {
  scene->trajectory = plan.states;
  scene->previous_trajectory.clear();
  if (previous != nullptr) scene->previous_trajectory = previous->states;
  scene->risk_points = plan.risk_points;
  scene->status = plan.status;
  scene->iterations = plan.iterations;
  scene->solve_wall_s = plan.solve_wall_s;
  scene->fallback_used = plan.fallback_used;
  scene->command = plan.command;
}

}  // namespace pccbf::render
