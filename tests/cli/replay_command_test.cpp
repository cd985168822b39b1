// `pccbf replay` run as a binary on bags written by the real rosbag library.

#include <gtest/gtest.h>

#include <sensor_msgs/Image.h>

#include <algorithm>
#include <string>
#include <vector>

#include "tests/replay/info_test_bags.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::testing {
namespace {

namespace fs = std::filesystem;

// A ZED2i-like bag plus one colour image on the depth topic, which the replay must skip.
fs::path WriteBagWithABadDepthFrame(const TempDir& dir) {
  const fs::path path = dir / "field.bag";
  ZedBagOptions options;
  options.num_frames = 8;
  options.cmd_vel = true;
  WriteZedBag(path, options);
  rosbag::Bag bag(path.string(), rosbag::bagmode::Append);
  sensor_msgs::Image wrong;
  wrong.header.stamp = ZedFrameTime(options, 3);
  wrong.header.stamp.nsec += 1000;
  wrong.encoding = "bgra8";
  wrong.width = 4;
  wrong.height = 2;
  wrong.step = 16;
  wrong.data.assign(32, 7);
  ros::Time receive = ZedFrameTime(options, 3);
  receive.nsec += 5000;
  bag.write("/zed2i/zed_node/depth/depth_registered", receive, wrong);
  bag.close();
  return path;
}

TEST(ReplayCommand, WritesTheSameTimelineOnEveryRun) {
  TempDir dir;
  const fs::path bag = WriteBagWithABadDepthFrame(dir);
  const ProcessResult first = RunPccbf({"replay", bag.string(), "--out", (dir / "a").string()});
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const ProcessResult second = RunPccbf({"replay", bag.string(), "--out", (dir / "b").string(), "--quiet"});
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_TRUE(second.err.empty()) << second.err;
  const std::string timeline = ReadBytes(dir / "a" / "timeline.csv");
  EXPECT_EQ(timeline, ReadBytes(dir / "b" / "timeline.csv"));

  const std::vector<std::string> rows = SplitLines(timeline);
  ASSERT_GT(rows.size(), 10u);
  EXPECT_EQ(rows[0], "bag_time_ns,event,source,sequence,note");
  // Frame 0 at 100 s: its messages first (by topic), then every stage timer, in stage order.
  EXPECT_EQ(rows[1], "100000000000,message,/cmd_vel,0,");
  const auto first_tick = std::find(rows.begin(), rows.end(), "100000000000,timer,detection,0,");
  ASSERT_NE(first_tick, rows.end());
  EXPECT_EQ(*(first_tick + 7), "100000000000,timer,planner,0,");
  // The colour image on the depth topic is in the timeline, marked as skipped.
  const ros::Time bad_time = ZedFrameTime(ZedBagOptions{}, 3) + ros::Duration(0, 5000);
  EXPECT_NE(std::find(rows.begin(), rows.end(),
                      std::to_string(bad_time.toNSec()) +
                          ",message,/zed2i/zed_node/depth/depth_registered,4,skipped: invalid"),
            rows.end())
      << timeline;
  // The summary counts it and names the topic and time of the bad message.
  EXPECT_NE(first.err.find("/zed2i/zed_node/depth/depth_registered at 100.200005001 s: encoding bgra8 is a "
                           "colour encoding"),
            std::string::npos)
      << first.err;
  EXPECT_NE(first.err.find("1 invalid"), std::string::npos) << first.err;
  EXPECT_NE(first.err.find("extrinsic from tf"), std::string::npos) << first.err;
}

TEST(ReplayCommand, AWindowStartingMidBagKeepsTheTfStaticExtrinsic) {
  TempDir dir;
  const fs::path bag = WriteBagWithABadDepthFrame(dir);
  const ProcessResult result =
      RunPccbf({"replay", bag.string(), "--out", (dir / "out").string(), "--start", "0.2", "--duration", "0.2"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::vector<std::string> rows = SplitLines(ReadBytes(dir / "out" / "timeline.csv"));
  ASSERT_GT(rows.size(), 2u);
  EXPECT_EQ(rows[1], "100200000000,message,/tf_static,0,latched");
  EXPECT_NE(result.err.find("extrinsic from tf"), std::string::npos) << result.err;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const long long time_ns = std::stoll(rows[i].substr(0, rows[i].find(',')));
    EXPECT_GE(time_ns, 100200000000LL);
    EXPECT_LE(time_ns, 100400000000LL);
  }
}

TEST(ReplayCommand, RecordedTimingTicksThePlannerAtTheFieldCommands) {
  TempDir dir;
  const fs::path bag = WriteBagWithABadDepthFrame(dir);
  const ProcessResult result =
      RunPccbf({"replay", bag.string(), "--out", (dir / "out").string(), "--timing", "recorded", "--quiet"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::vector<std::string> rows = SplitLines(ReadBytes(dir / "out" / "timeline.csv"));
  std::vector<std::string> command_times;
  std::vector<std::string> planner_times;
  for (const std::string& row : rows) {
    if (row.find(",message,/cmd_vel,") != std::string::npos) command_times.push_back(row.substr(0, row.find(',')));
    if (row.find(",timer,planner,") != std::string::npos) planner_times.push_back(row.substr(0, row.find(',')));
  }
  EXPECT_FALSE(planner_times.empty());
  EXPECT_EQ(planner_times, command_times);
}

TEST(ReplayCommand, ABagWithoutOdometryIsAnErrorAndWritesNoTimeline) {
  TempDir dir;
  ZedBagOptions options;
  options.odom = false;
  WriteZedBag(dir / "no-odom.bag", options);
  const ProcessResult result = RunPccbf({"replay", (dir / "no-odom.bag").string(), "--out", (dir / "out").string()});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.signal, 0);
  EXPECT_NE(result.err.find("pose"), std::string::npos) << result.err;
  EXPECT_EQ(SplitLines(result.err).size(), 1u) << result.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "timeline.csv"));
}

TEST(ReplayCommand, DepthFramesThatDoNotMatchTheConfiguredIntrinsicsAreAnError) {
  TempDir dir;
  ZedBagOptions options;  // 64x36 depth frames and no camera_info: the 640x360 defaults apply.
  options.camera_info = false;
  WriteZedBag(dir / "no-info.bag", options);
  const ProcessResult result = RunPccbf({"replay", (dir / "no-info.bag").string(), "--out", (dir / "out").string()});
  EXPECT_EQ(result.exit_code, 1);
  const std::vector<std::string> lines = SplitLines(result.err);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back(),
            "pccbf: error: /zed2i/zed_node/depth/depth_registered: depth frames are 64x36 px but the intrinsics "
            "configured (camera.width_px, camera.height_px) are for 640x360 px; record camera_info at the depth "
            "resolution or set camera.* to match");
  EXPECT_FALSE(fs::exists(dir / "out" / "timeline.csv"));
}

