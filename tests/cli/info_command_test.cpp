// `pccbf info`, run as a binary on real files: the fixture bags against Debian's `rosbag info`,
// bags written here with the rosbag C++ API, and broken copies of them.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <functional>
#include <filesystem>
#include <string>
#include <vector>

#include "replay/bag_file.hpp"
#include "tests/analysis/python_bag.hpp"
#include "tests/replay/info_test_bags.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using pccbf::testing::ProcessResult;
using pccbf::testing::RunPccbf;
using pccbf::testing::RunProcess;
using pccbf::testing::FixtureBag;
using pccbf::testing::SourcePath;
using pccbf::testing::SplitLines;
using pccbf::testing::TempDir;
using pccbf::testing::ZedBagOptions;

json InfoJson(const std::vector<std::string>& args) {
  std::vector<std::string> argv{"info", "--json"};
  argv.insert(argv.end(), args.begin(), args.end());
  const ProcessResult run = RunPccbf(argv);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return json::parse(run.out);
}

// Checks that `pccbf info FILE` failed cleanly: exit code 1, no signal, exactly one stderr line
// "pccbf: error: FILE: ...", nothing on stdout. Returns that line.
std::string ExpectOneLineError(const std::string& file) {
  const ProcessResult run = RunPccbf({"info", file}, 30.0);
  EXPECT_FALSE(run.timed_out) << file;
  EXPECT_EQ(run.signal, 0) << file;
  EXPECT_EQ(run.exit_code, 1) << file;
  EXPECT_TRUE(run.out.empty()) << run.out;
  const std::vector<std::string> lines = SplitLines(run.err);
  EXPECT_EQ(lines.size(), 1u) << run.err;
  if (lines.empty()) return "";
  EXPECT_EQ(lines[0].rfind("pccbf: error: " + file + ": ", 0), 0u) << lines[0];
  return lines[0];
}

const json& Role(const json& info, const std::string& name) {
  for (const json& role : info["zed2i"]["roles"]) {
    if (role["role"] == name) return role;
  }
  ADD_FAILURE() << "no role " << name;
  static const json none;
  return none;
}

TEST(InfoCommand, AgreesWithRosbagInfoOnEveryFixtureBag) {
  int compared = 0;
  for (const auto& entry : fs::directory_iterator(SourcePath("tests/fixtures/rosbag_js"))) {
    const std::string path = entry.path().string();
    if (entry.path().extension() != ".bag" || fs::file_size(entry.path()) == 0) continue;
    SCOPED_TRACE(path);
    const ProcessResult rosbag = RunProcess({"/usr/bin/python3", "/usr/bin/rosbag", "info", "--yaml", path});
    ASSERT_EQ(rosbag.exit_code, 0) << rosbag.err;
    const YAML::Node expected = YAML::Load(rosbag.out);
    const json ours = InfoJson({path});
    EXPECT_EQ(ours["version"], expected["version"].as<std::string>());
    EXPECT_EQ(ours["size_bytes"], expected["size"].as<std::uint64_t>());
    ++compared;
    if (!expected["messages"]) {  // rosbag shows no counts for a bag without records.
      EXPECT_FALSE(ours["has_records"].get<bool>());
      EXPECT_EQ(ours["messages"], 0);
      continue;
    }
    EXPECT_EQ(ours["messages"], expected["messages"].as<std::uint64_t>());
    EXPECT_EQ(ours["compression"], expected["compression"].as<std::string>());
    if (expected["uncompressed"]) {
      EXPECT_EQ(ours["uncompressed_bytes"], expected["uncompressed"].as<std::uint64_t>());
      EXPECT_EQ(ours["compressed_bytes"], expected["compressed"].as<std::uint64_t>());
    }
    const double rosbag_start = expected["start"].as<double>();
    const double rosbag_end = expected["end"].as<double>();
    if (rosbag_start <= rosbag_end) {
      EXPECT_NEAR(ours["duration_s"].get<double>(), expected["duration"].as<double>(), 1.5e-6);
      EXPECT_NEAR(ours["start_ns"].get<double>() * 1e-9, rosbag_start, 1e-6);
    } else {
      // Python's rosbag takes the first and last chunk in file order, so chunks out of time order
      // (example-unsorted-chunks.bag: 2 s, 3 s, 1 s) give it a negative duration. We report the
      // span of the messages.
      EXPECT_EQ(ours["start_ns"], 1000000000);
      EXPECT_EQ(ours["end_ns"], 3000000000);
      EXPECT_DOUBLE_EQ(ours["duration_s"].get<double>(), 2.0);
    }
    ASSERT_EQ(ours["types"].size(), expected["types"].size());
    for (std::size_t i = 0; i < ours["types"].size(); ++i) {
      EXPECT_EQ(ours["types"][i]["type"], expected["types"][i]["type"].as<std::string>());
      EXPECT_EQ(ours["types"][i]["md5"], expected["types"][i]["md5"].as<std::string>());
    }
    ASSERT_EQ(ours["topics"].size(), expected["topics"].size());
    for (std::size_t i = 0; i < ours["topics"].size(); ++i) {
      const json& topic = ours["topics"][i];
      const YAML::Node want = expected["topics"][i];
      EXPECT_EQ(topic["topic"], want["topic"].as<std::string>());
      EXPECT_EQ(topic["type"], want["type"].as<std::string>());
      EXPECT_EQ(topic["messages"], want["messages"].as<std::uint64_t>());
      EXPECT_EQ(topic["connections"], want["connections"] ? want["connections"].as<int>() : 1);
    }
  }
  EXPECT_EQ(compared, 5);  // example, -bz2, -lz4, -unsorted-chunks and no-messages; the empty one has its own test.
}

