// `pccbf replay` run as a binary on bags written by the real rosbag library.

#include <gtest/gtest.h>

#include <sensor_msgs/Image.h>

#include <algorithm>
#include <string>
#include <vector>

#include "tests/cli/interrupt.hpp"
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

TEST(ReplayCommand, ReadingAheadOnASecondThreadChangesNoByteOfTheOutputs) {
  TempDir dir;
  const std::string bag = (dir / "crossing.bag").string();
  const ProcessResult sample =
      RunPccbf({"sample", "crossing", "--seconds", "3", "--compressed", "--out", bag, "--quiet"});
  ASSERT_EQ(sample.exit_code, 0) << sample.err;
  const ProcessResult threaded = RunPccbf({"replay", bag, "--out", (dir / "threaded").string(), "--quiet"});
  ASSERT_EQ(threaded.exit_code, 0) << threaded.err;
  const ProcessResult alone =
      RunPccbf({"replay", bag, "--out", (dir / "alone").string(), "--no-read-ahead", "--quiet"});
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  // Everything but solve_times.csv, which holds wall times.
  for (const char* file : {"report.json", "ticks.csv", "timeline.csv", "plans.csv", "cbf_rows.csv", "risk_points.csv"}) {
    const std::string bytes = ReadBytes(dir / "threaded" / file);
    EXPECT_FALSE(bytes.empty()) << file;
    EXPECT_EQ(bytes, ReadBytes(dir / "alone" / file)) << file;
  }
  EXPECT_GT(SplitLines(ReadBytes(dir / "threaded" / "ticks.csv")).size(), 25u);  // 10 Hz for 3 s.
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
            "pccbf: error: " + (dir / "no-info.bag").string() +
                ": /zed2i/zed_node/depth/depth_registered: depth frames are 64x36 px but the intrinsics "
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

TEST(ReplayCommand, ARemapMustNameATopicOfTheBag) {
  TempDir dir;
  ZedBagOptions options;
  options.num_frames = 4;
  WriteZedBag(dir / "field.bag", options);
  const std::string bag = (dir / "field.bag").string();
  // The colour image used to vanish without a word.
  ProcessResult result = RunPccbf({"replay", bag, "--out", (dir / "out").string(), "--topic", "color:=/nope"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.err,
            "pccbf: error: --topic color:=/nope: /nope is not in the bag; did you mean --topic "
            "color:=/zed2i/zed_node/rgb/image_rect_color?\n");
  result = RunPccbf({"replay", bag, "--out", (dir / "out").string(), "--topic", "depth:=/nope"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.err,
            "pccbf: error: --topic depth:=/nope: /nope is not in the bag; did you mean --topic "
            "depth:=/zed2i/zed_node/depth/depth_registered?\n");
  EXPECT_FALSE(fs::exists(dir / "out" / "timeline.csv"));
}

TEST(ReplayCommand, FindsACameraUnderANamespace) {
  TempDir dir;
  ZedBagOptions options;
  options.camera = "robot1/zed2i";
  options.num_frames = 4;
  options.camera_info = false;  // The fallback's warning names the topic it looked for.
  WriteZedBag(dir / "field.bag", options);
  const std::string bag = (dir / "field.bag").string();
  const std::vector<std::string> fit = {"--set", "camera.width_px=64", "--set", "camera.height_px=36", "--set",
                                        "camera.cx_px=32", "--set", "camera.cy_px=18", "--no-stages"};
  std::vector<std::string> args = {"replay", bag, "--out", (dir / "a").string()};
  args.insert(args.end(), fit.begin(), fit.end());
  ProcessResult result = RunPccbf(args);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.err.find("replay: zed2i camera topics (/robot1/zed2i/zed_node/)"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("no camera_info on /robot1/zed2i/zed_node/depth/camera_info: "), std::string::npos)
      << result.err;
  EXPECT_TRUE(fs::exists(dir / "a" / "timeline.csv"));

  args[3] = (dir / "b").string();
  args.insert(args.end(), {"--camera-ns", "/robot1/zed2i/zed_node"});
  result = RunPccbf(args);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(ReadBytes(dir / "a" / "timeline.csv"), ReadBytes(dir / "b" / "timeline.csv"));

  args[3] = (dir / "c").string();
  args.back() = "/robot2/zed2i/zed_node";
  result = RunPccbf(args);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.err,
            "pccbf: error: --camera-ns /robot2/zed2i/zed_node: the bag has no camera topics under "
            "/robot2/zed2i/zed_node/; did you mean --camera-ns /robot1/zed2i/zed_node?\n");

  const ProcessResult info = RunPccbf({"info", bag, "--camera-ns", "/robot1/zed2i/zed_node/"});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("ZED2i inputs (camera zed2i, prefix /robot1/zed2i/zed_node/):\n"), std::string::npos)
      << info.out;
  // Its depth topic is the one under the namespace (64x36 frames without camera_info do not fit
  // the default intrinsics, which info checks as replay does).
  EXPECT_NE(info.out.find("  - /robot1/zed2i/zed_node/depth/depth_registered: depth frames are 64x36 px"),
            std::string::npos) << info.out;
}

// One classification and one wording for a broken bag: replay and bench say what info says.
TEST(ReplayCommand, FilesThatAreNoBagsAreReportedInInfosWordsByEveryCommand) {
  TempDir dir;
  const fs::path cut_in_header = dir / "cut-in-header.bag";
  CopyPrefix(FixtureBag("example.bag"), cut_in_header, 100);
  const std::vector<std::string> files = {(dir / "missing.bag").string(), FixtureBag("empty-file.bag"),
                                          FixtureBag("asci-file.txt"), cut_in_header.string()};
  for (const std::string& file : files) {
    const ProcessResult info = RunPccbf({"info", file});
    EXPECT_EQ(info.exit_code, 1) << file;
    ASSERT_EQ(SplitLines(info.err).size(), 1u) << info.err;
    EXPECT_EQ(info.err.rfind("pccbf: error: " + file + ": ", 0), 0u) << info.err;
    const ProcessResult replay = RunPccbf({"replay", file, "--out", (dir / "out").string()});
    EXPECT_EQ(replay.exit_code, 1) << file;
    EXPECT_EQ(replay.err, info.err);
    const ProcessResult bench = RunPccbf({"bench", "perception", file, "--quiet"});
    EXPECT_EQ(bench.exit_code, 1) << file;
    EXPECT_EQ(bench.err, info.err);
  }
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(ReplayCommand, AReusedOutputFolderWithForceLosesOnlyPccbfsEarlierOutputs) {
  TempDir dir;
  ZedBagOptions options;
  options.num_frames = 4;
  WriteZedBag(dir / "field.bag", options);
  const fs::path out = dir / "out";
  fs::create_directories(out / "frames");
  WriteBytes(out / "frames" / "000001.png", "an earlier run's frame");
  WriteBytes(out / "report.html", "an earlier run's report");
  WriteBytes(out / ".timeline.csv.partial-4242", "a killed run's timeline");
  WriteBytes(out / "notes.txt", "the user's own file");
  const ProcessResult result =
      RunPccbf({"replay", (dir / "field.bag").string(), "--out", out.string(), "--quiet", "--force"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_TRUE(fs::exists(out / "timeline.csv"));
  EXPECT_FALSE(fs::exists(out / "frames"));
  // This run's own report replaced the earlier one.
  EXPECT_NE(ReadBytes(out / "report.html"), "an earlier run's report");
  EXPECT_NE(ReadBytes(out / "report.html").find("<!doctype html>"), std::string::npos);
  EXPECT_FALSE(fs::exists(out / ".timeline.csv.partial-4242"));
  EXPECT_EQ(ReadBytes(out / "notes.txt"), "the user's own file");
}

TEST(ReplayCommand, AnInterruptedReplayLeavesNoPartialTimeline) {
  TempDir dir;
  const std::string bag = (dir / "crossing.bag").string();
  const ProcessResult sample = RunPccbf({"sample", "crossing", "--seconds", "4", "--out", bag, "--quiet"});
  ASSERT_EQ(sample.exit_code, 0) << sample.err;
  const fs::path out = dir / "out";
  const Interrupted run = InterruptPccbfWhen(
      {"replay", bag, "--out", out.string()},
      [&](pid_t pid) { return out / (".timeline.csv.partial-" + std::to_string(pid)); }, SIGTERM);
  ASSERT_TRUE(run.appeared);
  ASSERT_TRUE(WIFSIGNALED(run.status)) << run.status;
  EXPECT_EQ(WTERMSIG(run.status), SIGTERM);
  EXPECT_TRUE(fs::is_empty(out));
}

}  // namespace
}  // namespace pccbf::testing
