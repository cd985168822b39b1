#include "analysis/truth_clearance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace pccbf::analysis {
namespace {

using replay::GroundTruth;
using replay::GroundTruthSolidShape;
using replay::PedestrianTruthSample;
using replay::SolidKind;

constexpr double kTolM = 1e-12;
constexpr TimeNs kSecondNs = 1'000'000'000;

// The Jackal footprint of the paper profile: 0.508 x 0.430 m, 0.25 m high.
pipeline::RobotConfig Jackal() { return pipeline::RobotConfig{}; }

GroundTruthSolidShape Solid(SolidKind kind, const std::string& name, const Eigen::Vector3d& centre_m,
                            const Eigen::Vector3d& size_m, double yaw_rad = 0.0) {
  GroundTruthSolidShape solid;
  solid.kind = kind;
  solid.type = name.substr(0, name.find(' '));
  solid.name = name;
  solid.X_WS = Eigen::Translation3d(centre_m) * Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ());
  solid.size_m = size_m;
  return solid;
}

TEST(FootprintDistance, RectanglesApartAreNearestAtACorner) {
  const pipeline::RobotConfig robot = Jackal();
  const Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  const GroundTruthSolidShape ahead = Solid(SolidKind::kBox, "box 0", {2.0, 0.0, 0.5}, {1.0, 1.0, 1.0});
  // Face to face: 2 - 0.5 (box) - 0.254 (half the length).
  EXPECT_NEAR(FootprintDistance(robot, origin, 0.0, ahead), 1.246, kTolM);
  // Turned a quarter: the robot's half width 0.215 faces the box.
  EXPECT_NEAR(FootprintDistance(robot, origin, M_PI / 2, ahead), 1.285, kTolM);
  // Corner to corner: (0.254, 0.215) to (1.5, 1.5).
  const GroundTruthSolidShape diagonal = Solid(SolidKind::kBox, "box 1", {2.0, 2.0, 0.5}, {1.0, 1.0, 1.0});
  EXPECT_NEAR(FootprintDistance(robot, origin, 0.0, diagonal), std::hypot(1.246, 1.285), kTolM);
  // A box turned by 45 degrees points its corner at the robot's face: 2 - sqrt(0.5) - 0.254.
  const GroundTruthSolidShape turned = Solid(SolidKind::kBox, "box 2", {2.0, 0.0, 0.5}, {1.0, 1.0, 1.0}, M_PI / 4);
  EXPECT_NEAR(FootprintDistance(robot, origin, 0.0, turned), 2.0 - std::sqrt(0.5) - 0.254, 1e-9);
}

TEST(FootprintDistance, OverlapIsZeroAndACylinderIsADisc) {
  const pipeline::RobotConfig robot = Jackal();
  // A turned 0.6 m box over the robot's front left corner.
  const GroundTruthSolidShape touching = Solid(SolidKind::kBox, "box 0", {0.5, 0.3, 0.5}, {0.6, 0.6, 1.0}, 0.3);
  EXPECT_EQ(FootprintDistance(robot, Eigen::Vector2d::Zero(), 0.0, touching), 0.0);
  // A crossing "plus" shape: no corner of either lies inside the other.
  const GroundTruthSolidShape plus = Solid(SolidKind::kBox, "box 1", {0.0, 0.0, 0.5}, {0.1, 2.0, 1.0});
  EXPECT_EQ(FootprintDistance(robot, Eigen::Vector2d::Zero(), 0.0, plus), 0.0);
  // A 0.2 m cylinder 1 m to the side: 1 - 0.215 - 0.1; the robot standing at (3, -1).
  const GroundTruthSolidShape leg = Solid(SolidKind::kCylinder, "table 0", {3.0, 0.0, 0.4}, {0.2, 0.2, 0.8});
  EXPECT_NEAR(FootprintDistance(robot, {3.0, -1.0}, 0.0, leg), 0.685, kTolM);
}

TEST(MeasureTruthClearance, SolidsAboveTheRobotAreLeftOutAndPedestriansInterpolated) {
  const pipeline::RobotConfig robot = Jackal();  // 0.25 m high.
  GroundTruth truth;
  GroundTruthSolidShape body = Solid(SolidKind::kBox, "pedestrian walker", {0, 0, 0.875}, {0.35, 0.5, 1.75});
  body.type = "pedestrian";
  body.name = "walker";
  truth.AddObjects({
      // A table top from 0.73 to 0.77 m, right above the robot: passed under.
      Solid(SolidKind::kBox, "table 0", {0.0, 0.0, 0.75}, {1.2, 0.7, 0.04}),
      // Its leg, from the floor: 1 - 0.254 - 0.025 ahead.
      Solid(SolidKind::kCylinder, "table 1", {1.0, 0.0, 0.365}, {0.05, 0.05, 0.73}),
      body,
  });
  PedestrianTruthSample sample;
  sample.name = "walker";
  sample.position_m = {3.0, 2.0, 0.875};
  sample.stamp_ns = 10 * kSecondNs;
  truth.AddPedestrian(sample);
  sample.position_m = {3.0, 0.0, 0.875};
  sample.stamp_ns = 11 * kSecondNs;
  truth.AddPedestrian(sample);

  const Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  const TruthClearance at = MeasureTruthClearance(truth, robot, X_WB, 10 * kSecondNs + kSecondNs / 2);
  EXPECT_NEAR(at.static_m, 1.0 - 0.254 - 0.025, kTolM);
  EXPECT_EQ(at.static_name, "table 1");
  // Halfway, at (3, 1) facing +x: its 0.35 x 0.5 m body from x = 2.825 and y = 0.75, against
  // the footprint's corner (0.254, 0.215).
  EXPECT_NEAR(at.pedestrian_m, std::hypot(2.825 - 0.254, 0.75 - 0.215), 1e-9);
  EXPECT_EQ(at.pedestrian_name, "walker");
  EXPECT_TRUE(at.pedestrian_position_m.isApprox(Eigen::Vector2d(3.0, 1.0)));

  // Before its first sample the pedestrian is not there.
  const TruthClearance before = MeasureTruthClearance(truth, robot, X_WB, 9 * kSecondNs);
  EXPECT_TRUE(std::isinf(before.pedestrian_m));
  EXPECT_EQ(before.pedestrian_name, "");
}

}  // namespace
}  // namespace pccbf::analysis
