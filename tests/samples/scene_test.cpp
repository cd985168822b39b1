#include "samples/scene.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "samples/scenario.hpp"

namespace pccbf::samples {
namespace {

// A walker on an L: 3 m along +x, then 2 m along +y, at 0.5 m/s from t = 4 s; and a looping
// one on a straight line (the upstream actor: x = 13, y from 12.5 down to -2.5 at 1 m/s).
constexpr const char* kWorld = R"(name: scene_test
robot: {profile: jackal, goal_m: [15, 0]}
obstacles:
  - type: table
    centre_m: [2.5, 0.5]
    yaw_rad: -1.0177
    top_size_m: [1.5, 0.8]
    top_height_m: 1.015
    top_thickness_m: 0.03
    leg_radius_m: 0.02
    leg_inset_m: [0.07, 0.02]
  - {type: blackboard, centre_m: [6, 0], yaw_rad: 1.5708, board_width_m: 1.6,
     board_height_m: 1.0, bottom_height_m: 0.6, leg_radius_m: 0.03}
  - {type: box, centre_m: [8.15, 2.06], size_m: [1.01, 1.0, 2.0]}
pedestrians:
  - name: walker
    waypoints_m: [[1, 1], [4, 1], [4, 3]]
    speed_mps: 0.5
    start_time_s: 4
  - name: actor2
    waypoints_m: [[13, 12.5], [13, -2.5]]
    speed_mps: 1.0
    loop: true
)";

Scene MakeScene() { return Scene(ParseScenario(kWorld, "scene_test.yaml")); }

TEST(Scene, PedestrianWalksThePolylineAtItsSpeed) {
  const Scene scene = MakeScene();
  // Before the start: standing at the first point, facing the first segment.
  PedestrianState s = scene.PedestrianAt(0, 3.0);
  EXPECT_FALSE(s.walking);
  EXPECT_TRUE(s.position_m.isApprox(Eigen::Vector2d(1, 1)));
  EXPECT_TRUE(s.velocity_mps.isZero());
  EXPECT_NEAR(s.yaw_rad, 0.0, 1e-12);
  // 5 s after the start: 2.5 m along the first segment.
  s = scene.PedestrianAt(0, 9.0);
  EXPECT_TRUE(s.walking);
  EXPECT_TRUE(s.position_m.isApprox(Eigen::Vector2d(3.5, 1)));
  EXPECT_TRUE(s.velocity_mps.isApprox(Eigen::Vector2d(0.5, 0)));
  // 8 s after the start: 4 m walked, 1 m up the second segment, heading +y.
  s = scene.PedestrianAt(0, 12.0);
  EXPECT_TRUE(s.position_m.isApprox(Eigen::Vector2d(4, 2)));
  EXPECT_TRUE(s.velocity_mps.isApprox(Eigen::Vector2d(0, 0.5)));
  EXPECT_NEAR(s.yaw_rad, M_PI / 2, 1e-12);
  // After 10 s the 5 m are done: it stands at the end (no loop).
  s = scene.PedestrianAt(0, 30.0);
  EXPECT_FALSE(s.walking);
  EXPECT_TRUE(s.position_m.isApprox(Eigen::Vector2d(4, 3)));
  EXPECT_TRUE(s.velocity_mps.isZero());
}

TEST(Scene, LoopingPedestrianRestartsFromTheFirstPoint) {
  const Scene scene = MakeScene();
  // y(t) = 12.5 - (t mod 15): it crosses y = 0 at t = 12.5 s and again at 27.5 s.
  for (double t : {0.0, 12.5, 14.0, 27.5, 31.0}) {
    const PedestrianState s = scene.PedestrianAt(1, t);
    EXPECT_NEAR(s.position_m.x(), 13.0, 1e-12) << t;
    EXPECT_NEAR(s.position_m.y(), 12.5 - std::fmod(t, 15.0), 1e-9) << t;
    EXPECT_TRUE(s.velocity_mps.isApprox(Eigen::Vector2d(0, -1))) << t;
    EXPECT_TRUE(s.walking);
  }
}

TEST(Scene, TriggeredPedestrianWaitsForTheRobotAndThenKeepsItsOwnClock) {
  const Scene untriggered = MakeScene();
  Scenario scenario = untriggered.scenario();
  scenario.pedestrians[0].start_when = PedestrianTrigger{Eigen::Vector2d(5, 0), 1.0};
  scenario.pedestrians[0].start_time_s = 0.5;
  Scene scene(scenario);
  EXPECT_EQ(scene.PedestrianStartS(0), std::numeric_limits<double>::infinity());
  EXPECT_EQ(scene.PedestrianStartS(1), 0.0);  // Not triggered: the clock as before.
  // Far from the point, for a long time: it stands at its first waypoint.
  for (double t = 0.0; t < 20.0; t += 1.0) scene.UpdateTriggers(Pose2D{0.0, 0.0, 0.0}, t);
  EXPECT_FALSE(scene.PedestrianAt(0, 30.0).walking);
  EXPECT_TRUE(scene.PedestrianAt(0, 30.0).position_m.isApprox(Eigen::Vector2d(1, 1)));
  // The robot reaches 1 m from (5, 0) at t = 21 s: it walks from 21.5 s, and later robot
  // positions, near or far, change nothing.
  scene.UpdateTriggers(Pose2D{4.0, 0.0, 0.0}, 21.0);
  scene.UpdateTriggers(Pose2D{5.0, 0.0, 0.0}, 22.0);
  scene.UpdateTriggers(Pose2D{0.0, 0.0, 0.0}, 23.0);
  EXPECT_DOUBLE_EQ(scene.PedestrianStartS(0), 21.5);
  EXPECT_FALSE(scene.PedestrianAt(0, 21.4).walking);
  const PedestrianState s = scene.PedestrianAt(0, 25.5);  // 4 s at 0.5 m/s: 2 m along +x.
  EXPECT_TRUE(s.walking);
  EXPECT_TRUE(s.position_m.isApprox(Eigen::Vector2d(3, 1)));
}

TEST(Scene, TableLegsStandWhereTheUpstreamWorldHasThem) {
  const Scene scene = MakeScene();
  // upstream-algorithms.md §8.1: legs at (3.181, 0.121), (2.534, -0.278), (1.819, 0.879),
  // (2.466, 1.278); the top at 1.0 m (its centre), 1.5 x 0.8 x 0.03.
  const std::vector<SolidPart>& parts = scene.static_parts();
  ASSERT_GE(parts.size(), 5u);
  EXPECT_EQ(parts[0].shape, SolidPart::Shape::kBox);
  EXPECT_NEAR(parts[0].X_WP.translation().z(), 1.0, 1e-12);
  const Eigen::Vector2d expected[] = {{3.181, 0.121}, {2.534, -0.278}, {1.819, 0.879},
                                      {2.466, 1.278}};
  for (const Eigen::Vector2d& leg : expected) {
    bool found = false;
    for (int i = 1; i <= 4; ++i) {
      EXPECT_EQ(parts[i].shape, SolidPart::Shape::kCylinder);
      found = found || (parts[i].X_WP.translation().head<2>() - leg).norm() < 2e-3;
    }
    EXPECT_TRUE(found) << leg.transpose();
  }
  // Table (5) + blackboard (3) + box (1) parts; meshes add the floor and 12 parts a person
  // (legs, shoes, arms and hands in pairs, torso, neck, head, hair).
  EXPECT_EQ(parts.size(), 9u);
  EXPECT_EQ(scene.MeshesAt(0.0).size(), 1u + 9u + 2u * 12u);
}

TEST(Scene, ProjectedBoxContainsTheProjectedBodyCentre) {
  const Scene scene = MakeScene();
  const CameraIntrinsics k = Zed2iIntrinsics640x360();
  // A robot at (9, 0) facing +x with the scenario's camera mount sees the actor on x = 13.
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(9.0, 0.0, 0.0);
  const Eigen::Isometry3d X_WC = X_WB * scene.scenario().camera.X_BC();
  for (double t : {10.0, 12.5, 14.0}) {
    const auto box = scene.ProjectPedestrianBox(1, t, k, X_WC);
    ASSERT_TRUE(box.has_value()) << t;
    const Eigen::Vector3d p_C = X_WC.inverse() * scene.PedestrianBodyPose(1, t).translation();
    const double u = k.fx_px * p_C.x() / p_C.z() + k.cx_px;
    const double v = k.fy_px * p_C.y() / p_C.z() + k.cy_px;
    EXPECT_GT(u, box->x_min_px) << t;
    EXPECT_LT(u, box->x_min_px + box->width_px) << t;
    EXPECT_GT(v, box->y_min_px) << t;
    EXPECT_LT(v, box->y_min_px + box->height_px) << t;
    // 1.7 m tall at about 4 m: the box is about fy * 1.7 / 4 px high, or clipped by the image.
    EXPECT_GT(box->height_px, 60.0) << t;
    EXPECT_LE(box->y_min_px + box->height_px, k.height_px);
  }
  // At t = 5 s the actor is at y = 7.5, far outside the 100-degree view: no box.
  EXPECT_FALSE(scene.ProjectPedestrianBox(1, 5.0, k, X_WC).has_value());
  // Facing away (yaw pi): nothing, even though the body is 4 m away.
  Eigen::Isometry3d X_WB_back = X_WB;
  X_WB_back.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_FALSE(scene
                   .ProjectPedestrianBox(1, 12.5, k, X_WB_back * scene.scenario().camera.X_BC())
                   .has_value());
}

TEST(Scene, ProjectedBoxOfABodyAcrossTheCameraPlaneIsCutThere) {
  const Scene scene = MakeScene();
  const CameraIntrinsics k = Zed2iIntrinsics640x360();
  // The camera stands inside the actor's body at t = 12.5 s (at (13, 0)): part of the box is
  // behind the camera, and the box must still be finite and clipped to the image.
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(13.0, -0.06, 0.0);
  const auto box = scene.ProjectPedestrianBox(1, 12.5, k, X_WB * scene.scenario().camera.X_BC());
  ASSERT_TRUE(box.has_value());
  EXPECT_GE(box->x_min_px, 0.0);
  EXPECT_LE(box->x_min_px + box->width_px, 640.0);
  EXPECT_NEAR(box->width_px, 640.0, 1e-9);  // So close that it fills the image's width.
}

// A person standing 5 m ahead of a Jackal's camera, behind a 0.8 m box at 3 m and beside a wall
// that hides a second person.
constexpr const char* kHidingWorld = R"(name: hiding
robot: {profile: jackal, goal_m: [8, 0]}
obstacles:
  - {type: box, centre_m: [3, 0], size_m: [0.4, 1.5, 0.8]}
  - {type: wall, from_m: [3, 0.9], to_m: [3, 4.0], height_m: 2.5, thickness_m: 0.1}
pedestrians:
  - {name: behind_box, waypoints_m: [[5, 0], [5, -3]], speed_mps: 1.0, start_time_s: 100}
  - {name: behind_wall, waypoints_m: [[5, 2.5], [5, 4]], speed_mps: 1.0, start_time_s: 100}
  - {name: in_the_open, waypoints_m: [[5, -2], [5, -3]], speed_mps: 1.0, start_time_s: 100}
)";

