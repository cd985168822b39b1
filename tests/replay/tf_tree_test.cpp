#include "replay/tf_tree.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <geometry_msgs/TransformStamped.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include "common/error.hpp"
#include "tests/replay/decode_test_bags.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::replay {
namespace {

using testing::TempDir;

constexpr TimeNs kSecond = 1000000000;

geometry_msgs::TransformStamped Stamped(const std::string& parent, const std::string& child,
                                        TimeNs stamp_ns, const Eigen::Vector3d& p,
                                        const Eigen::Quaterniond& q) {
  geometry_msgs::TransformStamped t;
  t.header.stamp.fromNSec(static_cast<std::uint64_t>(stamp_ns));
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform.translation.x = p.x();
  t.transform.translation.y = p.y();
  t.transform.translation.z = p.z();
  t.transform.rotation.x = q.x();
  t.transform.rotation.y = q.y();
  t.transform.rotation.z = q.z();
  t.transform.rotation.w = q.w();
  return t;
}

Eigen::Isometry3d Pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = p;
  return X;
}

Eigen::Quaterniond Yaw(double yaw_rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
}

// The optical rotation of REP 103: z forward, x right, y down, from a body x-forward frame.
Eigen::Quaterniond OpticalRotation() {
  Eigen::Matrix3d r;
  r << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return Eigen::Quaterniond(r);
}

void ExpectNear(const Eigen::Isometry3d& actual, const Eigen::Isometry3d& expected) {
  EXPECT_LT((actual.matrix() - expected.matrix()).cwiseAbs().maxCoeff(), 1e-12)
      << "actual\n" << actual.matrix() << "\nexpected\n" << expected.matrix();
}

// The ZED2i chain, as the wrapper publishes it on /tf_static at the start of a recording, and
// odom -> base_link on /tf at 10 Hz from 100 s.
std::vector<RawMessage> ZedTfBag(const std::filesystem::path& path) {
  testing::TestBag bag(path);
  tf2_msgs::TFMessage statics;
  statics.transforms.push_back(Stamped("base_link", "zed2i_camera_link", 1 * kSecond,
                                       {0.1, 0.0, 0.3}, Yaw(0.05)));
  statics.transforms.push_back(Stamped("zed2i_camera_link", "zed2i_left_camera_frame",
                                       1 * kSecond, {0.0, 0.06, 0.0}, Yaw(0.0)));
  statics.transforms.push_back(Stamped("/zed2i_left_camera_frame",
                                       "/zed2i_left_camera_optical_frame", 1 * kSecond,
                                       {0.0, 0.0, 0.0}, OpticalRotation()));
  bag.Write("/tf_static", 1 * kSecond, statics);
  for (int k = 0; k <= 20; ++k) {
    tf2_msgs::TFMessage odom;
    odom.transforms.push_back(Stamped("odom", "base_link", 100 * kSecond + k * kSecond / 10,
                                      {0.2 * k, 0.0, 0.0}, Yaw(0.1 * k)));
    bag.Write("/tf", 100 * kSecond + k * kSecond / 10, odom);
  }
  return bag.ReadAll();
}

TfTree FeedTree(const std::vector<RawMessage>& messages, const TfTreeOptions& options = {}) {
  TfTree tree(options);
  for (const RawMessage& message : messages) {
    auto added = tree.AddMessage(message, message.topic == "/tf_static");
    EXPECT_TRUE(added.ok()) << added.message();
  }
  return tree;
}

TEST(TfTree, StaticChainComposesAtAnyTime) {
  TempDir dir;
  const TfTree tree = FeedTree(ZedTfBag(dir / "tf.bag"));
  // X_BC = X_B,link * X_link,left * X_left,optical, whatever time the replay starts at.
  const Eigen::Isometry3d expected = Pose({0.1, 0.0, 0.3}, Yaw(0.05)) *
                                     Pose({0.0, 0.06, 0.0}, Yaw(0.0)) *
                                     Pose({0.0, 0.0, 0.0}, OpticalRotation());
  for (TimeNs t : {TimeNs{0}, 101 * kSecond, 5000 * kSecond}) {
    const auto X_BC = tree.Lookup("base_link", "zed2i_left_camera_optical_frame", t);
    ASSERT_TRUE(X_BC.ok()) << X_BC.message();
    ExpectNear(X_BC.value(), expected);
  }
  // The other direction is the inverse; a frame in itself is the identity.
  const auto X_CB = tree.Lookup("zed2i_left_camera_optical_frame", "/base_link", 101 * kSecond);
  ASSERT_TRUE(X_CB.ok()) << X_CB.message();
  ExpectNear(X_CB.value(), expected.inverse());
  ExpectNear(tree.Lookup("odom", "odom", 0).value(), Eigen::Isometry3d::Identity());
}

