#include "render/panel_scene_fill.hpp"

#include <gtest/gtest.h>

#include "pipeline/perception/perception_types.hpp"
#include "pipeline/planning/ftd_map.hpp"
#include "pipeline/planning/planning_types.hpp"
#include "render/panel_scene.hpp"

namespace pccbf::render {
namespace {

pipeline::PerceptionOutput OneWalker() {
  pipeline::PerceptionOutput out;
  out.static_occupied_W = {{2.05, -0.35, 0.15}, {2.05, -0.35, 0.75}};
  pipeline::DynamicObstacle walker;
  walker.track_id = 11;
  walker.is_human = true;
  walker.position_m = {1.0, 0.5};
  walker.velocity_mps = {0.4, -0.3};
  walker.box = pipeline::BoxFromCorners({0.8, 0.3, 0.0}, {1.2, 0.7, 1.7});
  walker.points_W = {{1.1, 0.5, 0.2}, {0.9, 0.55, 0.3}};
  out.dynamic_obstacles = {walker};
  out.dynamic_points_W = walker.points_W;
  return out;
}

TEST(FillPerception, CopiesVoxelsPointsAndTracks) {
  PanelScene scene;
  scene.tick = 9;
  FillPerception(OneWalker(), &scene);
  EXPECT_EQ(scene.static_voxels_W.size(), 2u);
  EXPECT_EQ(scene.dynamic_points_W.size(), 2u);
  ASSERT_EQ(scene.tracks.size(), 1u);
  EXPECT_EQ(scene.tracks[0].track_id, 11);
  EXPECT_TRUE(scene.tracks[0].is_human);
  EXPECT_EQ(scene.tracks[0].velocity_mps, Eigen::Vector2d(0.4, -0.3));
  EXPECT_EQ(scene.tracks[0].box.center_m, Eigen::Vector3d(1.0, 0.5, 0.85));
  EXPECT_EQ(scene.tick, 9);  // untouched
}

TEST(FillFtdClouds, CopiesOneCloudPerStep) {
  const pipeline::FtdConfig ftd_config;
  pipeline::FtdMap ftd(ftd_config, pipeline::RiskPointsConfig{});
  ftd.Update(0, OneWalker());
  PanelScene scene;
  FillFtdClouds(ftd, &scene);
  ASSERT_EQ(static_cast<int>(scene.predicted_clouds_W.size()), ftd.num_steps());
  // Both walker points lie in the default height band [0.05, 0.35] m.
  EXPECT_EQ(scene.predicted_clouds_W[0].size(), 2u);
  for (int k = 0; k < ftd.num_steps(); ++k) {
    EXPECT_EQ(scene.predicted_clouds_W[k], ftd.dynamic_cloud(k).points_m) << "k = " << k;
  }
}

TEST(FillPlan, CopiesThePlanAndThePreviousStates) {
  pipeline::PlanResult previous;
  previous.states = {{0.0, 0.0, 0.0}, {0.1, 0.0, 0.0}};
  pipeline::PlanResult plan;
  plan.states = {{0.1, 0.0, 0.0}, {0.2, 0.01, 0.1}, {0.3, 0.03, 0.2}};
  pipeline::RiskPoint point;
  point.kind = pipeline::RiskKind::kDynamic;
  point.position_m = {1.0, 2.0};
  plan.risk_points = {point};
  plan.status = pipeline::SolveStatus::kMaxIterations;
  plan.iterations = 80;
  plan.solve_wall_s = 0.031;
  plan.fallback_used = true;
  plan.command = {0.2, -0.1};
  PanelScene scene;
  FillPlan(plan, &previous, &scene);
  EXPECT_EQ(scene.trajectory.size(), 3u);
  EXPECT_EQ(scene.previous_trajectory.size(), 2u);
  ASSERT_EQ(scene.risk_points.size(), 1u);
  EXPECT_EQ(scene.risk_points[0].kind, pipeline::RiskKind::kDynamic);
  EXPECT_EQ(scene.status, pipeline::SolveStatus::kMaxIterations);
  EXPECT_EQ(scene.iterations, 80);
  EXPECT_DOUBLE_EQ(scene.solve_wall_s, 0.031);
  EXPECT_TRUE(scene.fallback_used);
  EXPECT_DOUBLE_EQ(scene.command.omega_radps, -0.1);
  FillPlan(plan, nullptr, &scene);
  EXPECT_TRUE(scene.previous_trajectory.empty());
}

}  // namespace
}  // namespace pccbf::render