// Pedestrian `index` of kHidingWorld at t = 0, seen from a robot at the origin facing +x.
struct HidingWorldView {
  CameraIntrinsics k = Zed2iIntrinsics640x360();
  Eigen::Isometry3d X_WC;
  std::optional<Detection2D> projected;
  std::optional<PedestrianSighting> seen;
};

HidingWorldView ViewInHidingWorld(std::size_t index) {
  const Scene scene(ParseScenario(kHidingWorld, "hiding.yaml"));
  HidingWorldView view;
  view.X_WC = scene.scenario().camera.X_BC();
  view.projected = scene.ProjectPedestrianBox(index, 0.0, view.k, view.X_WC);
  view.seen = scene.SeePedestrian(index, 0.0, view.k, view.X_WC);
  return view;
}

TEST(Scene, SeenPedestrianKeepsTheProjectedBoxWhenNothingHidesIt) {
  const HidingWorldView view = ViewInHidingWorld(2);
  ASSERT_TRUE(view.projected.has_value());
  ASSERT_TRUE(view.seen.has_value());
  EXPECT_EQ(view.seen->visible_share, 1.0);
  EXPECT_EQ(view.seen->box.x_min_px, view.projected->x_min_px);
  EXPECT_EQ(view.seen->box.y_min_px, view.projected->y_min_px);
  EXPECT_EQ(view.seen->box.width_px, view.projected->width_px);
  EXPECT_EQ(view.seen->box.height_px, view.projected->height_px);
}

