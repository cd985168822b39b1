#pragma once

/// @file
/// Scenario files: the world of a synthetic field run (DESIGN.md §6) as plain data, and the
/// YAML loader that fills it.
///
/// Frames and units: the world W has z up and the floor at z = 0 (pipeline/inputs.hpp); every
/// position is in metres in W, every angle in radians (yaw counter-clockwise from +x about +z),
/// speeds in m/s, rates in Hz, times in seconds from the start of the run (t = 0). Every
/// obstacle stands on the floor unless it says otherwise.
///
/// The YAML format, with every field (a field with a default may be left out; `color_rgb`
/// is [r, g, b] in 0..255 on every obstacle and pedestrian, and so is `texture`, a procedural
/// pattern for stereo matching (render/surface_texture.hpp) given as
/// `texture: {pattern: wood, scale_m: 0.15, seed: 3}`; pattern is plain, noise, wood, fabric or
/// checker, scale_m > 0 (default 0.1), seed a whole number >= 0 (default the obstacle's or
/// pedestrian's index in its list). Default patterns: box and table wood, cylinder and
/// blackboard noise, pedestrian fabric, wall and floor plain, as many real walls are):
/// @code
///   name: comparison                 # required, a word used in file and topic names
///   description: "free text"         # default ""
///   duration_s: 30                   # > 0, default 30
///   floor: {size_m: [40, 40], centre_m: [7, 0], color_rgb: [120, 120, 120]}   # all optional
///                                    # (texture too)
///   robot:
///     profile: jackal                # jackal | turtlebot4 (required)
///     start_pose: [0, 0, 0]          # x_m, y_m, yaw_rad (default 0 0 0)
///     goal_m: [15, 0]                # required
///     route: [[1.5, -0.7, 1.0]]      # default none: points [x_m, y_m, speed_mps] the
///                                    # scripted driver passes, in order, before the goal
///   camera:                          # optional as a whole
///     preset: zed2i_640x360          # zed2i_640x360 (default) | upstream_sim_110deg
///     intrinsics: {width_px: 640, height_px: 360, fx_px: 264, fy_px: 264, cx_px: 320, cy_px: 180}
///                                    # instead of a preset; not both
///     mount: {position_m: [0, 0.06, 0.30], pitch_rad: 0}   # optical frame in the base; pitch
///                                    # > 0 tilts the camera down (default as shown)
///     depth_rate_hz: 15              # > 0, default 15
///     color_rate_hz: 15             # > 0, default 15
///     depth_model: exact_noise       # exact_noise (default): the rendered z with range noise
///                                    # and edge dropouts; stereo: SGBM on a rendered stereo pair
///                                    # (zed2i_simulator.hpp)
///   obstacles:                       # default none; each has a `type`
///     - {type: box, centre_m: [8.15, 2.06], size_m: [1.01, 1.0, 2.0], yaw_rad: 0, elevation_m: 0}
///     - {type: cylinder, centre_m: [5, 0], radius_m: 0.5, height_m: 1.0, elevation_m: 0}
///     - {type: wall, from_m: [0, 3], to_m: [20, 3], height_m: 2.0, thickness_m: 0.1}
///     - {type: table, centre_m: [2.5, 0.5], yaw_rad: -1.0177, top_size_m: [1.5, 0.8],
///        top_height_m: 1.015, top_thickness_m: 0.03, leg_radius_m: 0.02,
///        leg_inset_m: [0.07, 0.02]}
///     - {type: blackboard, centre_m: [4, 0], yaw_rad: 1.5708, board_width_m: 1.6,
///        board_height_m: 1.0, board_thickness_m: 0.05, bottom_height_m: 0.6, leg_radius_m: 0.03}
///   pedestrians:                     # default none
///     - name: actor2                 # default "pedestrian<index>"
///       waypoints_m: [[13, 12.5], [13, -2.5]]   # >= 2 points, no two in a row equal
///       speed_mps: 1.0               # > 0, required
///       start_time_s: 0              # >= 0, default 0: stands at the first point until then
///       start_when: {robot_within_m: 2.0, of_m: [2.5, 0]}  # optional: waits for the robot,
///                                    # then walks start_time_s after its centre first comes
///                                    # within robot_within_m (> 0) of of_m
///       loop: true                   # default false: restarts from the first point at the end
///       size_m: [0.5, 0.4, 1.7]      # width across the walk, depth along it, height
/// @endcode
/// Unknown fields are errors. Sizes, radii, heights and thicknesses must be > 0; elevations
/// and heights above the floor >= 0.

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Geometry>

