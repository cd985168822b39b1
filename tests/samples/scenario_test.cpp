#include "samples/scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <variant>

#include "common/error.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::samples {
namespace {

// Every field of the format, on known lines.
constexpr const char* kFullScenario = R"(name: full_world
description: every field once
duration_s: 42.5
floor: {size_m: [30, 20], centre_m: [7, -1], color_rgb: [10, 20, 30]}
robot:
  profile: turtlebot4
  start_pose: [1.0, -2.0, 0.5]
  goal_m: [15, 0.25]
camera:
  intrinsics: {width_px: 384, height_px: 175, fx_px: 200.5, fy_px: 201.5, cx_px: 191.2, cy_px: 88.7}
  mount: {position_m: [0.1, 0.0, 0.25], pitch_rad: 0.2}
  depth_rate_hz: 30
  color_rate_hz: 10
obstacles:
  - {type: box, centre_m: [8.15, 2.06], size_m: [1.01, 1.0, 2.0], yaw_rad: 0.3, elevation_m: 0.1}
  - {type: cylinder, centre_m: [5, 0], radius_m: 0.5, height_m: 1.0}
  - {type: wall, from_m: [0, 3], to_m: [20, 3], height_m: 2.5, thickness_m: 0.2, color_rgb: [1, 2, 3]}
  - type: table
    centre_m: [2.5, 0.5]
    yaw_rad: -1.0177
    top_size_m: [1.5, 0.8]
    top_height_m: 1.015
    top_thickness_m: 0.03
    leg_radius_m: 0.02
    leg_inset_m: [0.07, 0.02]
  - {type: blackboard, centre_m: [4, 0], yaw_rad: 1.5708, board_width_m: 1.6, board_height_m: 1.1,
     board_thickness_m: 0.04, bottom_height_m: 0.55, leg_radius_m: 0.025}
pedestrians:
  - name: actor2
    waypoints_m: [[13, 12.5], [13, -2.5]]
    speed_mps: 1.0
    start_time_s: 2
    loop: yes
  - waypoints_m: [[0, 0], [1, 0], [1, 1]]
    speed_mps: 0.75
    start_when: {robot_within_m: 1.5, of_m: [0.5, -0.25]}
    size_m: [0.45, 0.3, 1.8]
)";

constexpr const char* kMinimal = R"(name: tiny
robot: {profile: jackal, goal_m: [5, 0]}
)";

// The exact message ParseScenario throws for `text`, or "" when it does not throw.
std::string ErrorOf(const std::string& text) {
  try {
    ParseScenario(text, "test.yaml");
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    return e.what();
  }
  return "";
}

