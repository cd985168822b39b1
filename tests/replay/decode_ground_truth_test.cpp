#include "replay/decode_ground_truth.hpp"

#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/Image.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>

#include "common/error.hpp"
#include "tests/replay/decode_test_bags.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::replay {
namespace {

using testing::RoundTrip;
using testing::TempDir;
using testing::TestBag;

constexpr TimeNs kReceiveNs = 7000000011;

nav_msgs::Odometry PedestrianMessage(const std::string& name, TimeNs stamp_ns, double x, double y, double yaw_rad,
                                     double speed_mps) {
  nav_msgs::Odometry odom;
  odom.header.stamp.fromNSec(static_cast<std::uint64_t>(stamp_ns));
  odom.header.frame_id = "odom";
  odom.child_frame_id = name;
  odom.pose.pose.position.x = x;
  odom.pose.pose.position.y = y;
  odom.pose.pose.position.z = 0.85;
  odom.pose.pose.orientation.z = std::sin(yaw_rad / 2);
  odom.pose.pose.orientation.w = std::cos(yaw_rad / 2);
  odom.twist.twist.linear.x = speed_mps;
  return odom;
}

visualization_msgs::Marker SolidMarker(const std::string& ns, int id, const std::string& text, int type, double x,
                                       double y, double z, double sx, double sy, double sz) {
  visualization_msgs::Marker marker;
  marker.header.frame_id = "odom";
  marker.ns = ns;
  marker.id = id;
  marker.text = text;
  marker.type = type;
  marker.action = visualization_msgs::Marker::ADD;
  marker.pose.position.x = x;
  marker.pose.position.y = y;
  marker.pose.position.z = z;
  marker.pose.orientation.w = 1.0;
  marker.scale.x = sx;
  marker.scale.y = sy;
  marker.scale.z = sz;
  return marker;
}

TEST(DecodeGroundTruth, PedestrianVelocityIsRotatedIntoWorld) {
  TempDir dir;
  // Heading -pi/2 (walking towards -y) at 1.2 m/s: v_W = (0, -1.2).
  const auto result =
      DecodePedestrianTruth(RoundTrip(dir / "p.bag", "/sim/pedestrians", kReceiveNs,
                                      PedestrianMessage("crosser", 6999000000, 2.5, 3.0, -M_PI / 2, 1.2)));
  ASSERT_TRUE(result.ok()) << result.message();
  const PedestrianTruthSample& sample = result.value();
  EXPECT_EQ(sample.name, "crosser");
  EXPECT_EQ(sample.stamp_ns, 6999000000);
  EXPECT_TRUE(sample.position_m.isApprox(Eigen::Vector3d(2.5, 3.0, 0.85)));
  EXPECT_NEAR(sample.yaw_rad, -M_PI / 2, 1e-12);
  EXPECT_NEAR(sample.velocity_W_mps.x(), 0.0, 1e-12);
  EXPECT_NEAR(sample.velocity_W_mps.y(), -1.2, 1e-12);
}

TEST(DecodeGroundTruth, PedestrianWithoutNameOrOfWrongTypeFails) {
  TempDir dir;
  auto result = DecodePedestrianTruth(
      RoundTrip(dir / "a.bag", "/sim/pedestrians", kReceiveNs, PedestrianMessage("", 1, 0, 0, 0, 0)));
  EXPECT_EQ(result.failure(), DecodeFailure::kInvalid);
  EXPECT_EQ(result.message(), "/sim/pedestrians at 7.000000011 s: child_frame_id (the pedestrian's name) is empty");
  result = DecodePedestrianTruth(RoundTrip(dir / "b.bag", "/sim/pedestrians", kReceiveNs, sensor_msgs::Image()));
  EXPECT_EQ(result.failure(), DecodeFailure::kWrongType);
}

TEST(DecodeGroundTruth, ObjectMarkersBecomeSolidsAndDeletesAreSkipped) {
  visualization_msgs::MarkerArray array;
  array.markers.push_back(SolidMarker("box", 0, "box 0", visualization_msgs::Marker::CUBE, 1, 2, 0.5, 0.8, 0.6, 1.0));
  array.markers.push_back(
      SolidMarker("table", 3, "table 0", visualization_msgs::Marker::CYLINDER, 3, -1, 0.35, 0.05, 0.05, 0.7));
  visualization_msgs::Marker deleted =
      SolidMarker("box", 9, "gone", visualization_msgs::Marker::CUBE, 0, 0, 0, 1, 1, 1);
  deleted.action = visualization_msgs::Marker::DELETE;
  array.markers.push_back(deleted);
  TempDir dir;
  const auto result = DecodeObjectMarkers(RoundTrip(dir / "o.bag", "/sim/objects", kReceiveNs, array));
  ASSERT_TRUE(result.ok()) << result.message();
  ASSERT_EQ(result.value().size(), 2u);
  const GroundTruthSolidShape& box = result.value()[0];
  EXPECT_EQ(box.kind, SolidKind::kBox);
  EXPECT_EQ(box.type, "box");
  EXPECT_EQ(box.name, "box 0");
  EXPECT_TRUE(box.X_WS.translation().isApprox(Eigen::Vector3d(1, 2, 0.5)));
  EXPECT_EQ(box.size_m, Eigen::Vector3d(0.8, 0.6, 1.0));
  // The box spans x in [0.6, 1.4]: a point at x = 1.9 on its centre line is 0.5 m away.
  EXPECT_NEAR(box.DistanceTo({1.9, 2.0, 0.5}), 0.5, 1e-12);
  EXPECT_EQ(box.DistanceTo({1.1, 2.1, 0.2}), 0.0);
  const GroundTruthSolidShape& leg = result.value()[1];
  EXPECT_EQ(leg.kind, SolidKind::kCylinder);
  EXPECT_EQ(leg.id, 3);
  // Radius 0.025 m: 0.3 m from the axis at mid height is 0.275 m from the surface.
  EXPECT_NEAR(leg.DistanceTo({3.3, -1.0, 0.35}), 0.275, 1e-12);
}

TEST(DecodeGroundTruth, MarkerOfOtherShapeOrZeroScaleFails) {
  visualization_msgs::MarkerArray array;
  array.markers.push_back(SolidMarker("box", 4, "box 4", visualization_msgs::Marker::SPHERE, 0, 0, 0, 1, 1, 1));
  TempDir dir;
  auto result = DecodeObjectMarkers(RoundTrip(dir / "a.bag", "/sim/objects", kReceiveNs, array));
  EXPECT_EQ(result.failure(), DecodeFailure::kInvalid);
  EXPECT_EQ(result.message(),
            "/sim/objects at 7.000000011 s: marker ns 'box' id 4: type 2, expected CUBE (1) or CYLINDER (3)");
  array.markers[0].type = visualization_msgs::Marker::CUBE;
  array.markers[0].scale.y = 0.0;
  result = DecodeObjectMarkers(RoundTrip(dir / "b.bag", "/sim/objects", kReceiveNs, array));
  EXPECT_EQ(result.message(), "/sim/objects at 7.000000011 s: marker ns 'box' id 4: scale must be finite and positive");
}

TEST(DecodeGroundTruth, CollisionsKeepWhatWasHit) {
  visualization_msgs::MarkerArray array;
  visualization_msgs::Marker sphere = SolidMarker("collision", 1, "pedestrian actor2",
                                                  visualization_msgs::Marker::SPHERE, 1.5, -0.25, 0, 0.3, 0.3, 0.3);
  sphere.header.stamp.fromNSec(6500000000);
  array.markers.push_back(sphere);
  TempDir dir;
  const auto result = DecodeCollisions(RoundTrip(dir / "c.bag", "/sim/collisions", kReceiveNs, array));
  ASSERT_TRUE(result.ok()) << result.message();
  ASSERT_EQ(result.value().size(), 1u);
  EXPECT_EQ(result.value()[0].what, "pedestrian actor2");
  EXPECT_EQ(result.value()[0].stamp_ns, 6500000000);
  EXPECT_EQ(result.value()[0].position_m, Eigen::Vector3d(1.5, -0.25, 0.0));
}

TEST(GroundTruth, LoaderInterpolatesPedestriansAndKeepsStaticSolids) {
  TempDir dir;
  {
    TestBag bag(dir / "truth.bag");
    // Written out of stamp order: the loader sorts each pedestrian's samples.
    bag.Write("/sim/pedestrians", 2000000000, PedestrianMessage("b", 2000000000, 1.0, 1.0, 0.0, 0.5));
    bag.Write("/sim/pedestrians", 2000000001, PedestrianMessage("a", 3000000000, 2.0, 0.0, 0.0, 1.0));
    bag.Write("/sim/pedestrians", 2000000002, PedestrianMessage("a", 1000000000, 0.0, 0.0, 0.0, 0.0));
    visualization_msgs::MarkerArray first;
    first.markers.push_back(SolidMarker("box", 0, "box 0", visualization_msgs::Marker::CUBE, 4, 0, 0.5, 1, 1, 1));
    first.markers.push_back(
        SolidMarker("pedestrian", 0, "a", visualization_msgs::Marker::CUBE, 0, 0, 0.85, 0.5, 0.35, 1.7));
    bag.Write("/sim/objects", 2000000003, first);
    visualization_msgs::MarkerArray later = first;
    later.markers[0].scale.x = 9.0;  // Static solids come from the first snapshot only.
    bag.Write("/sim/objects", 2000000004, later);
    nav_msgs::Odometry unnamed = PedestrianMessage("", 1, 0, 0, 0, 0);
    bag.Write("/sim/pedestrians", 2000000005, unnamed);
    bag.ReadAll();
  }
  const GroundTruth truth = LoadGroundTruth((dir / "truth.bag").string());
  EXPECT_EQ(truth.pedestrian_names(), (std::vector<std::string>{"a", "b"}));
  ASSERT_EQ(truth.static_solids().size(), 1u);
  EXPECT_EQ(truth.static_solids()[0].size_m.x(), 1.0);
  EXPECT_EQ(truth.BodySizeOf("a"), Eigen::Vector3d(0.5, 0.35, 1.7));
  EXPECT_EQ(truth.BodySizeOf("b"), Eigen::Vector3d::Zero());
  EXPECT_EQ(truth.skipped().at("/sim/pedestrians: invalid"), 1);
  EXPECT_FALSE(truth.camera().has_value());  // No camera_info, no /tf_static.
  // At 1.5 s, a quarter of the way from (0, 0) at 1 s to (2, 0) at 3 s; b has one sample at 2 s.
  std::vector<PedestrianTruthSample> at = truth.PedestriansAt(1500000000);
  ASSERT_EQ(at.size(), 1u);
  EXPECT_EQ(at[0].name, "a");
  EXPECT_NEAR(at[0].position_m.x(), 0.5, 1e-12);
  EXPECT_NEAR(at[0].velocity_W_mps.x(), 0.25, 1e-12);
  at = truth.PedestriansAt(2000000000);
  ASSERT_EQ(at.size(), 2u);
  EXPECT_EQ(at[1].name, "b");
  EXPECT_TRUE(truth.PedestriansAt(3000000001).empty());
}

TEST(GroundTruth, BagWithoutSimTopicsIsRejected) {
  TempDir dir;
  {
    TestBag bag(dir / "plain.bag");
    bag.Write("/zed2i/zed_node/odom", 1000, PedestrianMessage("x", 1, 0, 0, 0, 0));
    bag.ReadAll();
  }
  const std::string path = (dir / "plain.bag").string();
  try {
    LoadGroundTruth(path);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    EXPECT_EQ(std::string(e.what()), path +
                                         " has no /sim/ ground truth (/sim/pedestrians, /sim/objects); it was "
                                         "not written by `pccbf sample`");
  }
}

TEST(GroundTruth, EitherSimTopicMakesABagOneWithGroundTruth) {
  EXPECT_TRUE(HasGroundTruth({{"/tf", "tf2_msgs/TFMessage"}, {"/sim/objects", "visualization_msgs/MarkerArray"}}));
  EXPECT_TRUE(HasGroundTruth({{"/sim/pedestrians", "nav_msgs/Odometry"}}));
  // Collisions alone say nothing of where anything was.
  EXPECT_FALSE(HasGroundTruth({{"/sim/collisions", "visualization_msgs/MarkerArray"}, {"/tf", "tf2_msgs/TFMessage"}}));
  EXPECT_FALSE(HasGroundTruth({}));
}

}  // namespace
}  // namespace pccbf::replay
