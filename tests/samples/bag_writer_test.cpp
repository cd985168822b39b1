#include "samples/bag_writer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "replay/bag_reader.hpp"
#include "replay/decode_color.hpp"
#include "replay/decode_depth.hpp"
#include "replay/decode_detections.hpp"
#include "replay/decode_pose.hpp"
#include "tests/samples/read_topic.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::samples {
namespace {

using testing::ReadTopic;

constexpr TimeNs kStampNs = 1700000003250000000LL;

// A 7 x 5 depth image with a NaN and distinct values.
DepthFrame SmallDepth() {
  DepthFrame depth;
  depth.stamp_ns = kStampNs;
  depth.width_px = 7;
  depth.height_px = 5;
  depth.frame_id = "zed2i_left_camera_optical_frame";
  for (int i = 0; i < 35; ++i) depth.depth_m.push_back(0.5f + 0.25f * static_cast<float>(i));
  depth.depth_m[8] = std::numeric_limits<float>::quiet_NaN();
  return depth;
}

ColorFrame SmallColor() {
  ColorFrame color;
  color.stamp_ns = kStampNs;
  color.width_px = 7;
  color.height_px = 5;
  color.frame_id = "zed2i_left_camera_optical_frame";
  for (int i = 0; i < 35; ++i) {
    color.bgr.push_back(static_cast<std::uint8_t>(i));
    color.bgr.push_back(static_cast<std::uint8_t>(100 + i));
    color.bgr.push_back(static_cast<std::uint8_t>(200 + i));
  }
  return color;
}

TEST(BagWriter, RawImagesDecodeBackExactly) {
  testing::TempDir dir;
  const std::string path = (dir / "raw.bag").string();
  {
    BagWriter writer(path, BagWriterOptions{});
    writer.WriteDepth(SmallDepth(), kStampNs + 9000000);
    writer.WriteColor(SmallColor(), kStampNs + 11000000);
    EXPECT_EQ(writer.num_messages(), 2);
  }
  const auto depth_messages = ReadTopic(path, BagTopics::kDepth);
  ASSERT_EQ(depth_messages.size(), 1u);
  EXPECT_EQ(depth_messages[0].receive_ns, kStampNs + 9000000);
  const auto depth = replay::DecodeDepth(depth_messages[0]);
  ASSERT_TRUE(depth.ok()) << depth.message();
  EXPECT_EQ(depth.value().stamp_ns, kStampNs);
  EXPECT_EQ(depth.value().frame_id, "zed2i_left_camera_optical_frame");
  EXPECT_FLOAT_EQ(depth.value().at(3, 2), 0.5f + 0.25f * 17);
  EXPECT_TRUE(std::isnan(depth.value().at(1, 1)));

  const auto color_messages = ReadTopic(path, BagTopics::kColor);
  ASSERT_EQ(color_messages.size(), 1u);
  const auto color = replay::DecodeColor(color_messages[0]);
  ASSERT_TRUE(color.ok()) << color.message();
  EXPECT_EQ(color.value().bgr, SmallColor().bgr);  // bgra8 -> BGR loses nothing.
}

TEST(BagWriter, HeaderSeqCountsPerTopicAsEachPublisherKeepsItsOwn) {
  testing::TempDir dir;
  const std::string path = (dir / "seq.bag").string();
  {
    BagWriter writer(path, BagWriterOptions{});
    writer.WriteDepth(SmallDepth(), kStampNs + 1);
    writer.WriteColor(SmallColor(), kStampNs + 2);
    writer.WriteColor(SmallColor(), kStampNs + 3);
    writer.WriteDepth(SmallDepth(), kStampNs + 4);
  }
  // A message that starts with a std_msgs/Header starts with its uint32 seq.
  const auto seqs = [&](const std::string& topic) {
    std::vector<std::uint32_t> out;
    for (const replay::RawMessage& message : ReadTopic(path, topic)) {
      std::uint32_t seq = 0;
      std::memcpy(&seq, message.bytes.data(), sizeof seq);
      out.push_back(seq);
    }
    return out;
  };
  EXPECT_EQ(seqs(BagTopics::kDepth), (std::vector<std::uint32_t>{0, 1}));
  EXPECT_EQ(seqs(BagTopics::kColor), (std::vector<std::uint32_t>{0, 1}));
}

TEST(BagWriter, CompressedImagesUseTheCompressedTopics) {
  testing::TempDir dir;
  const std::string path = (dir / "compressed.bag").string();
  BagWriterOptions options;
  options.compressed = true;
  {
    BagWriter writer(path, options);
    writer.WriteDepth(SmallDepth(), kStampNs + 9000000);
    writer.WriteColor(SmallColor(), kStampNs + 11000000);
  }
  EXPECT_TRUE(ReadTopic(path, BagTopics::kDepth).empty());
  const auto depth_messages = ReadTopic(path, BagTopics::kDepthCompressed);
  ASSERT_EQ(depth_messages.size(), 1u);
  const auto depth = replay::DecodeDepth(depth_messages[0]);
  ASSERT_TRUE(depth.ok()) << depth.message();
  // Inverse-depth quantisation: step d^2 / A, A = 100 * 101; under 1 cm below 9 m.
  EXPECT_NEAR(depth.value().at(3, 2), 0.5f + 0.25f * 17, 0.01);
  EXPECT_TRUE(std::isnan(depth.value().at(1, 1)));
  const auto color_messages = ReadTopic(path, BagTopics::kColorCompressed);
  ASSERT_EQ(color_messages.size(), 1u);
  const auto color = replay::DecodeColor(color_messages[0]);
  ASSERT_TRUE(color.ok()) << color.message();
  EXPECT_EQ(color.value().width_px, 7);
}

TEST(BagWriter, DetectionsReadBackThroughTheReplayDecoder) {
  testing::TempDir dir;
  const std::string path = (dir / "detections.bag").string();
  Detections2D detections;
  detections.stamp_ns = kStampNs;
  detections.boxes.push_back(Detection2D{101.5, 40.25, 30.0, 88.0, 0.875, 0});
  detections.boxes.push_back(Detection2D{0.0, 10.0, 12.0, 20.0, 0.55, 0});
  {
    BagWriter writer(path, BagWriterOptions{});
    writer.WriteDetections(detections, "zed2i_left_camera_optical_frame", kStampNs + 30000000);
    writer.WriteDetections(Detections2D{kStampNs + 66666667, {}}, "cam", kStampNs + 96666667);
  }
  const auto messages = ReadTopic(path, BagTopics::kDetections);
  ASSERT_EQ(messages.size(), 2u);
  EXPECT_EQ(messages[0].type->datatype, "vision_msgs/Detection2DArray");
  EXPECT_EQ(messages[0].type->md5sum, "402071f61477de256df9f1aa45e6e4c8");
  // The decoder checks the MD5 against the stored definition and reads bbox.center as the
  // box centre (the vision_msgs meaning).
  replay::DetectionDecoder decoder;
  const auto first = decoder.Decode(messages[0]);
  ASSERT_TRUE(first.ok()) << first.message();
  EXPECT_EQ(first.value().stamp_ns, kStampNs);
  ASSERT_EQ(first.value().boxes.size(), 2u);
  EXPECT_DOUBLE_EQ(first.value().boxes[0].x_min_px, 101.5);
  EXPECT_DOUBLE_EQ(first.value().boxes[0].y_min_px, 40.25);
  EXPECT_DOUBLE_EQ(first.value().boxes[0].width_px, 30.0);
  EXPECT_DOUBLE_EQ(first.value().boxes[0].height_px, 88.0);
  EXPECT_DOUBLE_EQ(first.value().boxes[0].score, 0.875);
  EXPECT_EQ(first.value().boxes[0].class_id, 0);
  const auto second = decoder.Decode(messages[1]);
  ASSERT_TRUE(second.ok()) << second.message();
  EXPECT_TRUE(second.value().boxes.empty());
}

TEST(BagWriter, OdometryHasTheTwistInTheBase) {
  testing::TempDir dir;
  const std::string path = (dir / "odom.bag").string();
  OdometrySample odometry;
  odometry.stamp_ns = kStampNs;
  odometry.X_WB.translation() = Eigen::Vector3d(1.25, -0.5, 0.0);
  odometry.X_WB.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  odometry.v_B_mps.x() = 0.3;
  odometry.w_B_radps.z() = -0.4;
  {
    BagWriter writer(path, BagWriterOptions{});
    writer.WriteOdometry(odometry, kStampNs + 2000000);
  }
  const auto messages = ReadTopic(path, BagTopics::kOdom);
  ASSERT_EQ(messages.size(), 1u);
  const auto decoded = replay::DecodePose(messages[0]);
  ASSERT_TRUE(decoded.ok()) << decoded.message();
  EXPECT_TRUE(decoded.value().X_WB.isApprox(odometry.X_WB, 1e-12));
  EXPECT_DOUBLE_EQ(decoded.value().v_B_mps.x(), 0.3);
  EXPECT_DOUBLE_EQ(decoded.value().w_B_radps.z(), -0.4);
  EXPECT_EQ(ReadTopic(path, BagTopics::kPose).size(), 1u);
}

TEST(BagWriter, UnwritablePathNamesIt) {
  try {
    BagWriter writer("/nonexistent-folder/x.bag", BagWriterOptions{});
    FAIL() << "bag created in a missing folder";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent-folder/x.bag: cannot create the bag", 0), 0u)
        << e.what();
  }
}

}  // namespace
}  // namespace pccbf::samples