TEST(TfTree, DynamicEdgesInterpolateBetweenSamples) {
  TempDir dir;
  const TfTree tree = FeedTree(ZedTfBag(dir / "tf.bag"));
  // At 100.225 s, a quarter of the way from sample 2 to 3: x = 0.45 m, yaw = 0.225 rad.
  const auto X_WB = tree.Lookup("odom", "base_link", 100 * kSecond + 225000000);
  ASSERT_TRUE(X_WB.ok()) << X_WB.message();
  ExpectNear(X_WB.value(), Pose({0.45, 0.0, 0.0}, Yaw(0.225)));
  // Through static and dynamic edges at once: the camera in odom at a sample time.
  const auto X_WC = tree.Lookup("odom", "zed2i_camera_link", 101 * kSecond);
  ASSERT_TRUE(X_WC.ok()) << X_WC.message();
  ExpectNear(X_WC.value(), Pose({2.0, 0.0, 0.0}, Yaw(1.0)) * Pose({0.1, 0.0, 0.3}, Yaw(0.05)));
}

TEST(TfTree, FailedLookupsNameTheFramesAndTimes) {
  TempDir dir;
  const TfTree tree = FeedTree(ZedTfBag(dir / "tf.bag"));
  const std::string frames =
      "the tf tree has frames base_link, odom, zed2i_camera_link, zed2i_left_camera_frame, "
      "zed2i_left_camera_optical_frame";
  auto result = tree.Lookup("base_link", "camera_depth_optical_frame", 101 * kSecond);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.message(),
            "tf base_link -> camera_depth_optical_frame at 101.000000000 s: frame "
            "'camera_depth_optical_frame' is unknown; " + frames);
  result = tree.Lookup("odom", "base_link", 99 * kSecond);
  EXPECT_EQ(result.message(),
            "tf odom -> base_link at 99.000000000 s: edge odom -> base_link has samples from "
            "100.000000000 to 102.000000000 s, none at 99.000000000 s");
  EXPECT_EQ(TfTree().Lookup("base_link", "camera", 0).message(),
            "tf base_link -> camera at 0.000000000 s: frame 'base_link' is unknown; the tf tree "
            "is empty");

  TfTree split;
  split.Add(FrameTransform{0, "map", "odom", Eigen::Isometry3d::Identity()}, true);
  split.Add(FrameTransform{0, "base_link", "laser", Eigen::Isometry3d::Identity()}, true);
  EXPECT_EQ(split.Lookup("map", "laser", 0).message(),
            "tf map -> laser at 0.000000000 s: the frames are not connected (roots map and "
            "base_link); the tf tree has frames base_link, laser, map, odom");
}

TEST(TfTree, HistoryIsBoundedAndExtrapolationConfigurable) {
  TempDir dir;
  const std::vector<RawMessage> messages = ZedTfBag(dir / "tf.bag");
  TfTreeOptions options;
  options.history_s = 0.5;
  options.max_extrapolation_s = 0.2;
  const TfTree tree = FeedTree(messages, options);
  // Only samples from 101.5 s to 102 s are kept.
  EXPECT_EQ(tree.Lookup("odom", "base_link", 101 * kSecond).message(),
            "tf odom -> base_link at 101.000000000 s: edge odom -> base_link has samples from "
            "101.500000000 to 102.000000000 s, none at 101.000000000 s");
  // Within 0.2 s past the last sample, the last sample holds.
  const auto held = tree.Lookup("odom", "base_link", 102 * kSecond + kSecond / 10);
  ASSERT_TRUE(held.ok()) << held.message();
  ExpectNear(held.value(), Pose({4.0, 0.0, 0.0}, Yaw(2.0)));
  try {
    TfTree bad(TfTreeOptions{0.0, 0.0});
    FAIL() << "expected a config error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "tf history_s = 0.000000, expected a value > 0 s");
  }
}

