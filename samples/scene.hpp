#pragma once

/// @file
/// A scenario brought to life: its solids and pedestrians at any time t, as meshes to render
/// and as geometry to query (pedestrian ground truth, projected person boxes, collisions).
///
/// Every obstacle is made of solid parts: boxes and vertical cylinders, each turned only about
/// the vertical. A table is a top and four legs, a blackboard a board and two legs, a
/// pedestrian two legs, a torso and a head inside the body box of its size_m. Times t_s are
/// seconds from the start of the run; the scene holds no clock.
///
/// Usage:
/// @code
///   const samples::Scene scene(samples::LoadScenarioFile("world.yaml"));
///   const samples::PedestrianState person = scene.PedestrianAt(0, 12.5);
///   renderer.Render(k, X_WC, scene.MeshesAt(12.5), &depth, &color);
/// @endcode

#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "pipeline/inputs.hpp"
#include "render/mesh.hpp"
#include "samples/scenario.hpp"

namespace pccbf::samples {

/// One solid piece of the world.
struct SolidPart {
  enum class Shape { kBox, kCylinder };
  Shape shape = Shape::kBox;
  /// Box: edge lengths along its x, y, z. Cylinder: (2 r, 2 r, height).
  Eigen::Vector3d size_m = Eigen::Vector3d::Ones();
  /// Pose of the part's centre; its z axis is vertical (only yaw turns a part).
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  render::ColorRgb color;
  render::SurfaceTexture texture;  ///< Its obstacle's or pedestrian's.
};

/// Ground truth of one pedestrian at one time.
struct PedestrianState {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();    ///< Body centre on the floor, in W.
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();  ///< Zero while standing.
  double yaw_rad = 0.0;         ///< Heading of the body (the current segment's direction).
  bool walking = false;         ///< False before start_time_s and after a final stop.
};

/// The visible part of a pedestrian in an image (Scene::SeePedestrian).
struct PedestrianSighting {
  Detection2D box;             ///< The box around what is seen of the body, image pixels.
  double visible_share = 0.0;  ///< Share of the body's silhouette that nothing hides, (0, 1].
};

/// The robot's body for collision checks: a disc or a rectangle centred on the base origin,
/// from the floor up to height_m.
struct RobotFootprint {
  enum class Shape { kDisc, kRectangle };
  Shape shape = Shape::kDisc;
  double radius_m = 0.2;                        ///< Disc radius.
  Eigen::Vector2d size_m{0.5, 0.4};             ///< Rectangle length along x_B and width.
  double height_m = 0.4;                        ///< Top of the robot above the floor.
};

/// What a robot footprint touches (Scene::FindFootprintContact).
struct FootprintContact {
  enum class Kind { kObstacle, kPedestrian };
  Kind kind = Kind::kObstacle;
  std::size_t index = 0;  ///< Into scenario().obstacles or scenario().pedestrians, by kind.
};

/// The body of a profile, with the outer sizes the pipeline's robot profiles use
/// (pipeline/robot_config.hpp, analysis/profiles.cpp): jackal a 0.508 x 0.430 m rectangle
/// 0.25 m high, turtlebot4 a disc of radius 0.171 m (342 x 339 mm), 0.351 m high.
RobotFootprint DefaultFootprint(RobotProfile profile);

/// The scene of one scenario. Holds the scenario and the meshes of its parts; a MeshInstance
/// it returns points into the scene and stays valid while the scene lives (moving the scene
/// keeps it valid). Cheap queries. Its one state is which pedestrian triggers have fired
/// (Pedestrian::start_when), set by UpdateTriggers as the robot moves.
class Scene {
 public:
  /// Builds the parts and meshes. The scenario is trusted as loaded by ParseScenario.
  explicit Scene(Scenario scenario);

  const Scenario& scenario() const { return scenario_; }

  /// The solid parts of the static obstacles, in scenario order.
  const std::vector<SolidPart>& static_parts() const { return static_parts_; }

  /// Number of pedestrians.
  std::size_t num_pedestrians() const { return scenario_.pedestrians.size(); }