TEST(Scene, SeenPedestrianBehindALowBoxIsBoxedAboveIt) {
  const HidingWorldView view = ViewInHidingWorld(0);
  ASSERT_TRUE(view.projected.has_value());
  ASSERT_TRUE(view.seen.has_value());
  const Detection2D& box = view.seen->box;
  // The head shows, so the top stays; the bottom is where the box's top outline hides the
  // body: the higher in the image of its near and far top edges (x = 2.8 and 3.2, z = 0.8).
  EXPECT_EQ(box.y_min_px, view.projected->y_min_px);
  const auto row_of = [&](double x_m) {
    const Eigen::Vector3d p_C = view.X_WC.inverse() * Eigen::Vector3d(x_m, 0.0, 0.8);
    return view.k.fy_px * p_C.y() / p_C.z() + view.k.cy_px;
  };
  const double outline_row = std::min(row_of(2.8), row_of(3.2));
  const double cell_px =
      view.projected->height_px / std::min(96.0, std::ceil(0.5 * view.projected->height_px));
  EXPECT_NEAR(box.y_min_px + box.height_px, outline_row, 1.5 * cell_px);
  EXPECT_LT(box.height_px, 0.6 * view.projected->height_px);
  EXPECT_GT(view.seen->visible_share, 0.2);
  EXPECT_LT(view.seen->visible_share, 0.6);
  // The box is 1.5 m wide, the person 0.5 m: the sides stay.
  EXPECT_EQ(box.x_min_px, view.projected->x_min_px);
  EXPECT_EQ(box.width_px, view.projected->width_px);
}

