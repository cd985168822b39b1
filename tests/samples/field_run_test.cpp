#include "samples/field_run.hpp"

#include <gtest/gtest.h>

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <sstream>

#include "common/error.hpp"
#include "replay/bag_reader.hpp"
#include "replay/decode_depth.hpp"
#include "replay/decode_detections.hpp"
#include "replay/decode_pose.hpp"
#include "replay/tf_tree.hpp"
#include "samples/builtin_scenarios.hpp"
#include "tests/samples/read_topic.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::samples {
namespace {

using testing::ReadTopic;

std::string FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A whole-file digest (FNV-1a, 64 bit): equal files, equal digests.
std::uint64_t Digest(const std::string& path) {
  std::uint64_t hash = 1469598103934665603ULL;
  for (const char c : FileBytes(path)) {
    hash = (hash ^ static_cast<std::uint8_t>(c)) * 1099511628211ULL;
  }
  return hash;
}

FieldRunConfig ShortRun(double seconds, std::uint64_t seed) {
  FieldRunConfig config;
  config.seconds = seconds;
  config.seed = seed;
  return config;
}

// A run whose person detector neither misses nor makes up a box.
FieldRunConfig ExactDetectorRun(double seconds, std::uint64_t seed) {
  FieldRunConfig config = ShortRun(seconds, seed);
  config.detections.miss_rate = 0.0;
  config.detections.false_positive_rate = 0.0;
  return config;
}

// The bag's /sim/pedestrians positions by stamp (one pedestrian).
std::map<TimeNs, Eigen::Vector3d> PedestrianTruthByStamp(const std::string& path) {
  std::map<TimeNs, Eigen::Vector3d> truth;
  for (const replay::RawMessage& m : ReadTopic(path, BagTopics::kSimPedestrians)) {
    const auto pedestrian = replay::DecodeOdometry(m);
    EXPECT_TRUE(pedestrian.ok()) << pedestrian.message();
    if (pedestrian.ok()) truth[pedestrian.value().stamp_ns] = pedestrian.value().X_WB.translation();
  }
  return truth;
}

TEST(FieldRun, SameSeedGivesTheSameBagAndAnotherSeedAnother) {
  testing::TempDir dir;
  const Scenario scenario = LoadBuiltinScenario("comparison");
  const FieldRunSummary a = RunFieldRun(scenario, ShortRun(0.5, 7), (dir / "a.bag").string());
  RunFieldRun(scenario, ShortRun(0.5, 7), (dir / "b.bag").string());
  RunFieldRun(scenario, ShortRun(0.5, 8), (dir / "c.bag").string());
  EXPECT_EQ(a.num_depth_frames, 8);  // t = 0, 1/15, ..., 7/15 < 0.5.
  EXPECT_EQ(a.num_color_frames, 8);
  EXPECT_EQ(Digest((dir / "a.bag").string()), Digest((dir / "b.bag").string()));
  EXPECT_NE(Digest((dir / "a.bag").string()), Digest((dir / "c.bag").string()));
}

TEST(FieldRun, RosbagInfoReadsTheBag) {
  testing::TempDir dir;
  const std::string path = (dir / "run.bag").string();
  const FieldRunSummary summary =
      RunFieldRun(LoadBuiltinScenario("comparison"), ShortRun(0.4, 1), path);
  const testing::ProcessResult info = testing::RunProcess({"/usr/bin/python3", "/usr/bin/rosbag", "info", path});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  for (const char* topic : {BagTopics::kDepth, BagTopics::kColor, BagTopics::kDepthInfo,
                            BagTopics::kColorInfo, BagTopics::kOdom, BagTopics::kTf,
                            BagTopics::kTfStatic, BagTopics::kCmdVel, BagTopics::kDetections,
                            BagTopics::kSimPedestrians, BagTopics::kSimObjects}) {
    EXPECT_NE(info.out.find(topic), std::string::npos) << topic << "\n" << info.out;
  }
  EXPECT_NE(info.out.find("lz4"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("vision_msgs/Detection2DArray"), std::string::npos);
  EXPECT_EQ(summary.num_messages > 0, true);
}

// A pedestrian walks across 4 m ahead of a standing-still camera's view; its ground-truth
// centre must project inside its recorded box in every frame.
constexpr const char* kWalker = R"(name: walker
robot: {profile: turtlebot4, start_pose: [0, 0, 0], goal_m: [0.5, 0]}
pedestrians:
  - {name: walker, waypoints_m: [[4, 1.2], [4, -1.2]], speed_mps: 1.2}
)";

TEST(FieldRun, PedestrianTruthProjectsInsideItsBox) {
  testing::TempDir dir;
  const std::string path = (dir / "walker.bag").string();
  const Scenario scenario = ParseScenario(kWalker, "walker");
  RunFieldRun(scenario, ExactDetectorRun(1.0, 3), path);

  std::map<TimeNs, Eigen::Isometry3d> robot;  // By stamp.
  for (const replay::RawMessage& m : ReadTopic(path, BagTopics::kOdom)) {
    const auto odometry = replay::DecodePose(m);
    ASSERT_TRUE(odometry.ok()) << odometry.message();
    robot[odometry.value().stamp_ns] = odometry.value().X_WB;
  }
  std::map<TimeNs, Eigen::Vector3d> truth = PedestrianTruthByStamp(path);
  const Eigen::Isometry3d X_BC = scenario.camera.X_BC();
  const CameraIntrinsics& k = scenario.camera.intrinsics;
  replay::DetectionDecoder decoder;
  int checked = 0;
  for (const replay::RawMessage& m : ReadTopic(path, BagTopics::kDetections)) {
    const auto detections = decoder.Decode(m);
    ASSERT_TRUE(detections.ok()) << detections.message();
    const TimeNs stamp = detections.value().stamp_ns;
    ASSERT_EQ(robot.count(stamp), 1u);
    ASSERT_EQ(truth.count(stamp), 1u);
    ASSERT_EQ(detections.value().boxes.size(), 1u);
    const Detection2D& box = detections.value().boxes[0];
    const Eigen::Vector3d p_C = (robot[stamp] * X_BC).inverse() * truth[stamp];
    const double u = k.fx_px * p_C.x() / p_C.z() + k.cx_px;
    const double v = k.fy_px * p_C.y() / p_C.z() + k.cy_px;
    EXPECT_GT(u, box.x_min_px);
    EXPECT_LT(u, box.x_min_px + box.width_px);
    EXPECT_GT(v, box.y_min_px);
    EXPECT_LT(v, box.y_min_px + box.height_px);
    // A 0.5 m wide body at about 4 m is about 264 * 0.5 / 4 = 33 px wide.
    EXPECT_NEAR(box.width_px, 33.0, 12.0);
    ++checked;
  }
  EXPECT_EQ(checked, 15);
}

// The walker of kWalker, first behind a wall that ends at y = 0.2 on the line x = 3.
constexpr const char* kWalkerBehindAWall = R"(name: walker_behind_a_wall
robot: {profile: turtlebot4, start_pose: [0, 0, 0], goal_m: [0.5, 0]}
obstacles:
  - {type: box, centre_m: [3, 1.5], size_m: [0.2, 2.6, 2.5]}
pedestrians:
  - {name: walker, waypoints_m: [[4, 1.2], [4, -1.2]], speed_mps: 1.2}
)";

