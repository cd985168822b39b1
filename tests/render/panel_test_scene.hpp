#pragma once

// Scenes for the panel tests and benchmarks/render_benchmark.cpp: a robot off the origin with
// an atypical heading and a camera on it looking forward, a realistic field scene, and a
// helper to find a colour near a pixel.

#include <cmath>
#include <cstdint>
#include <random>

#include <Eigen/Geometry>

#include "pipeline/inputs.hpp"
#include "render/panel_scene.hpp"

namespace pccbf::render::testing {

// The robot at (2.3, -1.1) heading 0.35 rad, its camera 0.1 m ahead of the base at 0.5 m
// height looking along the base's x (optical z = x_B, x = -y_B, y = -z_B), seeing a 384x216
// colour frame of flat grey.
inline PanelScene RobotWithCamera() {
  PanelScene scene;
  scene.bag_time_ns = 1'700'000'123'456'789'000;
  scene.tick = 42;
  scene.X_WB = Eigen::Translation3d(2.3, -1.1, 0.0) * Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitZ());
  Eigen::Matrix3d R_BC;
  R_BC << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  scene.camera.X_BC = Eigen::Translation3d(0.1, 0.0, 0.5) * Eigen::Isometry3d(R_BC);
  CameraIntrinsics& k = scene.camera.intrinsics;
  k.width_px = 384;
  k.height_px = 216;
  k.fx_px = 190.0;
  k.fy_px = 185.0;
  k.cx_px = 190.3;
  k.cy_px = 109.6;
  scene.color.width_px = 384;
  scene.color.height_px = 216;
  scene.color.bgr.assign(384 * 216 * 3, 90);
  return scene;
}

// The point `forward_m` ahead of the robot and `left_m` to its left, on the floor, in W.
inline Eigen::Vector2d AheadOfRobot(const PanelScene& scene, double forward_m, double left_m) {
  return (scene.X_WB * Eigen::Vector3d(forward_m, left_m, 0.0)).head<2>();
}

// The pinhole pixel (u, v) of floor point p_W in the scene's camera.
inline Eigen::Vector2d CameraPixelOf(const PanelScene& scene, const Eigen::Vector2d& p_W) {
  const Eigen::Vector3d p_C =
      (scene.X_WB * scene.camera.X_BC).inverse() * Eigen::Vector3d(p_W.x(), p_W.y(), 0.0);
  const CameraIntrinsics& k = scene.camera.intrinsics;
  return {k.fx_px * p_C.x() / p_C.z() + k.cx_px, k.fy_px * p_C.y() / p_C.z() + k.cy_px};
}

// True if some pixel within `radius_px` (Chebyshev) of the continuous position (c, r) has
// exactly the colour rgb.
inline bool HasColorNear(const ColorFrame& image, const Eigen::Vector2d& at, int radius_px,
                         std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  const int col = static_cast<int>(std::floor(at.x()));
  const int row = static_cast<int>(std::floor(at.y()));
  for (int j = row - radius_px; j <= row + radius_px; ++j) {
    for (int i = col - radius_px; i <= col + radius_px; ++i) {
      if (i < 0 || j < 0 || i >= image.width_px || j >= image.height_px) continue;
      const std::uint8_t* p = &image.bgr[(static_cast<std::size_t>(j) * image.width_px + i) * 3];
      if (p[0] == b && p[1] == g && p[2] == r) return true;
    }
  }
  return false;
}