TEST(ScenarioLoader, ReadsEveryFieldFromAFile) {
  testing::TempDir dir;
  const std::string path = (dir / "full.yaml").string();
  std::ofstream(path) << kFullScenario;
  const Scenario s = LoadScenarioFile(path);
  EXPECT_EQ(s.name, "full_world");
  EXPECT_EQ(s.description, "every field once");
  EXPECT_DOUBLE_EQ(s.duration_s, 42.5);
  EXPECT_EQ(s.floor.size_m, Eigen::Vector2d(30, 20));
  EXPECT_EQ(s.floor.centre_m, Eigen::Vector2d(7, -1));
  EXPECT_EQ(s.floor.color.g, 20);
  EXPECT_EQ(s.robot.profile, RobotProfile::kTurtlebot4);
  EXPECT_DOUBLE_EQ(s.robot.start.x_m, 1.0);
  EXPECT_DOUBLE_EQ(s.robot.start.y_m, -2.0);
  EXPECT_DOUBLE_EQ(s.robot.start.yaw_rad, 0.5);
  EXPECT_EQ(s.robot.goal_m, Eigen::Vector2d(15, 0.25));
  EXPECT_EQ(s.camera.preset, "custom");
  EXPECT_EQ(s.camera.intrinsics.width_px, 384);
  EXPECT_EQ(s.camera.intrinsics.height_px, 175);
  EXPECT_DOUBLE_EQ(s.camera.intrinsics.fy_px, 201.5);
  EXPECT_DOUBLE_EQ(s.camera.intrinsics.cy_px, 88.7);
  EXPECT_EQ(s.camera.mount_position_m, Eigen::Vector3d(0.1, 0.0, 0.25));
  EXPECT_DOUBLE_EQ(s.camera.mount_pitch_rad, 0.2);
  EXPECT_DOUBLE_EQ(s.camera.depth_rate_hz, 30.0);
  EXPECT_DOUBLE_EQ(s.camera.color_rate_hz, 10.0);

  ASSERT_EQ(s.obstacles.size(), 5u);
  const auto& box = std::get<BoxObstacle>(s.obstacles[0]);
  EXPECT_EQ(box.size_m, Eigen::Vector3d(1.01, 1.0, 2.0));
  EXPECT_DOUBLE_EQ(box.yaw_rad, 0.3);
  EXPECT_DOUBLE_EQ(box.elevation_m, 0.1);
  const auto& cylinder = std::get<CylinderObstacle>(s.obstacles[1]);
  EXPECT_DOUBLE_EQ(cylinder.radius_m, 0.5);
  EXPECT_DOUBLE_EQ(cylinder.elevation_m, 0.0);
  const auto& wall = std::get<WallObstacle>(s.obstacles[2]);
  EXPECT_EQ(wall.to_m, Eigen::Vector2d(20, 3));
  EXPECT_DOUBLE_EQ(wall.thickness_m, 0.2);
  EXPECT_EQ(wall.color.b, 3);
  const auto& table = std::get<TableObstacle>(s.obstacles[3]);
  EXPECT_DOUBLE_EQ(table.top_height_m, 1.015);
  EXPECT_EQ(table.leg_inset_m, Eigen::Vector2d(0.07, 0.02));
  const auto& board = std::get<BlackboardObstacle>(s.obstacles[4]);
  EXPECT_DOUBLE_EQ(board.board_height_m, 1.1);
  EXPECT_DOUBLE_EQ(board.bottom_height_m, 0.55);
  EXPECT_DOUBLE_EQ(board.leg_radius_m, 0.025);

  ASSERT_EQ(s.pedestrians.size(), 2u);
  EXPECT_EQ(s.pedestrians[0].name, "actor2");
  EXPECT_TRUE(s.pedestrians[0].loop);
  EXPECT_DOUBLE_EQ(s.pedestrians[0].start_time_s, 2.0);
  EXPECT_EQ(s.pedestrians[0].size_m, Eigen::Vector3d(0.5, 0.4, 1.7));  // The default body.
  EXPECT_EQ(s.pedestrians[1].name, "pedestrian1");
  EXPECT_FALSE(s.pedestrians[1].loop);
  EXPECT_EQ(s.pedestrians[1].waypoints_m.size(), 3u);
  EXPECT_EQ(s.pedestrians[1].size_m, Eigen::Vector3d(0.45, 0.3, 1.8));
  EXPECT_FALSE(s.pedestrians[0].start_when.has_value());
  ASSERT_TRUE(s.pedestrians[1].start_when.has_value());
  EXPECT_EQ(s.pedestrians[1].start_when->point_m, Eigen::Vector2d(0.5, -0.25));
  EXPECT_DOUBLE_EQ(s.pedestrians[1].start_when->robot_within_m, 1.5);
}