  /// Fires the start trigger of every waiting pedestrian whose condition the robot at
  /// `robot_pose` meets at t_s; each fires once, at the first such call. Call it at each
  /// robot step, in time order. A pedestrian whose trigger has not fired stands still.
  void UpdateTriggers(const Pose2D& robot_pose, double t_s);

  /// When pedestrian `index` starts (or started) walking: start_time_s, counted from its
  /// trigger's firing when it has one; +infinity while that trigger waits.
  double PedestrianStartS(std::size_t index) const;

  /// Where pedestrian `index` (< num_pedestrians()) is at time t_s, and how fast it moves.
  PedestrianState PedestrianAt(std::size_t index, double t_s) const;

  /// The pose of pedestrian `index`'s body box at t_s: centre at half its height above the
  /// floor position, x along the heading. The box's edge lengths are (depth, width, height)
  /// from the pedestrian's size_m.
  Eigen::Isometry3d PedestrianBodyPose(std::size_t index, double t_s) const;

  /// The solid parts of pedestrian `index` at t_s (legs, torso, head), in W.
  std::vector<SolidPart> PedestrianParts(std::size_t index, double t_s) const;

  /// Everything to draw at t_s: the floor, the static parts and the pedestrians.
  std::vector<render::MeshInstance> MeshesAt(double t_s) const;

  /// The 2-D box, in image pixels, of pedestrian `index`'s body box seen from a camera at
  /// X_WC: the bounding rectangle of the projections of its 8 corners (with the edges that
  /// cross the plane z_C = 0.05 m cut there), clipped to the image [0, W] x [0, H]. Pixel
  /// coordinates follow scene_renderer.hpp (u = fx x / z + cx). Occlusion is not considered.
  /// @return nullopt when the body is wholly behind that plane or outside the image.
  std::optional<Detection2D> ProjectPedestrianBox(std::size_t index, double t_s,
                                                  const CameraIntrinsics& intrinsics,
                                                  const Eigen::Isometry3d& X_WC) const;

  /// What a camera at X_WC sees of pedestrian `index` at t_s, as a person detector boxes it:
  /// the visible part. The body's silhouette (its parts) is sampled on a grid of at most 48 x 96
  /// rays over its projected box, about 2 px apart; a ray sees the body when no static part and
  /// no other pedestrian's part lies nearer along it (the floor hides nothing from a camera
  /// above it). Each side of the projected box moves in by as much as occlusion cuts the
  /// silhouette on that side, so an unhidden body keeps ProjectPedestrianBox's box exactly.
  /// @return nullopt when ProjectPedestrianBox gives none or no ray sees the body.
  std::optional<PedestrianSighting> SeePedestrian(std::size_t index, double t_s,
                                                  const CameraIntrinsics& intrinsics,
                                                  const Eigen::Isometry3d& X_WC) const;

  /// True if the robot's body at `pose` overlaps any static part or any pedestrian part at
  /// t_s: the parts must overlap in height ([0, height_m]) and in the floor plane. A table top
  /// or blackboard board above height_m therefore does not collide; their legs do.
  bool FootprintCollides(const Pose2D& pose, const RobotFootprint& footprint, double t_s) const;

  /// The first thing the robot's body at `pose` overlaps at t_s (same test as
  /// FootprintCollides): static obstacles in scenario order, then pedestrians; nullopt if none.
  std::optional<FootprintContact> FindFootprintContact(const Pose2D& pose,
                                                       const RobotFootprint& footprint,
                                                       double t_s) const;

 private:
  // One pedestrian's parts in its body frame (origin on the floor, x along the heading).
  struct PedestrianModel {
    std::vector<SolidPart> parts_B;
    std::vector<render::Mesh> meshes;
  };

  Scenario scenario_;
  std::vector<SolidPart> static_parts_;
  std::vector<std::size_t> static_part_obstacle_;  // Obstacle index of each static part.
  std::vector<render::Mesh> static_meshes_;
  render::Mesh floor_mesh_;
  std::vector<PedestrianModel> pedestrian_models_;
  std::vector<double> path_lengths_m_;
  std::vector<double> trigger_fired_s_;  // Per pedestrian; +infinity until it fires.
};

}  // namespace pccbf::samples
