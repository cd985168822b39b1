#include "replay/decode_field_record.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <geometry_msgs/Twist.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Path.h>

#include "tests/replay/decode_test_bags.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::replay {
namespace {

using testing::RoundTrip;
using testing::TempDir;

constexpr TimeNs kReceiveNs = 8100000000;

TEST(DecodeFieldRecord, TwistIsStampedWithItsReceiveTime) {
  geometry_msgs::Twist twist;
  twist.linear.x = 0.275;
  twist.linear.y = 0.5;  // Ignored: a unicycle command.
  twist.angular.z = -0.625;
  TempDir dir;
  const auto result = DecodeVelocityCommand(RoundTrip(dir / "t.bag", "/cmd_vel", kReceiveNs, twist));
  ASSERT_TRUE(result.ok()) << result.message();
  EXPECT_EQ(result.value().stamp_ns, kReceiveNs);
  EXPECT_EQ(result.value().linear_mps, 0.275);
  EXPECT_EQ(result.value().angular_radps, -0.625);

  geometry_msgs::TwistStamped stamped;
  stamped.header.stamp.fromNSec(8099999999);
  stamped.twist.linear.x = 1.5;
  const auto from_stamped =
      DecodeVelocityCommand(RoundTrip(dir / "s.bag", "/cmd_vel", kReceiveNs, stamped));
  ASSERT_TRUE(from_stamped.ok()) << from_stamped.message();
  EXPECT_EQ(from_stamped.value().stamp_ns, 8099999999);
  EXPECT_EQ(from_stamped.value().linear_mps, 1.5);

  twist.angular.z = INFINITY;
  EXPECT_EQ(DecodeVelocityCommand(RoundTrip(dir / "u.bag", "/cmd_vel", kReceiveNs, twist)).message(),
            "/cmd_vel at 8.100000000 s: velocity command is not finite");
  const auto wrong =
      DecodeVelocityCommand(RoundTrip(dir / "v.bag", "/cmd_vel", kReceiveNs, nav_msgs::Path()));
  EXPECT_EQ(wrong.failure(), DecodeFailure::kWrongType);
  EXPECT_EQ(wrong.message(),
            "/cmd_vel at 8.100000000 s: type nav_msgs/Path, expected geometry_msgs/Twist or "
            "geometry_msgs/TwistStamped");
}

geometry_msgs::PoseStamped PathPose(double x, double y, double yaw_rad, bool with_orientation) {
  geometry_msgs::PoseStamped pose;
  pose.pose.position.x = x;
  pose.pose.position.y = y;
  pose.pose.position.z = 0.25;
  if (with_orientation) {
    pose.pose.orientation.z = std::sin(yaw_rad / 2);
    pose.pose.orientation.w = std::cos(yaw_rad / 2);
  }
  return pose;
}

TEST(DecodeFieldRecord, PathKeepsPositionsAndYaw) {
  nav_msgs::Path path;
  path.header.stamp.fromNSec(8000000000);
  path.header.frame_id = "world";
  path.poses = {PathPose(0.0, 0.0, 0.5, true), PathPose(0.1, 0.05, -1.0, true),
                PathPose(0.2, 0.15, 3.0, true)};
  TempDir dir;
  const auto result = DecodePlannedPath(RoundTrip(dir / "p.bag", "/path_predict", kReceiveNs, path));
  ASSERT_TRUE(result.ok()) << result.message();
  EXPECT_EQ(result.value().stamp_ns, 8000000000);
  ASSERT_EQ(result.value().poses.size(), 3u);
  const double yaws[] = {0.5, -1.0, 3.0};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(result.value().poses[i].x_m, path.poses[i].pose.position.x);
    EXPECT_EQ(result.value().poses[i].y_m, path.poses[i].pose.position.y);
    EXPECT_NEAR(result.value().poses[i].yaw_rad, yaws[i], 1e-12);
  }
}

TEST(DecodeFieldRecord, PositionOnlyPathHeadsAlongItself) {
  // Upstream's /path_predict: unstamped, positions only (all-zero quaternions).
  nav_msgs::Path path;
  path.poses = {PathPose(0.0, 0.0, 0, false), PathPose(1.0, 1.0, 0, false),
                PathPose(1.0, 2.0, 0, false)};
  TempDir dir;
  const auto result = DecodePlannedPath(RoundTrip(dir / "p.bag", "/path_predict", kReceiveNs, path));
  ASSERT_TRUE(result.ok()) << result.message();
  EXPECT_EQ(result.value().stamp_ns, kReceiveNs);
  ASSERT_EQ(result.value().poses.size(), 3u);
  EXPECT_NEAR(result.value().poses[0].yaw_rad, M_PI / 4, 1e-12);
  EXPECT_NEAR(result.value().poses[1].yaw_rad, M_PI / 2, 1e-12);
  EXPECT_NEAR(result.value().poses[2].yaw_rad, M_PI / 2, 1e-12);  // Keeps the last step's.

  path.poses[1].pose.position.x = NAN;
  EXPECT_EQ(DecodePlannedPath(RoundTrip(dir / "q.bag", "/path_predict", kReceiveNs, path)).message(),
            "/path_predict at 8.100000000 s: pose 1: position (nan, 1.000000, 0.250000) is not "
            "finite");
}

}  // namespace
}  // namespace pccbf::replay