TEST(FieldRun, APersonIsDetectedOnlyWhereTheCameraSeesHim) {
  testing::TempDir dir;
  const std::string path = (dir / "hidden.bag").string();
  RunFieldRun(ParseScenario(kWalkerBehindAWall, "walker_behind_a_wall"), ExactDetectorRun(2.0, 3), path);
  const std::map<TimeNs, Eigen::Vector3d> truth = PedestrianTruthByStamp(path);
  replay::DetectionDecoder decoder;
  int hidden = 0, seen = 0;
  for (const replay::RawMessage& m : ReadTopic(path, BagTopics::kDetections)) {
    const auto detections = decoder.Decode(m);
    ASSERT_TRUE(detections.ok()) << detections.message();
    const double y = truth.at(detections.value().stamp_ns).y();
    // From the camera near the origin, the wall hides the whole body beyond y = 0.6 and none
    // of it below y = 0.
    if (y > 0.65) {
      EXPECT_TRUE(detections.value().boxes.empty()) << "y = " << y;
      ++hidden;
    } else if (y < -0.05) {
      EXPECT_EQ(detections.value().boxes.size(), 1u) << "y = " << y;
      ++seen;
    }
  }
  EXPECT_GE(hidden, 5);
  EXPECT_GE(seen, 10);
}

// A wall 3 m ahead: the centre pixel of the first depth frame sees it at 3 - 0.25 = 2.75 m.
constexpr const char* kWall = R"(name: wall_ahead
robot: {profile: turtlebot4, start_pose: [0, 0, 0], goal_m: [5, 0]}
obstacles:
  - {type: box, centre_m: [3, 0.06], size_m: [0.5, 6, 2]}
)";

TEST(FieldRun, DepthMatchesTheScene) {
  testing::TempDir dir;
  for (const bool compressed : {false, true}) {
    const std::string path = (dir / (compressed ? "c.bag" : "r.bag")).string();
    FieldRunConfig config = ShortRun(0.1, 1);
    config.simulator.use_noise = false;
    config.bag.compressed = compressed;
    RunFieldRun(ParseScenario(kWall, "wall_ahead"), config, path);
    const auto messages =
        ReadTopic(path, compressed ? BagTopics::kDepthCompressed : BagTopics::kDepth);
    ASSERT_EQ(messages.size(), 2u);
    const auto depth = replay::DecodeDepth(messages[0]);
    ASSERT_TRUE(depth.ok()) << depth.message();
    EXPECT_EQ(depth.value().stamp_ns, config.epoch_ns);
    EXPECT_GT(messages[0].receive_ns, config.epoch_ns);  // The transport delay.
    EXPECT_NEAR(depth.value().at(320, 180), 2.75, compressed ? 0.01 : 0.005);
  }
}