TEST(ScenarioLoader, MinimalScenarioGetsTheZed2iOnAJackalMount) {
  const Scenario s = ParseScenario(kMinimal, "tiny.yaml");
  EXPECT_EQ(s.camera.preset, "zed2i_640x360");
  EXPECT_EQ(s.camera.intrinsics.width_px, 640);
  EXPECT_EQ(s.camera.intrinsics.height_px, 360);
  EXPECT_DOUBLE_EQ(s.camera.intrinsics.fx_px, 264.0);
  EXPECT_DOUBLE_EQ(s.camera.intrinsics.cx_px, 320.0);
  EXPECT_DOUBLE_EQ(s.camera.intrinsics.cy_px, 180.0);
  EXPECT_DOUBLE_EQ(s.camera.depth_rate_hz, 15.0);
  EXPECT_TRUE(s.obstacles.empty());
  EXPECT_TRUE(s.pedestrians.empty());
  // The optical axis z_C looks along x_B, x_C points to -y_B, y_C to -z_B; the optical centre
  // sits at base + (0, 0.06, 0.30) as on the upstream Jackal.
  const Eigen::Isometry3d X_BC = s.camera.X_BC();
  EXPECT_TRUE(X_BC.linear().col(2).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(X_BC.linear().col(0).isApprox(-Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(X_BC.linear().col(1).isApprox(-Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(X_BC.translation().isApprox(Eigen::Vector3d(0.0, 0.06, 0.30)));
}

TEST(ScenarioLoader, PedestriansWithoutAColourWearDifferentClothes) {
  const Scenario s = ParseScenario(R"yaml(name: crowd
robot: {profile: jackal, goal_m: [5, 0]}
pedestrians:
  - {name: a, waypoints_m: [[3, 0], [5, 0]], speed_mps: 1.0}
  - {name: b, waypoints_m: [[3, 1], [5, 1]], speed_mps: 1.0}
  - {name: c, waypoints_m: [[3, 2], [5, 2]], speed_mps: 1.0, color_rgb: [1, 2, 3]}
)yaml",
                                   "crowd.yaml");
  ASSERT_EQ(s.pedestrians.size(), 3u);
  const auto same = [](const render::ColorRgb& x, const render::ColorRgb& y) {
    return x.r == y.r && x.g == y.g && x.b == y.b;
  };
  EXPECT_FALSE(same(s.pedestrians[0].color, s.pedestrians[1].color));
  EXPECT_FALSE(same(s.pedestrians[0].trousers_color, s.pedestrians[1].trousers_color));
  // color_rgb sets the shirt.
  EXPECT_TRUE(same(s.pedestrians[2].color, {1, 2, 3}));
}

TEST(ScenarioLoader, PitchTiltsTheOpticalAxisDown) {
  const Scenario s = ParseScenario(std::string(kMinimal) + "camera: {mount: {pitch_rad: 0.3}}\n",
                                   "tilt.yaml");
  const Eigen::Vector3d z_C_in_B = s.camera.X_BC().linear().col(2);
  EXPECT_NEAR(z_C_in_B.x(), std::cos(0.3), 1e-12);
  EXPECT_NEAR(z_C_in_B.z(), -std::sin(0.3), 1e-12);
}

TEST(ScenarioLoader, UpstreamPresetHas110DegreeHorizontalFieldOfView) {
  const Scenario s = ParseScenario(std::string(kMinimal) + "camera: {preset: upstream_sim_110deg}\n",
                                   "sim.yaml");
  const CameraIntrinsics& k = s.camera.intrinsics;
  EXPECT_NEAR(2.0 * std::atan(0.5 * k.width_px / k.fx_px), 110.0 * M_PI / 180.0, 1e-12);
  EXPECT_NEAR(k.fx_px, 224.07, 0.01);
  EXPECT_THROW(CameraPresetIntrinsics("kinect"), Error);
}

TEST(ScenarioLoader, BadSizeNamesFileLineAndField) {
  const std::string text = std::string(kMinimal) +
                           "obstacles:\n"
                           "  - {type: cylinder, centre_m: [1, 1], radius_m: 1, height_m: 1}\n"
                           "  - {type: box, centre_m: [1, 1], size_m: [1, 1, 1]}\n"
                           "  - {type: box, centre_m: [1, 1], size_m: [1, 1]}\n";
  EXPECT_EQ(ErrorOf(text), "test.yaml:6: field 'obstacles[2].size_m': expected 3 numbers > 0");
}

TEST(ScenarioLoader, EveryMistakeHasItsOwnMessage) {
  const std::string base = kMinimal;
  EXPECT_EQ(ErrorOf(base + "colour: red\n"),
            "test.yaml:3: field 'colour': unknown field (expected one of: name, description, "
            "duration_s, floor, robot, camera, obstacles, pedestrians)");
  EXPECT_EQ(ErrorOf("name: x\n"),
            "test.yaml:1: field 'robot': missing (expected a mapping with profile and goal_m)");
  EXPECT_EQ(ErrorOf("name: x\nrobot: {profile: roomba, goal_m: [1, 1]}\n"),
            "test.yaml:2: field 'robot.profile': expected jackal or turtlebot4, got roomba");
  EXPECT_EQ(ErrorOf(base + "duration_s: -3\n"),
            "test.yaml:3: field 'duration_s': expected a number > 0, got -3");
  EXPECT_EQ(ErrorOf(base + "duration_s: soon\n"),
            "test.yaml:3: field 'duration_s': expected a number > 0");
  EXPECT_EQ(ErrorOf(base + "obstacles:\n  - {type: cone}\n"),
            "test.yaml:4: field 'obstacles[0].type': expected box, cylinder, wall, table or "
            "blackboard, got cone");
  EXPECT_EQ(ErrorOf(base + "obstacles:\n  - {type: cylinder, centre_m: [0, 0], radius_m: 0.1}\n"),
            "test.yaml:4: field 'obstacles[0].height_m': missing (expected a number > 0)");
  EXPECT_EQ(ErrorOf(base + "obstacles:\n  - {type: box, centre_m: [0, 0], size_m: [1, 1, 1], "
                           "radius_m: 2}\n"),
            "test.yaml:4: field 'obstacles[0].radius_m': unknown field (expected one of: type, "
            "centre_m, size_m, yaw_rad, elevation_m, color_rgb, texture)");
  EXPECT_EQ(ErrorOf(base + "obstacles:\n  - {type: wall, from_m: [1, 1], to_m: [1, 1]}\n"),
            "test.yaml:4: field 'obstacles[0].to_m': expected an end point other than from_m");
  EXPECT_EQ(ErrorOf(base + "obstacles:\n  - {type: table, centre_m: [0, 0], top_size_m: [1, 1], "
                           "leg_inset_m: [0.5, 0.1]}\n"),
            "test.yaml:4: field 'obstacles[0].leg_inset_m': expected leg insets less than half "
            "the top size on each axis");
  EXPECT_EQ(ErrorOf(base + "obstacles:\n  - {type: box, centre_m: [0, 0], size_m: [1, 1, 1], "
                           "color_rgb: [0, 300, 0]}\n"),
            "test.yaml:4: field 'obstacles[0].color_rgb': expected 3 whole numbers in 0..255");
  EXPECT_EQ(ErrorOf(base + "pedestrians:\n  - {waypoints_m: [[0, 0]], speed_mps: 1}\n"),
            "test.yaml:4: field 'pedestrians[0].waypoints_m': expected a list of >= 2 points "
            "[x, y]");
  EXPECT_EQ(ErrorOf(base + "pedestrians:\n  - waypoints_m: [[0, 0], [1, 0]]\n"
                           "    speed_mps: 0\n"),
            "test.yaml:5: field 'pedestrians[0].speed_mps': expected a number > 0, got 0");
  EXPECT_EQ(ErrorOf(base + "pedestrians:\n  - waypoints_m:\n      - [0, 0]\n      - [0, 0]\n"
                           "    speed_mps: 1\n"),
            "test.yaml:6: field 'pedestrians[0].waypoints_m[1]': expected a point other than "
            "the one before it");
  EXPECT_EQ(ErrorOf(base + "pedestrians:\n  - {waypoints_m: [[0, 0], [1, 0]], speed_mps: 1, "
                           "loop: maybe}\n"),
            "test.yaml:4: field 'pedestrians[0].loop': expected true or false");
  EXPECT_EQ(ErrorOf(base + "pedestrians:\n  - {waypoints_m: [[0, 0], [1, 0]], speed_mps: 1, "
                           "start_when: {robot_within_m: 0, of_m: [1, 0]}}\n"),
            "test.yaml:4: field 'pedestrians[0].start_when.robot_within_m': expected a number > 0, "
            "got 0");
  EXPECT_EQ(ErrorOf(base + "pedestrians:\n  - {waypoints_m: [[0, 0], [1, 0]], speed_mps: 1, "
                           "start_when: {robot_within_m: 1, at_m: [1, 0]}}\n"),
            "test.yaml:4: field 'pedestrians[0].start_when.at_m': unknown field (expected one of: "
            "robot_within_m, of_m)");
  EXPECT_EQ(ErrorOf(base + "camera:\n  preset: zed2i_640x360\n  intrinsics: {width_px: 4, "
                           "height_px: 4, fx_px: 1, fy_px: 1, cx_px: 2, cy_px: 2}\n"),
            "test.yaml:4: field 'camera.preset': expected either preset or intrinsics, not both");
  EXPECT_EQ(ErrorOf(base + "camera:\n  intrinsics: {width_px: 4.5, height_px: 4, fx_px: 1, "
                           "fy_px: 1, cx_px: 2, cy_px: 2}\n"),
            "test.yaml:4: field 'camera.intrinsics.width_px': expected a whole number in "
            "1..16384");
  EXPECT_EQ(ErrorOf(base + "camera: {preset: kinect}\n"),
            "test.yaml:3: field 'camera.preset': expected zed2i_640x360 or upstream_sim_110deg, "
            "got kinect");
  EXPECT_EQ(ErrorOf("name: bad name\nrobot: {profile: jackal, goal_m: [1, 1]}\n"),
            "test.yaml:1: field 'name': expected a name made of letters, digits, '_' and '-', "
            "got 'bad name'");
}

TEST(ScenarioLoader, ReadsTexturesAndTheDepthModel) {
  const Scenario scenario = ParseScenario(
      std::string(kMinimal) +
          "camera: {depth_model: stereo}\n"
          "floor: {texture: {pattern: checker, scale_m: 0.5}}\n"
          "obstacles:\n"
          "  - {type: box, centre_m: [1, 1], size_m: [1, 1, 1]}\n"
          "  - {type: wall, from_m: [0, 3], to_m: [2, 3]}\n"
          "  - {type: cylinder, centre_m: [5, 0], radius_m: 0.5, height_m: 1.0,\n"
          "     texture: {pattern: fabric, scale_m: 0.25, seed: 77}}\n"
          "pedestrians:\n"
          "  - {waypoints_m: [[0, 0], [1, 0]], speed_mps: 1}\n",
      "test.yaml");
  using Pattern = render::SurfaceTexture::Pattern;
  EXPECT_EQ(scenario.camera.depth_model, DepthModel::kStereo);
  EXPECT_EQ(scenario.floor.texture.pattern, Pattern::kChecker);
  EXPECT_EQ(scenario.floor.texture.scale_m, 0.5);
  // Defaults: box wood, wall plain, each seeded with its index in the list.
  const auto& box = std::get<BoxObstacle>(scenario.obstacles[0]);
  EXPECT_EQ(box.texture.pattern, Pattern::kWood);
  EXPECT_EQ(box.texture.scale_m, 0.1);
  EXPECT_EQ(box.texture.seed, 0u);
  const auto& wall = std::get<WallObstacle>(scenario.obstacles[1]);
  EXPECT_EQ(wall.texture.pattern, Pattern::kPlain);
  EXPECT_EQ(wall.texture.seed, 1u);
  const auto& cylinder = std::get<CylinderObstacle>(scenario.obstacles[2]);
  EXPECT_EQ(cylinder.texture.pattern, Pattern::kFabric);
  EXPECT_EQ(cylinder.texture.scale_m, 0.25);
  EXPECT_EQ(cylinder.texture.seed, 77u);
  EXPECT_EQ(scenario.pedestrians[0].texture.pattern, Pattern::kFabric);
  // Without the key, the camera keeps the exact depth with noise.
  EXPECT_EQ(ParseScenario(kMinimal, "test.yaml").camera.depth_model, DepthModel::kExactNoise);
}

TEST(ScenarioLoader, BadTexturesAndDepthModelsNameFileLineAndField) {
  const std::string base = kMinimal;
  EXPECT_EQ(ErrorOf(base + "camera: {depth_model: lidar}\n"),
            "test.yaml:3: field 'camera.depth_model': expected exact_noise or stereo, got lidar");
  EXPECT_EQ(ErrorOf(base + "obstacles:\n  - {type: box, centre_m: [0, 0], size_m: [1, 1, 1], "
                           "texture: {pattern: marble}}\n"),
            "test.yaml:4: field 'obstacles[0].texture.pattern': expected plain, noise, wood, "
            "fabric or checker, got marble");
  EXPECT_EQ(ErrorOf(base + "obstacles:\n  - {type: box, centre_m: [0, 0], size_m: [1, 1, 1], "
                           "texture: {scale_m: 0}}\n"),
            "test.yaml:4: field 'obstacles[0].texture.scale_m': expected a number > 0, got 0");
  EXPECT_EQ(ErrorOf(base + "pedestrians:\n  - {waypoints_m: [[0, 0], [1, 0]], speed_mps: 1, "
                           "texture: {seed: 1.5}}\n"),
            "test.yaml:4: field 'pedestrians[0].texture.seed': expected a whole number in "
            "0..4294967295");
  EXPECT_EQ(ErrorOf(base + "floor: {texture: {pattern: noise, size_m: 2}}\n"),
            "test.yaml:3: field 'floor.texture.size_m': unknown field (expected one of: pattern, "
            "scale_m, seed)");
}

TEST(ScenarioLoader, SyntaxErrorsAndMissingFilesNameTheFile) {
  EXPECT_EQ(ErrorOf("name: x\nrobot: {profile: jackal\n"),
            "test.yaml:3: not valid YAML: end of map flow not found");
  EXPECT_EQ(ErrorOf("- just\n- a list\n"),
            "test.yaml:1: expected a scenario (a mapping with name, robot, ...)");
  testing::TempDir dir;
  const std::string missing = (dir / "nope.yaml").string();
  try {
    LoadScenarioFile(missing);
    FAIL() << "a missing file was read";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), missing + ": cannot open the scenario file");
  }
}

}  // namespace
}  // namespace pccbf::samples

namespace pccbf::samples {
namespace {

TEST(ScenarioLoader, ReadsTheRobotsScriptedRoute) {
  const Scenario s = ParseScenario(
      "name: routed\nrobot: {profile: turtlebot4, goal_m: [6, 0], route: [[1.2, -0.4, 0.3], [2.0, 0.5, 0.1]]}\n",
      "routed.yaml");
  ASSERT_EQ(s.robot.route.size(), 2u);
  EXPECT_EQ(s.robot.route[0], Eigen::Vector3d(1.2, -0.4, 0.3));
  EXPECT_EQ(s.robot.route[1], Eigen::Vector3d(2.0, 0.5, 0.1));
  EXPECT_EQ(ErrorOf("name: x\nrobot: {profile: jackal, goal_m: [1, 1], route: [[1, 1, 0]]}\n"),
            "test.yaml:2: field 'robot.route[0]': expected a point [x_m, y_m, speed_mps] with speed_mps > 0");
}

}  // namespace
}  // namespace pccbf::samples