#include "pipeline/inputs.hpp"
#include "render/mesh.hpp"

namespace pccbf::samples {

/// A box standing on the floor (or raised by elevation_m), rotated by yaw about its centre.
struct BoxObstacle {
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();   ///< Centre of the footprint in W.
  Eigen::Vector3d size_m{1.0, 1.0, 1.0};                ///< Edge lengths along its x, y, z.
  double yaw_rad = 0.0;
  double elevation_m = 0.0;                             ///< Height of its bottom face, >= 0.
  render::ColorRgb color{150, 110, 70};
  render::SurfaceTexture texture{render::SurfaceTexture::Pattern::kWood};
};

/// A vertical cylinder standing on the floor (or raised by elevation_m).
struct CylinderObstacle {
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
  double radius_m = 0.5;
  double height_m = 1.0;
  double elevation_m = 0.0;
  render::ColorRgb color{90, 120, 160};
  render::SurfaceTexture texture{render::SurfaceTexture::Pattern::kNoise};
};

/// A straight wall from one end point to the other (the thickness centred on that line).
struct WallObstacle {
  Eigen::Vector2d from_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d to_m = Eigen::Vector2d::UnitX();
  double height_m = 2.0;
  double thickness_m = 0.1;
  render::ColorRgb color{210, 205, 195};
  render::SurfaceTexture texture{render::SurfaceTexture::Pattern::kPlain};
};

/// A table: a top (a flat box) on four thin cylindrical legs at its corners, inset from the
/// top's edges. The robot can pass under the top; only the legs block it.
struct TableObstacle {
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;                          ///< Heading of the top's length (its x).
  Eigen::Vector2d top_size_m{1.5, 0.8};          ///< Length (along x) and width of the top.
  double top_height_m = 0.75;                    ///< Height of the top's upper surface.
  double top_thickness_m = 0.03;
  double leg_radius_m = 0.02;
  Eigen::Vector2d leg_inset_m{0.05, 0.05};       ///< Leg axis to the top's edge, along x, y.
  render::ColorRgb color{160, 120, 80};
  render::SurfaceTexture texture{render::SurfaceTexture::Pattern::kWood};
};

/// A blackboard, the paper's hollow obstacle: a board on two legs, one at each end of the
/// board. A robot can pass under the board (if bottom_height_m clears it) or between the legs.
struct BlackboardObstacle {
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;                          ///< Heading of the board's width (its x).
  double board_width_m = 1.6;
  double board_height_m = 1.0;
  double board_thickness_m = 0.05;
  double bottom_height_m = 0.6;                  ///< Height of the board's lower edge, >= 0.
  double leg_radius_m = 0.03;                    ///< Legs run from the floor to the board's top.
  render::ColorRgb color{40, 70, 50};
  render::SurfaceTexture texture{render::SurfaceTexture::Pattern::kNoise};
};

/// One static obstacle.
using Obstacle =
    std::variant<BoxObstacle, CylinderObstacle, WallObstacle, TableObstacle, BlackboardObstacle>;

/// What a pedestrian waits for before walking: the robot's centre within robot_within_m of
/// point_m. It makes an encounter happen where it is meant to whatever the robot's speed, as a
/// scripted actor in a simulator is triggered by the robot, not by the clock.
struct PedestrianTrigger {
  Eigen::Vector2d point_m = Eigen::Vector2d::Zero();  ///< In W.
  double robot_within_m = 1.0;                        ///< > 0.
};

/// A person walking a polyline at constant speed. Before start_time_s they stand at the first
/// waypoint; after the last one they stand there, or, with `loop`, start again from the first
/// (as a Gazebo actor does). To walk back and forth, list the way back as waypoints. With a
/// trigger, start_time_s counts from the moment it fires instead of from t = 0.
struct Pedestrian {
  std::string name;
  std::vector<Eigen::Vector2d> waypoints_m;      ///< >= 2 points in W, no two in a row equal.
  double speed_mps = 1.0;                        ///< > 0.
  double start_time_s = 0.0;                     ///< >= 0.
  std::optional<PedestrianTrigger> start_when;   ///< None: start_time_s counts from t = 0.
  bool loop = false;
  Eigen::Vector3d size_m{0.5, 0.4, 1.7};         ///< Width across the walk, depth along it, height.
  render::ColorRgb color{70, 110, 175};           ///< The shirt's (scenario key color_rgb).
  render::ColorRgb trousers_color{45, 55, 85};
  render::SurfaceTexture texture{render::SurfaceTexture::Pattern::kFabric};  ///< Every part's.
};

/// The robot platform; it fixes speed limits and the footprint (see scene.hpp).
enum class RobotProfile { kJackal, kTurtlebot4 };

/// Where the robot starts and where it is to go.
struct RobotSetup {
  RobotProfile profile = RobotProfile::kJackal;
  Pose2D start;                                  ///< Start pose in W.
  Eigen::Vector2d goal_m = Eigen::Vector2d::Zero();
  /// Points the scripted driver passes before the goal: x_m, y_m in W and the speed to drive
  /// there with, m/s (> 0; clamped to the profile's limit).
  std::vector<Eigen::Vector3d> route;
};

/// How the simulated camera makes depth (zed2i_simulator.hpp).
enum class DepthModel { kExactNoise, kStereo };

/// "exact_noise" or "stereo".
const char* DepthModelName(DepthModel model);

/// The model named `name` (one of DepthModelName's), or false if there is none.
bool ParseDepthModel(const std::string& name, DepthModel* model);

/// The simulated depth/colour camera: intrinsics, mount, rates and depth model.
struct CameraSetup {
  std::string preset = "zed2i_640x360";          ///< The preset used, or "custom".
  CameraIntrinsics intrinsics;                   ///< Resolved from the preset or given.
  Eigen::Vector3d mount_position_m{0.0, 0.06, 0.30};  ///< Optical centre in B.
  double mount_pitch_rad = 0.0;                  ///< Downward tilt of the optical axis.
  double depth_rate_hz = 15.0;
  double color_rate_hz = 15.0;
  DepthModel depth_model = DepthModel::kExactNoise;

