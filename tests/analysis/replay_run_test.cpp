// The replay run on field-like bags written by Debian's python3-rosbag: camera_info and the
// latched /tf_static recorded after the first depth frame, a camera chain split across /tf and
// /tf_static, a bad transform among good ones, the ZED's +-inf depth, an odometry clock that
// lags the camera's, distortion, a mono8 depth topic, a window longer than the bag.

#include "analysis/replay_run.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "pipeline/perception/depth_projection.hpp"
#include "tests/analysis/python_bag.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::analysis {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::kSecondNs;
using testing::PythonBag;
using testing::TempDir;

constexpr TimeNs kMs = 1000000;
constexpr TimeNs kT0 = 100 * kSecondNs;        // Receive time of the first depth frame.
constexpr TimeNs kFramePeriodNs = 66666667;    // 15 Hz.
constexpr TimeNs kExposureLagNs = 30 * kMs;    // Depth stamp = receive time - 30 ms.
constexpr int kWidth = 48;                     // Atypical: 48x27, not 640x360.
constexpr int kHeight = 27;
constexpr double kFx = 19.8;                   // 264 px at 640 wide, scaled to 48.
const char kDepthTopic[] = "/zed2i/zed_node/depth/depth_registered";
const char kInfoTopic[] = "/zed2i/zed_node/depth/camera_info";
const char kOptical[] = "zed2i_left_camera_optical_frame";
const float kInf = std::numeric_limits<float>::infinity();

// How the driver wrote the bag.
struct FieldBag {
  int num_frames = 15;
  TimeNs info_delay_ns = 4 * kMs;         // camera_info and /tf_static after the depth frame.
  bool chain_on_tf = false;               // base_link -> camera centre on /tf at 30 Hz.
  bool bad_transform = false;             // A zero quaternion inside the /tf_static message.
  TimeNs odom_clock_offset_ns = 0;        // Added to odometry stamps (a lagging clock: < 0)...
  TimeNs odom_offset_until_ns = std::numeric_limits<TimeNs>::max();  // ...received before this.
  std::vector<double> distortion = {0, 0, 0, 0, 0};
  std::string depth_encoding = "32FC1";   // "mono8": one byte per pixel.
  std::function<float(int u, int v)> depth_m = [](int, int) { return 2.0f; };
};

// The mount: base_link -> zed2i_camera_center (0.10, 0, 0.35), then the left lens 6 cm to the
// left with the optical rotation: X_BC has p_BC = (0.10, 0.06, 0.35).
json CentreEdge(TimeNs stamp_ns, const Eigen::Vector4d& q = {0, 0, 0, 1}) {
  return testing::Transform(stamp_ns, "base_link", "zed2i_camera_center", {0.10, 0.0, 0.35}, q);
}
json LensEdge(TimeNs stamp_ns) {
  return testing::Transform(stamp_ns, "zed2i_camera_center", kOptical, {0.0, 0.06, 0.0}, testing::OpticalQuaternion());
}

fs::path WriteFieldBag(const TempDir& dir, const FieldBag& f, const std::string& name = "field.bag") {
  PythonBag bag;
  const TimeNs end_ns = kT0 + (f.num_frames - 1) * kFramePeriodNs;
  for (TimeNs t = kT0 - 200 * kMs; t <= end_ns + 50 * kMs; t += 33333333) {
    bag.Add("/zed2i/zed_node/odom", "nav_msgs/Odometry", t, testing::Odometry(t - 5 * kMs + (t < f.odom_offset_until_ns ? f.odom_clock_offset_ns : 0), 0.0));
    if (f.chain_on_tf && t >= kT0) bag.Add("/tf", "tf2_msgs/TFMessage", t, testing::TfMessage({CentreEdge(t - 20 * kMs)}));
  }
  std::vector<json> statics;
  if (!f.chain_on_tf) statics.push_back(CentreEdge(kT0));
  if (f.bad_transform) statics.push_back(testing::Transform(kT0, "base_link", "imu_link", {0, 0, 0.2}, {0, 0, 0, 0}));
  statics.push_back(LensEdge(kT0));
  bag.Add("/tf_static", "tf2_msgs/TFMessage", kT0 + f.info_delay_ns, testing::TfMessage(statics), true);
  for (int k = 0; k < f.num_frames; ++k) {
    const TimeNs receive_ns = kT0 + k * kFramePeriodNs;
    const TimeNs stamp_ns = receive_ns - kExposureLagNs;
    std::vector<float> depth;
    for (int v = 0; v < kHeight; ++v) {
      for (int u = 0; u < kWidth; ++u) depth.push_back(f.depth_m(u, v));
    }
    json image = testing::DepthImage32(stamp_ns, kOptical, kWidth, kHeight, depth);
    if (f.depth_encoding == "mono8") {
      image.erase("data_f32");
      image["encoding"] = "mono8";
      image["step"] = kWidth;
      image["data_u8"] = std::vector<int>(kWidth * kHeight, 40);
    }
    bag.Add(kDepthTopic, "sensor_msgs/Image", receive_ns, image);
    bag.Add(kInfoTopic, "sensor_msgs/CameraInfo", receive_ns + f.info_delay_ns,
            testing::CameraInfo(stamp_ns, kOptical, kWidth, kHeight, kFx, f.distortion));
  }
  const fs::path path = dir / name;
  bag.Write(path);
  return path;
}