TEST(InfoCommand, TextIsLaidOutLikeRosbagInfo) {
  const ProcessResult run = RunPccbf({"info", FixtureBag("example-lz4.bag")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<std::string> lines = SplitLines(run.out);
  ASSERT_GT(lines.size(), 20u);
  EXPECT_EQ(lines[0], "path:         " + FixtureBag("example-lz4.bag"));
  EXPECT_EQ(lines[1], "version:      2.0");
  EXPECT_EQ(lines[2], "duration:     21.7s");
  EXPECT_EQ(lines[3], "start:        Mar 31 2014 19:24:47.84 (1396293887.84)");
  EXPECT_EQ(lines[5], "size:         324.6 KB");
  EXPECT_EQ(lines[6], "messages:     8647");
  EXPECT_EQ(lines[7], "compression:  lz4 [1/1 chunks; 29.18%]");
  EXPECT_EQ(lines[8], "uncompressed: 726.0 KB @ 33.5 KB/s");
  EXPECT_EQ(lines[9], "compressed:   211.9 KB @  9.8 KB/s (29.18%)");
  EXPECT_EQ(lines[10], "types:        geometry_msgs/Twist [9f195f881246fdfa2798d1d3eebca84a]");
  EXPECT_EQ(lines[16], "topics:       /rosout                   10 msgs @  44.8 Hz : rosgraph_msgs/Log  ");
  EXPECT_EQ(lines[18], "              /tf_static                 1 msg             : tf2_msgs/TFMessage ");
  // Deterministic: the same bytes every run.
  EXPECT_EQ(RunPccbf({"info", FixtureBag("example-lz4.bag")}).out, run.out);
}

TEST(InfoCommand, BrokenFilesGiveOneLineAndExitCodeOne) {
  TempDir dir;
  EXPECT_NE(ExpectOneLineError(FixtureBag("empty-file.bag")).find("the file is empty"), std::string::npos);
  EXPECT_NE(ExpectOneLineError(FixtureBag("asci-file.txt")).find("not a ROS bag"), std::string::npos);
  EXPECT_NE(ExpectOneLineError((dir / "missing.bag").string()).find("no such file"), std::string::npos);
  EXPECT_NE(ExpectOneLineError(dir.path().string()).find("is a folder"), std::string::npos);
  const std::size_t size = fs::file_size(FixtureBag("example.bag"));
  for (const std::size_t cut : {std::size_t{13}, std::size_t{100}, std::size_t{4096}, size / 2, size - 1}) {
    const fs::path copy = dir / ("cut" + std::to_string(cut) + ".bag");
    pccbf::testing::CopyPrefix(FixtureBag("example.bag"), copy, cut);
    EXPECT_NE(ExpectOneLineError(copy.string()).find(": truncated: "), std::string::npos) << cut;
  }
}

TEST(InfoCommand, AnUnindexedBagSaysHowManyMessagesAreReadableAndHowToReindex) {
  TempDir dir;
  const fs::path crashed = dir / "crashed.bag";
  pccbf::testing::WriteBytes(crashed,
                             pccbf::testing::WithoutIndexPos(pccbf::testing::ReadBytes(FixtureBag("example.bag"))));
  const std::string line = ExpectOneLineError(crashed.string());
  EXPECT_NE(line.find("unindexed bag"), std::string::npos) << line;
  EXPECT_NE(line.find("8647 messages (in 1 complete chunk) are still readable"), std::string::npos) << line;
  EXPECT_NE(line.find("run `rosbag reindex " + crashed.string() + "`"), std::string::npos) << line;
}

// The count a broken bag reports is the count `rosbag reindex` recovers.
TEST(InfoCommand, ReadableCountMatchesWhatRosbagReindexRecovers) {
  TempDir dir;
  const fs::path whole = dir / "chunky.bag";
  pccbf::testing::WriteChunkyBag(whole, 400, rosbag::compression::LZ4);
  replay::BagFileCheck check;
  ASSERT_TRUE(replay::CheckBagFile(whole.string(), &check).ok());
  ASSERT_GT(check.chunks.size(), 8u);
  // Inside the data of a chunk half way through: the chunks before it are complete.
  const fs::path cut = dir / "cut.bag";
  pccbf::testing::CopyPrefix(whole, cut, check.chunks[check.chunks.size() / 2].offset_bytes + 100);
  const std::string line = ExpectOneLineError(cut.string());
  const std::size_t at = line.find("; ", line.find("truncated")) + 2;
  const std::uint64_t readable = std::stoull(line.substr(at));
  EXPECT_GT(readable, 100u);
  EXPECT_LT(readable, 400u);
  const ProcessResult reindex = RunProcess({"/usr/bin/python3", "/usr/bin/rosbag", "reindex", cut.string()});
  ASSERT_EQ(reindex.exit_code, 0) << reindex.err;
  EXPECT_EQ(InfoJson({cut.string()})["messages"], readable);
}

TEST(InfoCommand, SeveralBagsAreEachReportedAndAnyFailureFailsTheRun) {
  const ProcessResult run =
      RunPccbf({"info", "--json", FixtureBag("example.bag"), FixtureBag("asci-file.txt"), FixtureBag("no-messages.bag")});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(SplitLines(run.err).size(), 1u) << run.err;
  const json all = json::parse(run.out);
  ASSERT_TRUE(all.is_array());
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0]["messages"], 8647);
  EXPECT_NE(all[1]["error"].get<std::string>().find("not a ROS bag"), std::string::npos);
  EXPECT_EQ(all[2]["messages"], 0);
}