  /// The pose of the optical frame C (z forward, x right, y down) in the base B: R_BC maps
  /// z_C to x_B, x_C to -y_B and y_C to -z_B, pitched down by mount_pitch_rad about y_B.
  Eigen::Isometry3d X_BC() const;
};

/// The floor: a flat rectangle at z = 0.
struct FloorSetup {
  Eigen::Vector2d size_m{60.0, 60.0};
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
  render::ColorRgb color{125, 125, 118};
  render::SurfaceTexture texture;                ///< Plain.
};

/// A whole scenario.
struct Scenario {
  std::string name;
  std::string description;
  double duration_s = 30.0;
  FloorSetup floor;
  RobotSetup robot;
  CameraSetup camera;
  std::vector<Obstacle> obstacles;
  std::vector<Pedestrian> pedestrians;
};

/// The real ZED2i's left camera at 640x360 (HD720 calibration downscaled by 2): fx = fy = 264,
/// cx = 320, cy = 180, no distortion (rectified stream).
CameraIntrinsics Zed2iIntrinsics640x360();

/// The upstream Gazebo camera: 640x360, 110 degrees horizontal field of view
/// (fx = fy = 320 / tan(55 deg) = 224.07), principal point at the image centre (320, 180).
CameraIntrinsics UpstreamSimIntrinsics110Deg();

/// The intrinsics of a preset by name ("zed2i_640x360" or "upstream_sim_110deg").
/// @throws pccbf::Error (kConfig) for another name, listing the valid ones.
CameraIntrinsics CameraPresetIntrinsics(const std::string& preset);

/// "jackal" or "turtlebot4".
const char* RobotProfileName(RobotProfile profile);

/// Reads a scenario file.
/// @throws pccbf::Error (kInput) when the file cannot be read, and for every mistake in it,
///   as one line "FILE:LINE: field 'PATH': expected WHAT[, got VALUE]", e.g.
///   "world.yaml:12: field 'obstacles[2].size_m': expected 3 numbers".
Scenario LoadScenarioFile(const std::string& path);

/// Parses scenario YAML held in memory; `source_name` stands for the file in messages.
/// @throws pccbf::Error (kInput) as LoadScenarioFile.
Scenario ParseScenario(const std::string& yaml_text, const std::string& source_name);

}  // namespace pccbf::samples