TEST(Scene, APedestrianBehindAWallIsNotSeen) {
  const HidingWorldView view = ViewInHidingWorld(1);
  ASSERT_TRUE(view.projected.has_value());
  EXPECT_FALSE(view.seen.has_value());
}

TEST(Scene, FootprintCollidesWithLegsButPassesUnderTopsAndBoards) {
  const Scene scene = MakeScene();
  const RobotFootprint jackal = DefaultFootprint(RobotProfile::kJackal);
  const RobotFootprint turtlebot = DefaultFootprint(RobotProfile::kTurtlebot4);
  // Under the middle of the table top (legs are about 0.78 m away): free.
  EXPECT_FALSE(scene.FootprintCollides({2.5, 0.5, 0.0}, jackal, 0.0));
  // The leg at (3.181, 0.121): a Jackal centred 0.2 m from it overlaps (half length 0.254),
  // a TurtleBot4 (radius 0.171) does not touch it (0.171 + 0.02 < 0.2).
  EXPECT_TRUE(scene.FootprintCollides({3.181 - 0.2, 0.121, 0.0}, jackal, 0.0));
  EXPECT_FALSE(scene.FootprintCollides({3.181 - 0.2, 0.121, 0.0}, turtlebot, 0.0));
  // Under the blackboard board (bottom at 0.6 m > 0.25 m robot height), between its legs.
  EXPECT_FALSE(scene.FootprintCollides({6.0, 0.0, 0.0}, jackal, 0.0));
  // Its legs stand at y = +-(0.8 + 0.03) (the board runs along y).
  EXPECT_TRUE(scene.FootprintCollides({6.0, 0.83, 0.0}, turtlebot, 0.0));
  // A taller robot hits the board itself.
  RobotFootprint tall = turtlebot;
  tall.height_m = 0.7;
  EXPECT_TRUE(scene.FootprintCollides({6.0, 0.0, 0.0}, tall, 0.0));
  // The box's face at x = 7.645: a Jackal 0.2 m before it reaches in; turned by 45 degrees it
  // reaches (0.254 + 0.215) / sqrt(2) = 0.332 m ahead.
  EXPECT_TRUE(scene.FootprintCollides({7.645 - 0.2, 2.06, 0.0}, jackal, 0.0));
  EXPECT_TRUE(scene.FootprintCollides({7.645 - 0.3, 2.06, M_PI / 4}, jackal, 0.0));
  EXPECT_FALSE(scene.FootprintCollides({7.645 - 0.36, 2.06, M_PI / 4}, jackal, 0.0));
  // The actor crosses y = 0 at t = 12.5 s: a robot at (13, 0) is hit then, not at t = 10.
  EXPECT_TRUE(scene.FootprintCollides({13.0, 0.0, 0.0}, turtlebot, 12.5));
  EXPECT_FALSE(scene.FootprintCollides({13.0, 0.0, 0.0}, turtlebot, 10.0));
}

TEST(Scene, FootprintContactNamesTheObstacleOrPedestrian) {
  const Scene scene = MakeScene();
  const RobotFootprint turtlebot = DefaultFootprint(RobotProfile::kTurtlebot4);
  // Obstacles: 0 table, 1 blackboard, 2 box; pedestrians: 0 walker, 1 actor2.
  auto contact = scene.FindFootprintContact({6.0, -0.83, 0.0}, turtlebot, 0.0);
  ASSERT_TRUE(contact.has_value());
  EXPECT_EQ(contact->kind, FootprintContact::Kind::kObstacle);
  EXPECT_EQ(contact->index, 1u);
  contact = scene.FindFootprintContact({8.15, 2.06, 0.0}, turtlebot, 0.0);
  ASSERT_TRUE(contact.has_value());
  EXPECT_EQ(contact->index, 2u);
  // The walker stands at (4, 3) after t = 14 s.
  contact = scene.FindFootprintContact({4.1, 3.0, 0.0}, turtlebot, 20.0);
  ASSERT_TRUE(contact.has_value());
  EXPECT_EQ(contact->kind, FootprintContact::Kind::kPedestrian);
  EXPECT_EQ(contact->index, 0u);
  EXPECT_FALSE(scene.FindFootprintContact({0.0, -3.0, 0.0}, turtlebot, 20.0).has_value());
}

}  // namespace
}  // namespace pccbf::samples