TEST(InfoCommand, Zed2iSectionShowsInputsEncodingsAndRates) {
  TempDir dir;
  ZedBagOptions options;
  options.camera = "zed2";
  options.compressed_color = true;
  options.cmd_vel = true;
  pccbf::testing::WriteZedBag(dir / "zed.bag", options);
  const std::string bag = (dir / "zed.bag").string();
  const json info = InfoJson({bag});
  EXPECT_EQ(info["zed2i"]["camera"], "zed2");
  EXPECT_EQ(info["zed2i"]["prefix"], "/zed2/zed_node/");
  EXPECT_TRUE(info["zed2i"]["can_replay"].get<bool>());
  const json& depth = Role(info, "depth");
  EXPECT_EQ(depth["topic"], "/zed2/zed_node/depth/depth_registered");
  EXPECT_EQ(depth["encoding"], "32FC1");
  EXPECT_EQ(depth["width_px"], 64);
  EXPECT_EQ(depth["height_px"], 36);
  EXPECT_NEAR(depth["rate_hz"].get<double>(), 15.0, 1e-5);
  const json& color = Role(info, "color");
  EXPECT_EQ(color["variant"], "raw");
  EXPECT_EQ(color["encoding"], "bgra8");
  EXPECT_EQ(color["ignored"], json::array({"/zed2/zed_node/rgb/image_rect_color/compressed"}));
  EXPECT_EQ(info["zed2i"]["missing"], json::array({"pose", "tf", "detections", "path"}));

  const ProcessResult text = RunPccbf({"info", bag});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("ZED2i inputs (camera zed2, prefix /zed2/zed_node/):\n"), std::string::npos);
  EXPECT_NE(text.out.find("  depth:      /zed2/zed_node/depth/depth_registered (sensor_msgs/Image, raw, 32FC1, "
                          "64x36, 6 msgs, 15.0 Hz)\n"),
            std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find("  pose:       missing\n"), std::string::npos);
  EXPECT_NE(text.out.find("replay:      can run\n"), std::string::npos);
}