// A box 1 m ahead: the TurtleBot4's disc (r 0.171 m) touches it at x = 0.8 - 0.171 = 0.629 m,
// after about 0.629 / 0.3 = 2.1 s.
constexpr const char* kBoxAhead = R"(name: box_ahead
robot: {profile: turtlebot4, start_pose: [0, 0, 0], goal_m: [5, 0]}
obstacles:
  - {type: cylinder, centre_m: [3, 2], radius_m: 0.3, height_m: 1.0}
  - {type: box, centre_m: [1.0, 0], size_m: [0.4, 0.4, 0.5]}
)";

TEST(FieldRun, DrivingIntoABoxIsRecordedAndStopsTheRobot) {
  testing::TempDir dir;
  const std::string path = (dir / "crash.bag").string();
  const FieldRunSummary summary =
      RunFieldRun(ParseScenario(kBoxAhead, "box_ahead"), ShortRun(2.6, 1), path);
  ASSERT_EQ(summary.collisions.size(), 1u);
  EXPECT_EQ(summary.collisions[0].what, "box 1");
  EXPECT_NEAR(summary.collisions[0].t_s, 0.629 / 0.3, 0.01);
  EXPECT_NEAR(summary.final_pose.x_m, 0.629, 0.002);
  EXPECT_FALSE(summary.reached_goal);
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  rosbag::View view(bag, rosbag::TopicQuery(BagTopics::kSimCollisions));
  ASSERT_EQ(view.size(), 1u);
  const auto markers = view.begin()->instantiate<visualization_msgs::MarkerArray>();
  ASSERT_NE(markers, nullptr);
  ASSERT_EQ(markers->markers.size(), 1u);
  EXPECT_EQ(markers->markers[0].text, "box 1");
  EXPECT_NEAR(markers->markers[0].pose.position.x, 0.629, 0.002);
}

TEST(FieldRun, TfChainGivesTheCameraMountAndOdomThePose) {
  testing::TempDir dir;
  const std::string path = (dir / "tf.bag").string();
  const Scenario scenario = ParseScenario(kWall, "wall_ahead");
  const FieldRunConfig config = ShortRun(0.5, 2);
  RunFieldRun(scenario, config, path);
  replay::TfTree tree;
  const auto statics = ReadTopic(path, BagTopics::kTfStatic);
  ASSERT_EQ(statics.size(), 1u);
  ASSERT_TRUE(tree.AddMessage(statics[0], true).ok());
  TimeNs last_receive_ns = 0;
  for (const replay::RawMessage& m : ReadTopic(path, BagTopics::kTf)) {
    ASSERT_TRUE(tree.AddMessage(m, false).ok());
    EXPECT_GT(m.receive_ns, last_receive_ns);
    last_receive_ns = m.receive_ns;
  }
  EXPECT_EQ(tree.Frames(), (std::vector<std::string>{"base_link", "odom", "zed2i_camera_center",
                                                     "zed2i_left_camera_frame",
                                                     "zed2i_left_camera_optical_frame"}));
  const auto X_BC = tree.Lookup("base_link", "zed2i_left_camera_optical_frame", config.epoch_ns);
  ASSERT_TRUE(X_BC.ok()) << X_BC.message();
  EXPECT_TRUE(X_BC.value().isApprox(scenario.camera.X_BC(), 1e-9));
  // At t = 0.4 s (an odom tick) the TurtleBot4 has driven 0.4 s at 0.3 m/s toward x.
  const auto X_WB = tree.Lookup("odom", "base_link", config.epoch_ns + 400000000);
  ASSERT_TRUE(X_WB.ok()) << X_WB.message();
  EXPECT_NEAR(X_WB.value().translation().x(), 0.12, 1e-6);
  // Each depth image arrives 5 to 25 ms after its stamp.
  for (const replay::RawMessage& m : ReadTopic(path, BagTopics::kDepth)) {
    const auto depth = replay::DecodeDepth(m);
    ASSERT_TRUE(depth.ok());
    EXPECT_GE(m.receive_ns - depth.value().stamp_ns, 5000000);
    EXPECT_LE(m.receive_ns - depth.value().stamp_ns, 25000000);
  }
}

TEST(FieldRun, RejectsBadConfigs) {
  FieldRunConfig config;
  config.detections.miss_rate = 1.5;
  try {
    config.Validate();
    FAIL() << "miss rate 1.5 accepted";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "field run: detections.miss_rate must be in [0, 1], got 1.500000");
  }
  config.detections.miss_rate = 0.05;
  config.detections.min_visible_share = 0.0;
  try {
    config.Validate();
    FAIL() << "min visible share 0 accepted";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "field run: detections.min_visible_share must be in (0, 1], got 0.000000");
  }
}

TEST(DeriveSeed, DependsOnEveryPart) {
  EXPECT_EQ(DeriveSeed(1, 2, 3), DeriveSeed(1, 2, 3));
  EXPECT_NE(DeriveSeed(1, 2, 3), DeriveSeed(2, 2, 3));
  EXPECT_NE(DeriveSeed(1, 2, 3), DeriveSeed(1, 3, 3));
  EXPECT_NE(DeriveSeed(1, 2, 3), DeriveSeed(1, 2, 4));
}

}  // namespace
}  // namespace pccbf::samples