TEST(TfTree, ReparentingAFrameReplacesItsEdge) {
  TfTree tree;
  tree.Add(FrameTransform{0, "base_link", "camera", Pose({1, 0, 0}, Yaw(0))}, true);
  tree.Add(FrameTransform{0, "mount", "camera", Pose({0, 2, 0}, Yaw(0))}, true);
  tree.Add(FrameTransform{0, "base_link", "mount", Pose({0, 0, 3}, Yaw(0))}, true);
  const auto X = tree.Lookup("base_link", "camera", 0);
  ASSERT_TRUE(X.ok()) << X.message();
  ExpectNear(X.value(), Pose({0, 2, 3}, Yaw(0)));
}

TEST(TfTree, StaticEdgeRepublishedOnTfStaysStatic) {
  TfTree tree;
  tree.Add(FrameTransform{kSecond, "base_link", "camera", Pose({0.1, 0, 0.3}, Yaw(0))}, true);
  // The same edge on /tf at 5 s: still valid at every time (tf2), with the newer value.
  tree.Add(FrameTransform{5 * kSecond, "base_link", "camera", Pose({0.1, 0.06, 0.35}, Yaw(0))}, false);
  for (TimeNs t : {TimeNs{0}, 5 * kSecond, 500 * kSecond}) {
    const auto X = tree.Lookup("base_link", "camera", t);
    ASSERT_TRUE(X.ok()) << X.message();
    ExpectNear(X.value(), Pose({0.1, 0.06, 0.35}, Yaw(0)));
  }
}

TEST(TfTree, InvalidTransformsAreDroppedOneByOne) {
  TempDir dir;
  testing::TestBag bag(dir / "bad.bag");
  // A zero quaternion and a self-parented frame between two good transforms.
  tf2_msgs::TFMessage mixed;
  mixed.transforms.push_back(Stamped("base_link", "mount", kSecond, {0, 0, 0.3}, Yaw(0)));
  mixed.transforms.push_back(
      Stamped("base_link", "imu", kSecond, {0, 0, 0}, Eigen::Quaterniond(0, 0, 0, 0)));
  mixed.transforms.push_back(Stamped("camera", "camera", kSecond, {0, 0, 0}, Yaw(0)));
  mixed.transforms.push_back(Stamped("mount", "camera", kSecond, {0.1, 0, 0}, Yaw(0)));
  bag.Write("/tf", 3 * kSecond, mixed);
  // On a topic of its own: rosbag files a second type on one topic under the first connection.
  std_msgs::String text;
  bag.Write("/tf_text", 5 * kSecond, text);
  const std::vector<RawMessage> messages = bag.ReadAll();
  TfTree tree;
  std::vector<std::string> dropped;
  const auto added = tree.AddMessage(messages[0], false, &dropped);
  ASSERT_TRUE(added.ok()) << added.message();
  EXPECT_EQ(added.value(), 2);
  EXPECT_EQ(dropped, (std::vector<std::string>{
                         "/tf at 3.000000000 s: transform 1 (base_link -> imu): orientation quaternion "
                         "(x 0.000000, y 0.000000, z 0.000000, w 0.000000) has norm 0.000000, expected 1",
                         "/tf at 3.000000000 s: transform 2 (camera -> camera) names the same frame as "
                         "parent and child"}));
  const auto X = tree.Lookup("base_link", "camera", kSecond);
  ASSERT_TRUE(X.ok()) << X.message();
  ExpectNear(X.value(), Pose({0.1, 0, 0.3}, Yaw(0)));
  EXPECT_EQ(tree.AddMessage(messages[1], false).message(),
            "/tf_text at 5.000000000 s: type std_msgs/String, expected tf2_msgs/TFMessage");
}

}  // namespace
}  // namespace pccbf::replay
