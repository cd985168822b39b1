#include "replay/bag_info.hpp"

#include "replay/bag_file.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "tests/replay/info_test_bags.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::replay {
namespace {

using pccbf::testing::FixtureBag;
using pccbf::testing::TempDir;
using pccbf::testing::ZedBagOptions;

BagInfo ReadOk(const std::string& path) {
  BagInfo info;
  const Status status = ReadBagInfo(path, &info);
  EXPECT_TRUE(status.ok()) << status.message();
  return info;
}

// The numbers below are what `rosbag info --yaml example.bag` prints.
TEST(ReadBagInfo, ExampleBagMatchesRosbagInfo) {
  const BagInfo info = ReadOk(FixtureBag("example.bag"));
  EXPECT_EQ(info.version, "2.0");
  EXPECT_TRUE(info.has_records);
  EXPECT_EQ(info.size_bytes, 868400u);
  EXPECT_EQ(info.num_messages, 8647u);
  EXPECT_NEAR(info.duration_s, 21.700086, 1e-6);
  EXPECT_NEAR(static_cast<double>(info.start_ns) * 1e-9, 1396293887.844784, 1e-6);
  EXPECT_EQ(info.compression, "none");
  EXPECT_EQ(info.num_chunks, 1u);
  ASSERT_EQ(info.types.size(), 6u);
  EXPECT_EQ(info.types[0].datatype, "geometry_msgs/Twist");
  EXPECT_EQ(info.types[0].md5sum, "9f195f881246fdfa2798d1d3eebca84a");
  EXPECT_EQ(info.types[5].datatype, "turtlesim/Pose");
  ASSERT_EQ(info.topics.size(), 9u);
  const TopicInfo* rosout = info.topic("/rosout");
  ASSERT_NE(rosout, nullptr);
  EXPECT_EQ(rosout->num_messages, 10u);
  EXPECT_EQ(rosout->num_connections, 3);
  EXPECT_EQ(info.topic("/tf")->num_connections, 2);
  EXPECT_EQ(info.topic("/turtle1/color_sensor")->num_messages, 1351u);
  // One message: no rate. Many: (count - 1) / span.
  EXPECT_EQ(info.topic("/tf_static")->rate_hz, 0.0);
  const TopicInfo* pose = info.topic("/turtle1/pose");
  EXPECT_NEAR(pose->rate_hz, 1343.0 / (static_cast<double>(pose->last_ns - pose->first_ns) * 1e-9), 1e-9);
  EXPECT_NEAR(pose->rate_hz, 62.5, 0.5);
}

TEST(ReadBagInfo, CompressionFiguresAreThoseOfTheChunkHeaders) {
  const BagInfo lz4 = ReadOk(FixtureBag("example-lz4.bag"));
  EXPECT_EQ(lz4.compression, "lz4");
  EXPECT_EQ(lz4.uncompressed_bytes, 743449u);
  EXPECT_EQ(lz4.compressed_bytes, 216940u);
  ASSERT_EQ(lz4.compressions.size(), 1u);
  EXPECT_EQ(lz4.compressions[0].num_chunks, 1u);
  EXPECT_EQ(lz4.num_messages, 8647u);
  const BagInfo bz2 = ReadOk(FixtureBag("example-bz2.bag"));
  EXPECT_EQ(bz2.compression, "bz2");
  EXPECT_EQ(bz2.compressed_bytes, 135692u);
}

// Chunks stored out of time order (times 2, 3, 1 s): the span is over all messages. (Python's
// `rosbag info` takes the first and last chunk in file order and prints start 2, end 1.)
TEST(ReadBagInfo, UnsortedChunksGiveTheTrueSpan) {
  const BagInfo info = ReadOk(FixtureBag("example-unsorted-chunks.bag"));
  EXPECT_EQ(info.num_messages, 3u);
  EXPECT_EQ(info.start_ns, 1000000000);
  EXPECT_EQ(info.end_ns, 3000000000);
  EXPECT_DOUBLE_EQ(info.duration_s, 2.0);
  EXPECT_EQ(info.num_chunks, 3u);
  ASSERT_EQ(info.topics.size(), 1u);
  EXPECT_EQ(info.topics[0].name, "foo");
}

TEST(ReadBagInfo, NoMessagesBagIsValidAndEmpty) {
  const BagInfo info = ReadOk(FixtureBag("no-messages.bag"));
  EXPECT_FALSE(info.has_records);
  EXPECT_EQ(info.num_messages, 0u);
  EXPECT_TRUE(info.topics.empty());
  EXPECT_EQ(info.compression, "none");
}

TEST(ReadBagInfo, BrokenFilesReturnTheCheckStatus) {
  BagInfo info;
  EXPECT_EQ(ReadBagInfo(FixtureBag("empty-file.bag"), &info).code(), StatusCode::kEmpty);
  EXPECT_EQ(ReadBagInfo(FixtureBag("asci-file.txt"), &info).code(), StatusCode::kNotABag);
}

// Damaged bytes in the index section and the chunk headers (where rosbag trusts the file most)
// give a Status or a reading, never a crash. The RNG is local and seeded.
TEST(ReadBagInfo, DamagedIndexesNeverCrash) {
  TempDir dir;
  const std::string original = pccbf::testing::ReadBytes(FixtureBag("example-lz4.bag"));
  BagFileCheck check;
  ASSERT_TRUE(CheckBagFile(FixtureBag("example-lz4.bag"), &check).ok());
  std::mt19937 rng(20261213);
  std::uniform_int_distribution<std::size_t> in_index(check.index_pos_bytes - 200, original.size() - 1);
  std::uniform_int_distribution<int> byte(0, 255);
  int rejected = 0;
  for (int trial = 0; trial < 120; ++trial) {
    std::string damaged = original;
    for (int k = 0; k < 3; ++k) damaged[in_index(rng)] = static_cast<char>(byte(rng));
    pccbf::testing::WriteBytes(dir / "damaged.bag", damaged);
    BagInfo info;
    const Status status = ReadBagInfo((dir / "damaged.bag").string(), &info);
    if (!status.ok()) {
      ++rejected;
      EXPECT_EQ(status.message().find((dir / "damaged.bag").string() + ": "), 0u);
    }
  }
  EXPECT_GT(rejected, 30);
}

TEST(ReadBagInfo, ImageTopicsTellEncodingAndSizeFromTheFirstMessage) {
  TempDir dir;
  ZedBagOptions options;
  options.compressed_color = true;
  pccbf::testing::WriteZedBag(dir / "zed.bag", options);
  const BagInfo info = ReadOk((dir / "zed.bag").string());
  const TopicInfo* depth = info.topic("/zed2i/zed_node/depth/depth_registered");
  ASSERT_NE(depth, nullptr);
  EXPECT_EQ(depth->encoding, "32FC1");
  EXPECT_EQ(depth->width_px, 64);
  EXPECT_EQ(depth->height_px, 36);
  EXPECT_EQ(depth->num_messages, 6u);
  // Six frames 66666667 ns apart: 5 / (5 * 0.066666667 s) = 14.9999999 Hz.
  EXPECT_NEAR(depth->rate_hz, 15.0, 1e-5);
  const TopicInfo* color = info.topic("/zed2i/zed_node/rgb/image_rect_color");
  ASSERT_NE(color, nullptr);
  EXPECT_EQ(color->encoding, "bgra8");
  const TopicInfo* jpeg = info.topic("/zed2i/zed_node/rgb/image_rect_color/compressed");
  ASSERT_NE(jpeg, nullptr);
  EXPECT_EQ(jpeg->encoding, "jpeg");
  EXPECT_EQ(jpeg->width_px, 64);
  EXPECT_EQ(jpeg->height_px, 36);
  const TopicInfo* camera_info = info.topic("/zed2i/zed_node/rgb/camera_info");
  ASSERT_NE(camera_info, nullptr);
  EXPECT_EQ(camera_info->encoding, "plumb_bob");
  EXPECT_EQ(camera_info->width_px, 64);
  const TopicInfo* odom = info.topic("/zed2i/zed_node/odom");
  ASSERT_NE(odom, nullptr);
  EXPECT_TRUE(odom->encoding.empty());
  EXPECT_EQ(odom->width_px, 0);
  EXPECT_NEAR(odom->rate_hz, 30.0, 1e-4);
}

TEST(ReadBagInfo, CompressedDepthSizeComesFromThePngAfterItsHeader) {
  TempDir dir;
  ZedBagOptions options;
  options.compressed_depth = true;
  options.width_px = 48;
  options.height_px = 27;
  pccbf::testing::WriteZedBag(dir / "zed.bag", options);
  const BagInfo info = ReadOk((dir / "zed.bag").string());
  const TopicInfo* depth = info.topic("/zed2i/zed_node/depth/depth_registered/compressedDepth");
  ASSERT_NE(depth, nullptr);
  EXPECT_EQ(depth->encoding, "32FC1; compressedDepth png");
  EXPECT_EQ(depth->width_px, 48);
  EXPECT_EQ(depth->height_px, 27);
}

}  // namespace
}  // namespace pccbf::replay