// The camera model and depth frames the perception ticks saw.
struct ReplayOutcome {
  ReplaySummary summary;
  std::vector<CameraModel> cameras;
  std::vector<DepthFrame> frames;
  std::vector<double> progress_totals_s;
};

ReplayOutcome Replay(const fs::path& bag, const TempDir& dir, const Parameters& parameters = Parameters{},
           double start_s = 0.0, double duration_s = 0.0) {
  ReplayRequest request;
  request.bag_path = bag.string();
  request.out_dir = (dir / "out").string();
  request.start_s = start_s;
  request.duration_s = duration_s;
  ReplayOutcome run;
  ReplayHooks hooks;
  hooks.perception = [&run](const PerceptionTick& tick) {
    run.cameras.push_back(tick.camera);
    run.frames.push_back(tick.depth);
  };
  hooks.progress = [&run](double, double total_s) { run.progress_totals_s.push_back(total_s); };
  run.summary = RunReplay(request, parameters, hooks);
  return run;
}

// The message of the Error (of `kind`) that `body` throws.
std::string ErrorOf(const std::function<void()>& body, ErrorKind kind) {
  try {
    body();
  } catch (const Error& error) {
    EXPECT_EQ(error.kind(), kind) << error.what();
    return error.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

void ExpectRecordedMount(const CameraModel& camera) {
  EXPECT_TRUE(camera.extrinsic_from_tf);
  EXPECT_LT((camera.X_BC.translation() - Eigen::Vector3d(0.10, 0.06, 0.35)).norm(), 1e-9)
      << camera.X_BC.translation().transpose();
  // The optical z axis looks along the base's x.
  EXPECT_LT((camera.X_BC.linear().col(2) - Eigen::Vector3d::UnitX()).norm(), 1e-9);
}

TEST(ReplayRun, CameraModelWaitsForCameraInfoAndTfStaticRecordedAfterTheFirstFrame) {
  TempDir dir;
  const ReplayOutcome run = Replay(WriteFieldBag(dir, FieldBag{}), dir);
  EXPECT_TRUE(run.summary.intrinsics_from_camera_info);
  EXPECT_TRUE(run.summary.extrinsic_from_tf);
  EXPECT_TRUE(run.summary.warnings.empty()) << run.summary.warnings.front();
  // The first tick (with the first frame at kT0) waited; the next detection tick, 33 ms on,
  // had both.
  EXPECT_GE(run.summary.ticks_waiting_for_camera, 1u);
  EXPECT_EQ(run.summary.camera_model_settled_ns, kT0 + 33 * kMs);
  ASSERT_FALSE(run.cameras.empty());
  EXPECT_DOUBLE_EQ(run.cameras.front().intrinsics.fx_px, kFx);
  EXPECT_EQ(run.cameras.front().intrinsics.width_px, kWidth);
  ExpectRecordedMount(run.cameras.front());
}

TEST(ReplayRun, CameraModelFallsBackOnlyAfterModelWait) {
  TempDir dir;
  FieldBag late;
  late.info_delay_ns = 600 * kMs;  // Beyond camera.model_wait_s = 0.5 s below.
  Parameters parameters;
  parameters.camera.model_wait_s = 0.5;
  parameters.camera.width_px = kWidth;
  parameters.camera.height_px = kHeight;
  parameters.camera.cx_px = 24;
  parameters.camera.cy_px = 13.5;
  const ReplayOutcome run = Replay(WriteFieldBag(dir, late), dir, parameters);
  EXPECT_FALSE(run.summary.intrinsics_from_camera_info);
  EXPECT_FALSE(run.summary.extrinsic_from_tf);
  // The first timer tick at or after 500 ms settles: the map update's (every 50 ms).
  EXPECT_EQ(run.summary.camera_model_settled_ns, kT0 + 500 * kMs);
  ASSERT_EQ(run.summary.warnings.size(), 2u);
  EXPECT_EQ(run.summary.warnings[0].rfind("no camera_info on /zed2i/zed_node/depth/camera_info", 0), 0u);
}

TEST(ReplayRun, ChainSplitAcrossTfAndTfStaticIsLookedUpAtTheDepthStamp) {
  TempDir dir;
  FieldBag split;
  split.chain_on_tf = true;
  const ReplayOutcome run = Replay(WriteFieldBag(dir, split), dir);
  EXPECT_TRUE(run.summary.extrinsic_from_tf) << (run.summary.warnings.empty() ? "" : run.summary.warnings[0]);
  ASSERT_FALSE(run.cameras.empty());
  ExpectRecordedMount(run.cameras.front());
}

TEST(ReplayRun, AZeroQuaternionDropsOnlyItsTransform) {
  TempDir dir;
  FieldBag bad;
  bad.bad_transform = true;
  const ReplayOutcome run = Replay(WriteFieldBag(dir, bad), dir);
  const TopicDecodeCounts& statics = run.summary.decode.at("/tf_static");
  EXPECT_EQ(statics.decoded, 1u);
  EXPECT_EQ(statics.skipped.at("invalid transform"), 1u);
  ASSERT_FALSE(run.cameras.empty());
  ExpectRecordedMount(run.cameras.front());
}

TEST(ReplayRun, InfiniteDepthKeepsTooFarAndTooCloseApart) {
  TempDir dir;
  FieldBag ends;
  // Columns 0-15: +inf (too far); 16-31: 2 m; 32-47: -inf (too close).
  ends.depth_m = [](int u, int) { return u < 16 ? kInf : u < 32 ? 2.0f : -kInf; };
  const ReplayOutcome run = Replay(WriteFieldBag(dir, ends), dir);
  ASSERT_FALSE(run.frames.empty());
  const DepthFrame& frame = run.frames.front();
  EXPECT_EQ(frame.at(3, 5), kInf);
  EXPECT_EQ(frame.at(40, 5), -kInf);
  const Parameters defaults;
  const pipeline::DepthSampling sampling = pipeline::MapDepthSampling(defaults.depth, defaults.camera, defaults.map);
  const pipeline::DepthPoints points =
      pipeline::ProjectDepth(frame, run.cameras.front().intrinsics, Eigen::Isometry3d::Identity(), sampling);
  int free_ends = 0, hits = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    // No ray starts from a too-close pixel: a free ray there would clear the near obstacle.
    EXPECT_LT(points.pixel_u[i], 32) << "a ray from a -inf pixel";
    if (points.pixel_u[i] < 16) {
      EXPECT_EQ(points.is_hit[i], 0);
      EXPECT_FLOAT_EQ(points.depth_m[i], static_cast<float>(defaults.map.raycast_max_m));
      ++free_ends;
    } else {
      EXPECT_EQ(points.is_hit[i], 1);
      ++hits;
    }
  }
  EXPECT_GT(free_ends, 0);
  EXPECT_GT(hits, 0);
}

TEST(ReplayRun, TicksWhosePoseIsFromAnotherClockAreSkippedAndCounted) {
  TempDir dir;
  FieldBag skewed;
  skewed.odom_clock_offset_ns = -500 * kMs;  // Odometry stamps lag the camera's by 0.5 s.
  const fs::path bag = WriteFieldBag(dir, skewed);
  const std::string error = ErrorOf([&] { Replay(bag, dir); }, ErrorKind::kInput);
  EXPECT_EQ(error.rfind(bag.string() + ": none of the 15 depth frames on " + kDepthTopic + " could be used: ", 0), 0u)
      << error;
  EXPECT_NE(error.find("a pose more than scheduler.max_pose_gap_s = 0.200000 s from the frame"), std::string::npos)
      << error;

  Parameters tolerant;
  tolerant.scheduler.max_pose_gap_s = 1.0;
  const ReplayOutcome run = Replay(bag, dir, tolerant);
  EXPECT_EQ(run.summary.ticks_pose_too_far, 0u);
  EXPECT_GT(run.summary.map_updates, 0u);

  // The odometry clock is corrected 0.5 s into the run: the frames before are skipped and
  // counted, and the warning names the key and the largest gap (0.475 s: stamp lag 0.5 s
  // less the depth's 30 ms exposure lag less the odometry's own 5 ms).
  FieldBag resynced = skewed;
  resynced.odom_offset_until_ns = kT0 + 500 * kMs;
  const ReplayOutcome some = Replay(WriteFieldBag(dir, resynced, "resynced.bag"), dir);
  EXPECT_GT(some.summary.ticks_pose_too_far, 0u);
  EXPECT_GT(some.summary.map_updates, 0u);
  ASSERT_FALSE(some.summary.warnings.empty());
  EXPECT_NE(some.summary.warnings.back().find("more than scheduler.max_pose_gap_s = 0.200000 s"), std::string::npos)
      << some.summary.warnings.back();
  EXPECT_NEAR(1e-9 * static_cast<double>(some.summary.largest_pose_gap_ns), 0.475, 0.034);
}

TEST(ReplayRun, DistortedCameraInfoIsRefusedNamingTheTopic) {
  TempDir dir;
  FieldBag distorted;
  distorted.distortion = {0.1, -0.05, 0.0, 0.0, 0.0};
  const fs::path bag = WriteFieldBag(dir, distorted);
  EXPECT_EQ(ErrorOf([&] { Replay(bag, dir); }, ErrorKind::kInput),
            bag.string() + ": " + kInfoTopic +
                ": camera_info has plumb_bob distortion D = [0.1, -0.05, 0, 0, 0], but pccbf projects rectified "
                "depth only (expected D all zero: record the camera wrapper's rectified depth and its camera_info)");
}

TEST(ReplayRun, WindowEndsAtTheBagsEnd) {
  TempDir dir;
  FieldBag two_seconds;
  two_seconds.num_frames = 30;  // Depth from 100.0 to 101.93 s; odometry to 102.0 s.
  const fs::path bag = WriteFieldBag(dir, two_seconds);
  const ReplayOutcome run = Replay(bag, dir, Parameters{}, 1.5, 10.0);
  EXPECT_EQ(run.summary.window_end_ns, run.summary.bag_end_ns);
  // The bag runs from 99.8 s (odometry) to 101.967 s: the window is its last 0.667 s.
  const double window_s = 1e-9 * static_cast<double>(run.summary.bag_end_ns - run.summary.window_begin_ns);
  EXPECT_NEAR(window_s, 0.667, 0.001);
  ASSERT_FALSE(run.progress_totals_s.empty());
  EXPECT_NEAR(run.progress_totals_s.back(), window_s, 1e-9);
  // Planner ticks every 0.1 s inside the window only (101.3 to 101.9 s), not for the 10 s asked.
  const std::size_t planner = run.summary.timer_names.size() - 1;
  EXPECT_EQ(run.summary.timer_names[planner], "planner");
  EXPECT_EQ(run.summary.schedule.timer_ticks[planner], 7u);
}

TEST(ReplayRun, ADepthTopicWithNoUsableFrameIsAnInputError) {
  TempDir dir;
  FieldBag mono;
  mono.depth_encoding = "mono8";
  const fs::path bag = WriteFieldBag(dir, mono);
  EXPECT_EQ(ErrorOf([&] { Replay(bag, dir); }, ErrorKind::kInput),
            bag.string() + ": no usable depth frame on " + kDepthTopic + " (15 received, none decoded; first: " +
                kDepthTopic + " at 100.000000000 s: encoding mono8 is a colour encoding, expected 32FC1 or 16UC1); "
                "expected sensor_msgs/Image 32FC1 or 16UC1, or compressedDepth");
}

TEST(ReplayRun, PersonSourceAutoSaysWhatRan) {
  TempDir dir;
  const ReplayOutcome run = Replay(WriteFieldBag(dir, FieldBag{}), dir);
  // No recorded boxes and no colour image: nothing for YOLO-Fusion.
  EXPECT_EQ(run.summary.person_source.source, pipeline::PersonSource::kNone);
  EXPECT_EQ(run.summary.person_source.reason,
            "detector.person_source auto: no recorded boxes and no colour image, so no person boxes");
}

}  // namespace
}  // namespace pccbf::analysis
