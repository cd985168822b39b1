#pragma once

/// @file
/// Copies the pipeline's outputs of one tick into a PanelScene (panel_scene.hpp), one helper
/// per source, so the replay run fills a panel without knowing what each view draws:
/// @code
///   render::PanelScene scene;
///   scene.bag_time_ns = now_ns;  scene.tick = tick;  scene.X_WB = odometry.X_WB;
///   render::FillPerception(perception_output, &scene);   // Step(): voxels, tracks, P_dyn,0
///   render::FillFtdClouds(planning.ftd_map(), &scene);
///   render::FillPlan(plan, previous_plan, &scene);
/// @endcode
/// Each helper overwrites only the fields it names and leaves the rest as they are. Nothing is
/// borrowed: the scene owns copies.

namespace pccbf::pipeline {
class FtdMap;
struct PerceptionOutput;
struct PlanResult;
}  // namespace pccbf::pipeline

namespace pccbf::render {

struct PanelScene;

/// Sets static_voxels_W (perception.static_occupied_W: the occupied static voxel centres),
/// dynamic_points_W (P_dyn,0) and tracks (id, box, Kalman velocity, is_human per obstacle).
void FillPerception(const pipeline::PerceptionOutput& perception, PanelScene* scene);

/// Sets predicted_clouds_W to P_dyn,k, k = 0..num_steps - 1.
void FillFtdClouds(const pipeline::FtdMap& ftd, PanelScene* scene);

/// Sets trajectory (plan.states), risk_points, status, iterations, solve_wall_s,
/// fallback_used and command from `plan`, and previous_trajectory from `previous` (cleared
/// when null, as on the first tick).
void FillPlan(const pipeline::PlanResult& plan, const pipeline::PlanResult* previous,
              PanelScene* scene);

}  // namespace pccbf::render
