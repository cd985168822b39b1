#include "replay/decode_camera_info.hpp"

#include <gtest/gtest.h>

#include <sensor_msgs/CameraInfo.h>

#include "replay/tf_tree.hpp"
#include "tests/replay/decode_test_bags.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::replay {
namespace {

using testing::RoundTrip;
using testing::TempDir;

constexpr char kTopic[] = "/zed2i/zed_node/depth/camera_info";
constexpr TimeNs kReceiveNs = 3500000000;

// The ZED2i depth camera at 640x360, as the wrapper publishes it (rectified: D all zero).
sensor_msgs::CameraInfo ZedInfo() {
  sensor_msgs::CameraInfo info;
  info.header.stamp.fromNSec(3499000000);
  info.header.frame_id = "zed2i_left_camera_optical_frame";
  info.width = 640;
  info.height = 360;
  info.distortion_model = "plumb_bob";
  info.D = {0.0, -0.01, 0.002, 0.0, 0.0};
  info.K = {262.5, 0.0, 321.25, 0.0, 263.75, 181.5, 0.0, 0.0, 1.0};
  return info;
}

TEST(DecodeCameraInfo, ReadsSizeKAndDistortion) {
  TempDir dir;
  const auto result = DecodeCameraInfo(RoundTrip(dir / "c.bag", kTopic, kReceiveNs, ZedInfo()));
  ASSERT_TRUE(result.ok()) << result.message();
  const CameraInfoSample& sample = result.value();
  EXPECT_EQ(sample.stamp_ns, 3499000000);
  EXPECT_EQ(sample.frame_id, "zed2i_left_camera_optical_frame");
  EXPECT_EQ(sample.intrinsics.width_px, 640);
  EXPECT_EQ(sample.intrinsics.height_px, 360);
  EXPECT_EQ(sample.intrinsics.fx_px, 262.5);
  EXPECT_EQ(sample.intrinsics.fy_px, 263.75);
  EXPECT_EQ(sample.intrinsics.cx_px, 321.25);
  EXPECT_EQ(sample.intrinsics.cy_px, 181.5);
  EXPECT_EQ(sample.intrinsics.distortion_model, "plumb_bob");
  EXPECT_EQ(sample.intrinsics.distortion, (std::vector<double>{0.0, -0.01, 0.002, 0.0, 0.0}));
}

TEST(DecodeCameraInfo, RejectsUncalibratedAndOddSizes) {
  TempDir dir;
  sensor_msgs::CameraInfo zero_k = ZedInfo();
  zero_k.K.fill(0.0);
  auto result = DecodeCameraInfo(RoundTrip(dir / "a.bag", kTopic, kReceiveNs, zero_k));
  EXPECT_EQ(result.failure(), DecodeFailure::kInvalid);
  EXPECT_EQ(result.message(),
            std::string(kTopic) +
                " at 3.500000000 s: K is all zero (an uncalibrated camera), expected fx > 0 and "
                "fy > 0");
  sensor_msgs::CameraInfo negative = ZedInfo();
  negative.K[4] = -1.0;
  result = DecodeCameraInfo(RoundTrip(dir / "b.bag", kTopic, kReceiveNs, negative));
  EXPECT_EQ(result.message(), std::string(kTopic) +
                                  " at 3.500000000 s: K has fx = 262.500000 px and fy = "
                                  "-1.000000 px, expected both > 0");
  sensor_msgs::CameraInfo no_size = ZedInfo();
  no_size.height = 0;
  result = DecodeCameraInfo(RoundTrip(dir / "c.bag", kTopic, kReceiveNs, no_size));
  EXPECT_EQ(result.message(), std::string(kTopic) +
                                  " at 3.500000000 s: image size 640x0 px is out of range (1 "
                                  "to 16384 per side)");
}

TEST(ChooseCameraModel, PrefersTheBagAndWarnsOnEachFallback) {
  CameraIntrinsics configured;
  configured.width_px = 640;
  configured.height_px = 360;
  configured.fx_px = 241.25;
  configured.fy_px = 242.5;
  Eigen::Isometry3d configured_X_BC = Eigen::Isometry3d::Identity();
  configured_X_BC.translation() = Eigen::Vector3d(0.0, 0.0, 0.3);

  CameraInfoSample recorded;
  recorded.intrinsics.fx_px = 262.5;
  Eigen::Isometry3d X_BC = Eigen::Isometry3d::Identity();
  X_BC.translation() = Eigen::Vector3d(0.12, 0.06, 0.25);
  TfTree tf;
  tf.Add(FrameTransform{0, "base_link", "optical", X_BC}, true);

  const CameraModelChoice from_bag =
      ChooseCameraModel(&recorded, configured, tf, "base_link", "optical", 5, configured_X_BC, kTopic);
  EXPECT_TRUE(from_bag.warnings.empty());
  EXPECT_TRUE(from_bag.intrinsics_from_camera_info);
  EXPECT_TRUE(from_bag.model.extrinsic_from_tf);
  EXPECT_EQ(from_bag.model.intrinsics.fx_px, 262.5);
  EXPECT_EQ(from_bag.model.frame_id, "optical");
  EXPECT_TRUE(from_bag.model.X_BC.isApprox(X_BC));

  const CameraModelChoice from_config = ChooseCameraModel(
      nullptr, configured, TfTree(), "base_link", "optical", 5, configured_X_BC, kTopic);
  EXPECT_FALSE(from_config.intrinsics_from_camera_info);
  EXPECT_FALSE(from_config.model.extrinsic_from_tf);
  EXPECT_EQ(from_config.model.intrinsics.fx_px, 241.25);
  EXPECT_TRUE(from_config.model.X_BC.isApprox(configured_X_BC));
  ASSERT_EQ(from_config.warnings.size(), 2u);
  EXPECT_EQ(from_config.warnings[0],
            "no camera_info on /zed2i/zed_node/depth/camera_info: using the configured "
            "intrinsics (fx 241.250000 px, fy 242.500000 px)");
  EXPECT_EQ(from_config.warnings[1],
            "no camera extrinsic in the bag (tf base_link -> optical at 0.000000005 s: frame "
            "'base_link' is unknown; the tf tree is empty): using the configured X_BC");
}

}  // namespace
}  // namespace pccbf::replay