TEST(InfoCommand, MissingInputsSayWhatTheyMeanForAReplay) {
  TempDir dir;
  ZedBagOptions options;
  options.odom = false;
  options.camera_info = false;
  pccbf::testing::WriteZedBag(dir / "zed.bag", options);
  const ProcessResult text = RunPccbf({"info", (dir / "zed.bag").string()});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("replay:      cannot run (it needs depth and odometry or pose)\n"), std::string::npos);
  EXPECT_NE(text.out.find("  - no odometry or pose: a replay cannot run, the pipeline needs a pose\n"),
            std::string::npos);
  EXPECT_NE(text.out.find("  - no colour camera_info: the configured intrinsics will be used\n"), std::string::npos);
}

TEST(InfoCommand, TopicRemapsAreAppliedAndValidated) {
  TempDir dir;
  pccbf::testing::WriteZedBag(dir / "zed.bag", ZedBagOptions());
  const std::string bag = (dir / "zed.bag").string();
  const json info =
      InfoJson({bag, "--topic", "depth:=/zed2i/zed_node/depth/depth_registered", "--topic", "path:=/nowhere"});
  const json& depth = Role(info, "depth");
  EXPECT_TRUE(depth["present"].get<bool>());
  EXPECT_TRUE(depth["remapped"].get<bool>());
  EXPECT_EQ(depth["topic"], "/zed2i/zed_node/depth/depth_registered");
  // info reports a remap the bag lacks (replay and bench refuse it), with what would fit.
  EXPECT_EQ(Role(info, "path")["note"],
            "remapped to /nowhere, which is not in the bag; the bag has no topic of type nav_msgs/Path");
  const json near = InfoJson({bag, "--topic", "color:=/zed2i/zed_node/rgb/image_rect"});
  EXPECT_EQ(Role(near, "color")["note"],
            "remapped to /zed2i/zed_node/rgb/image_rect, which is not in the bag; did you mean --topic "
            "color:=/zed2i/zed_node/rgb/image_rect_color?");

  const ProcessResult wrong_type = RunPccbf({"info", bag, "--topic", "pose:=/zed2i/zed_node/odom"});
  EXPECT_EQ(wrong_type.exit_code, 2);
  EXPECT_EQ(SplitLines(wrong_type.err),
            std::vector<std::string>{"pccbf: error: --topic pose:=/zed2i/zed_node/odom: /zed2i/zed_node/odom has "
                                     "type nav_msgs/Odometry, expected geometry_msgs/PoseStamped"});

  const ProcessResult bad = RunPccbf({"info", bag, "--topic", "lidar:=/scan"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(SplitLines(bad.err),
            std::vector<std::string>{"pccbf: error: --topic lidar:=/scan: unknown role 'lidar'; the roles are "
                                     "depth, color, depth_info, color_info, odom, pose, tf, tf_static, "
                                     "detections, cmd_vel, path"});
}

// A bag as python3-rosbag writes it: 8 depth frames of 20x10 px on the ZED2i topic (their
// fields as `edit` leaves them), their camera_info and odometry.
std::string WriteDepthBag(const TempDir& dir, const std::string& name,
                          const std::function<void(json*)>& edit) {
  testing::PythonBag bag;
  for (int k = 0; k < 8; ++k) {
    const TimeNs t = 50 * testing::kSecondNs + k * 66666667;
    json image = testing::DepthImage32(t, "optical", 20, 10, std::vector<float>(200, 1.5f));
    edit(&image);
    bag.Add("/zed2i/zed_node/depth/depth_registered", "sensor_msgs/Image", t, image);
    bag.Add("/zed2i/zed_node/depth/camera_info", "sensor_msgs/CameraInfo", t,
            testing::CameraInfo(t, "optical", 20, 10, 8.0));
    bag.Add("/zed2i/zed_node/odom", "nav_msgs/Odometry", t, testing::Odometry(t, 0.0));
  }
  const std::string path = (dir / name).string();
  bag.Write(path);
  return path;
}

TEST(InfoCommand, CanRunMeansTheReplaysOwnChecksPass) {
  TempDir dir;
  const std::string good = WriteDepthBag(dir, "good.bag", [](json*) {});
  const std::string mono = WriteDepthBag(dir, "mono.bag", [](json* image) {
    image->erase("data_f32");
    (*image)["encoding"] = "mono8";
    (*image)["step"] = 20;
    (*image)["data_u8"] = std::vector<int>(200, 9);
  });
  // Twice the rows the data holds.
  const std::string forged = WriteDepthBag(dir, "forged.bag", [](json* image) { (*image)["height"] = 20; });

  EXPECT_TRUE(InfoJson({good})["zed2i"]["can_replay"].get<bool>());
  const ProcessResult good_replay = RunPccbf({"replay", good, "--out", (dir / "good").string(), "--quiet"});
  EXPECT_EQ(good_replay.exit_code, 0) << good_replay.err;

  for (const std::string& bag : {mono, forged}) {
    SCOPED_TRACE(bag);
    const json info = InfoJson({bag});
    EXPECT_FALSE(info["zed2i"]["can_replay"].get<bool>());
    ASSERT_EQ(info["zed2i"]["problems"].size(), 1u);
    const std::string problem = info["zed2i"]["problems"][0];
    EXPECT_EQ(problem.rfind("/zed2i/zed_node/depth/depth_registered at 50.000000000 s: ", 0), 0u) << problem;
    const ProcessResult text = RunPccbf({"info", bag});
    EXPECT_NE(text.out.find("replay:      cannot run (its first messages fail the replay's checks)\n  - " + problem),
              std::string::npos)
        << text.out;
    // The replay agrees: exit 1, one line naming the file and the topic.
    const ProcessResult replay =
        RunPccbf({"replay", bag, "--out", (dir / ("out-" + fs::path(bag).stem().string())).string()});
    EXPECT_EQ(replay.exit_code, 1);
    const std::vector<std::string> lines = SplitLines(replay.err);
    ASSERT_FALSE(lines.empty());
    EXPECT_EQ(lines.back().rfind("pccbf: error: " + bag + ": no usable depth frame on "
                                 "/zed2i/zed_node/depth/depth_registered (8 received, none decoded; first: " + problem,
                                 0),
              0u)
        << replay.err;
  }
  EXPECT_NE(InfoJson({mono})["zed2i"]["problems"][0].get<std::string>().find("encoding mono8 is a colour encoding"),
            std::string::npos);
}

TEST(InfoCommand, WithoutCameraInfoTheConfiguredSizeMustMatchTheDepthFrames) {
  TempDir dir;
  ZedBagOptions options;  // 64x36 depth frames, no camera_info: the 640x360 defaults would apply.
  options.camera_info = false;
  pccbf::testing::WriteZedBag(dir / "zed.bag", options);
  const json info = InfoJson({(dir / "zed.bag").string()});
  EXPECT_FALSE(info["zed2i"]["can_replay"].get<bool>());
  EXPECT_EQ(info["zed2i"]["problems"],
            json::array({"/zed2i/zed_node/depth/depth_registered: depth frames are 64x36 px, the bag has no depth "
                         "camera_info, and the configured intrinsics (camera.width_px, camera.height_px) are for "
                         "640x360 px"}));
}

TEST(InfoCommand, PersonBoxesLineSaysWhatTheDefaultPersonSourceWouldUse) {
  TempDir dir;
  pccbf::testing::WriteZedBag(dir / "zed.bag", ZedBagOptions());
  const json info = InfoJson({(dir / "zed.bag").string()});
  // Colour but no recorded boxes: the default runs FastestDet with the model shipped with pccbf.
  EXPECT_EQ(info["zed2i"]["person_source"]["source"], "fastestdet");
  EXPECT_EQ(info["zed2i"]["person_source"]["reason"],
            "detector.person_source auto: no recorded boxes, so FastestDet on the colour images");
  const ProcessResult text = RunPccbf({"info", (dir / "zed.bag").string()});
  EXPECT_EQ(text.out.find("FastestDet will detect people"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("person boxes: detector.person_source auto: no recorded boxes, so FastestDet on the "
                          "colour images\n"),
            std::string::npos)
      << text.out;
}

}  // namespace
}  // namespace pccbf::cli
