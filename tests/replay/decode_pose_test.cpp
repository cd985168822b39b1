#include "replay/decode_pose.hpp"

#include <gtest/gtest.h>

#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/Image.h>

#include "common/error.hpp"
#include "tests/replay/decode_test_bags.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::replay {
namespace {

using testing::RoundTrip;
using testing::TempDir;

constexpr char kTopic[] = "/zed2i/zed_node/odom";
constexpr TimeNs kReceiveNs = 42000000007;

template <typename Pose>
void SetPose(double x, double y, double z, double yaw_rad, Pose* pose) {
  pose->position.x = x;
  pose->position.y = y;
  pose->position.z = z;
  pose->orientation.z = std::sin(yaw_rad / 2);
  pose->orientation.w = std::cos(yaw_rad / 2);
}

TEST(DecodePose, OdometryGivesPoseAndBodyTwist) {
  nav_msgs::Odometry odom;
  odom.header.stamp.fromNSec(41999000000);
  odom.header.frame_id = "odom";
  odom.child_frame_id = "base_link";
  SetPose(1.25, -0.5, 0.0, 0.75, &odom.pose.pose);
  odom.twist.twist.linear.x = 0.3;
  odom.twist.twist.linear.y = 0.01;
  odom.twist.twist.angular.z = -0.4;
  TempDir dir;
  const auto result = DecodePose(RoundTrip(dir / "o.bag", kTopic, kReceiveNs, odom));
  ASSERT_TRUE(result.ok()) << result.message();
  const OdometrySample& sample = result.value();
  EXPECT_EQ(sample.stamp_ns, 41999000000);
  EXPECT_TRUE(sample.has_twist);
  EXPECT_TRUE(sample.X_WB.translation().isApprox(Eigen::Vector3d(1.25, -0.5, 0.0)));
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.75, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_LT((sample.X_WB.linear() - R).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(sample.v_B_mps, Eigen::Vector3d(0.3, 0.01, 0.0));
  EXPECT_EQ(sample.w_B_radps, Eigen::Vector3d(0.0, 0.0, -0.4));
}

TEST(DecodePose, PoseStampedHasNoTwist) {
  geometry_msgs::PoseStamped pose;
  pose.header.stamp.fromNSec(41999000001);
  SetPose(-3.0, 2.0, 0.1, -2.5, &pose.pose);
  TempDir dir;
  const auto result = DecodePose(RoundTrip(dir / "p.bag", "/zed2i/zed_node/pose", kReceiveNs, pose));
  ASSERT_TRUE(result.ok()) << result.message();
  EXPECT_EQ(result.value().stamp_ns, 41999000001);
  EXPECT_FALSE(result.value().has_twist);
  EXPECT_TRUE(result.value().v_B_mps.isZero());
  EXPECT_TRUE(result.value().X_WB.translation().isApprox(Eigen::Vector3d(-3.0, 2.0, 0.1)));
  const Eigen::Matrix3d R = Eigen::AngleAxisd(-2.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_LT((result.value().X_WB.linear() - R).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(DecodePose, BadPosesAndTypesAreRejected) {
  TempDir dir;
  nav_msgs::Odometry zero_rotation;  // All-zero quaternion, as an uninitialised publisher sends.
  auto result = DecodePose(RoundTrip(dir / "a.bag", kTopic, kReceiveNs, zero_rotation));
  EXPECT_EQ(result.failure(), DecodeFailure::kInvalid);
  EXPECT_EQ(result.message(),
            "/zed2i/zed_node/odom at 42.000000007 s: orientation quaternion (x 0.000000, y "
            "0.000000, z 0.000000, w 0.000000) has norm 0.000000, expected 1");
  nav_msgs::Odometry nan_twist;
  nan_twist.pose.pose.orientation.w = 1.0;
  nan_twist.twist.twist.angular.z = std::nan("");
  result = DecodePose(RoundTrip(dir / "b.bag", kTopic, kReceiveNs, nan_twist));
  EXPECT_EQ(result.message(), "/zed2i/zed_node/odom at 42.000000007 s: twist is not finite");
  result = DecodePose(RoundTrip(dir / "c.bag", kTopic, kReceiveNs, sensor_msgs::Image()));
  EXPECT_EQ(result.failure(), DecodeFailure::kWrongType);
  EXPECT_EQ(result.message(),
            "/zed2i/zed_node/odom at 42.000000007 s: type sensor_msgs/Image, expected "
            "nav_msgs/Odometry or geometry_msgs/PoseStamped");
}

TEST(DecodePose, NoPoseAtAllStopsTheRun) {
  RequirePoseSamples(3, kTopic);  // Does not throw.
  try {
    RequirePoseSamples(0, "/zed2i/zed_node/odom, /zed2i/zed_node/pose");
    FAIL() << "expected an input error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    EXPECT_EQ(std::string(e.what()),
              "no odometry: /zed2i/zed_node/odom, /zed2i/zed_node/pose hold no usable "
              "nav_msgs/Odometry or geometry_msgs/PoseStamped message; the pipeline needs the "
              "robot pose");
  }
}

}  // namespace
}  // namespace pccbf::replay