// A field-like tick: a corridor 6 m wide and 30 m long with walls 2.5 m high, a
// table, two boxes and clutter (about `num_voxels` voxels of 0.1 m in all), two pedestrians of
// `points_per_person` points each with FTD clouds over `num_steps` steps of 0.1 s, a curving
// 30-step plan with the previous one, static and dynamic risk points, and a colour frame of
// 640x360 with two person boxes. Deterministic: the clutter comes from a seeded RNG.
inline PanelScene RealisticScene(int num_voxels = 20000, int points_per_person = 150,
                                 int num_steps = 30) {
  PanelScene scene = RobotWithCamera();
  scene.X_WB = Eigen::Translation3d(1.0, -0.4, 0.0) * Eigen::AngleAxisd(0.15, Eigen::Vector3d::UnitZ());
  scene.goal_W = Eigen::Vector2d(11.0, 0.5);
  const double v = 0.1;
  auto& map = scene.static_voxels_W;
  for (int i = 0; i < 300; ++i) {
    for (int h = 0; h < 25; ++h) {
      map.emplace_back(-2.0 + v * i, -3.0, v * (h + 0.5));
      map.emplace_back(-2.0 + v * i, 3.0, v * (h + 0.5));
    }
  }
  for (int j = 0; j <= 60; ++j) {
    for (int h = 0; h < 25; ++h) map.emplace_back(28.0, -3.0 + v * j, v * (h + 0.5));
  }
  // A table: four legs and a top at 0.75 m; two boxes of 0.6 m.
  for (int leg = 0; leg < 4; ++leg) {
    for (int h = 0; h < 7; ++h) map.emplace_back(5.0 + 1.2 * (leg & 1), 1.2 + 0.6 * (leg >> 1), v * (h + 0.5));
  }
  for (int i = 0; i < 13; ++i) {
    for (int j = 0; j < 7; ++j) map.emplace_back(5.0 + v * i, 1.2 + v * j, 0.75);
  }
  for (double bx : {3.5, 8.0}) {
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j < 6; ++j) {
        for (int h = 0; h < 6; ++h) map.emplace_back(bx + v * i, -2.0 + v * j, v * (h + 0.5));
      }
    }
  }
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> along(-2.0, 28.0);
  std::uniform_real_distribution<double> across(-2.9, 2.9);
  std::uniform_int_distribution<int> height(0, 4);
  while (static_cast<int>(map.size()) < num_voxels) {
    map.emplace_back(std::round(along(rng) / v) * v, std::round(across(rng) / v) * v,
                     v * (height(rng) + 0.5));
  }

  std::normal_distribution<double> spread(0.0, 0.12);
  std::uniform_real_distribution<double> body(0.1, 1.7);
  const Eigen::Vector2d people[2] = {{4.5, -0.8}, {7.0, 1.8}};
  const Eigen::Vector2d velocities[2] = {{-0.6, 0.5}, {0.0, -1.0}};
  scene.predicted_clouds_W.resize(num_steps);
  for (int person = 0; person < 2; ++person) {
    TrackedObstacle track;
    track.track_id = 3 + 5 * person;
    track.is_human = true;
    track.box.center_m = Eigen::Vector3d(people[person].x(), people[person].y(), 0.85);
    track.box.size_m = Eigen::Vector3d(0.5, 0.5, 1.7);
    track.velocity_mps = velocities[person];
    scene.tracks.push_back(track);
    for (int i = 0; i < points_per_person; ++i) {
      const Eigen::Vector3d p(people[person].x() + spread(rng), people[person].y() + spread(rng), body(rng));
      scene.dynamic_points_W.push_back(p);
      for (int k = 0; k < num_steps; ++k) {
        const Eigen::Vector2d q = p.head<2>() + 0.1 * k * velocities[person];
        scene.predicted_clouds_W[k].emplace_back(q.x(), q.y(), 0.0);
      }
    }
  }

  for (int k = 0; k <= 30; ++k) {
    const double s = 0.12 * k;
    const Eigen::Vector2d p = AheadOfRobot(scene, s, -0.04 * s * s);
    scene.trajectory.push_back({p.x(), p.y(), 0.15 - 0.08 * s});
    const Eigen::Vector2d q = AheadOfRobot(scene, s - 0.03, 0.05 * s);
    scene.previous_trajectory.push_back({q.x(), q.y(), 0.15});
  }
  for (int i = 0; i < 6; ++i) {
    pipeline::RiskPoint point;
    point.kind = pipeline::RiskKind::kStatic;
    point.position_m = Eigen::Vector2d(3.5 + 0.1 * i, -1.5);
    scene.risk_points.push_back(point);
  }
  for (int k = 2; k < num_steps; k += 3) {
    pipeline::RiskPoint point;
    point.kind = pipeline::RiskKind::kDynamic;
    point.step = k;
    point.position_m = people[0] + 0.1 * k * velocities[0] + Eigen::Vector2d(-0.2, -0.2);
    scene.risk_points.push_back(point);
  }
  scene.status = pipeline::SolveStatus::kSucceeded;
  scene.iterations = 14;
  scene.solve_wall_s = 0.0123;
  scene.command = {0.28, -0.05};
  scene.field_command = pipeline::UnicycleInput{0.30, -0.02};
  scene.nearest_static_m = 1.12;
  scene.nearest_dynamic_m = 2.05;

  scene.camera.intrinsics.width_px = 640;
  scene.camera.intrinsics.height_px = 360;
  scene.camera.intrinsics.fx_px = 320.0;
  scene.camera.intrinsics.fy_px = 320.0;
  scene.camera.intrinsics.cx_px = 319.5;
  scene.camera.intrinsics.cy_px = 179.5;
  scene.color.width_px = 640;
  scene.color.height_px = 360;
  scene.color.bgr.resize(640 * 360 * 3);
  for (int row = 0; row < 360; ++row) {
    for (int col = 0; col < 640; ++col) {
      std::uint8_t* p = &scene.color.bgr[(static_cast<std::size_t>(row) * 640 + col) * 3];
      const bool floor = row > 180;
      p[0] = static_cast<std::uint8_t>(floor ? 110 + row / 6 : 200 - row / 4);
      p[1] = static_cast<std::uint8_t>(floor ? 120 + row / 8 : 190 - row / 5);
      p[2] = static_cast<std::uint8_t>(floor ? 130 : 170 + (col % 64) / 4);
    }
  }
  Detection2D person;
  person.x_min_px = 400.0;
  person.y_min_px = 90.0;
  person.width_px = 50.0;
  person.height_px = 150.0;
  person.score = 0.91;
  scene.detections.boxes.push_back(person);
  person.x_min_px = 150.0;
  person.y_min_px = 110.0;
  person.width_px = 30.0;
  person.height_px = 90.0;
  person.score = 0.64;
  scene.detections.boxes.push_back(person);
  return scene;
}

}  // namespace pccbf::render::testing