TEST(ReplayCommand, ABadWindowIsAUsageError) {
  TempDir dir;
  const fs::path bag = WriteBagWithABadDepthFrame(dir);
  const ProcessResult result = RunPccbf({"replay", bag.string(), "--out", (dir / "out").string(), "--start", "99"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("--start 99"), std::string::npos) << result.err;
}

TEST(ReplayCommand, OnlyARunWithStagesLoadsTheFastestDetModel) {
  TempDir dir;
  ZedBagOptions options;
  options.num_frames = 4;
  WriteZedBag(dir / "field.bag", options);
  const std::string missing = (dir / "missing.onnx").string();
  const std::vector<std::string> fastestdet = {"--set", "detector.person_source=fastestdet", "--set",
                                               "detector.model_path=" + missing, "--quiet"};
  std::vector<std::string> args = {"replay", (dir / "field.bag").string(), "--out", (dir / "a").string()};
  args.insert(args.end(), fastestdet.begin(), fastestdet.end());
  const ProcessResult with_stages = RunPccbf(args);
  EXPECT_EQ(with_stages.exit_code, 1);
  EXPECT_NE(with_stages.err.find(missing), std::string::npos) << with_stages.err;
  args[3] = (dir / "b").string();
  args.push_back("--no-stages");
  const ProcessResult without = RunPccbf(args);
  EXPECT_EQ(without.exit_code, 0) << without.err;
  EXPECT_TRUE(fs::exists(dir / "b" / "timeline.csv"));
}

}  // namespace
}  // namespace pccbf::testing
