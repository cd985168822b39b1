// Throughput of the replay layer (bag reading, decoding, scheduling, timeline) on 640x360
// 15 Hz ZED2i-like bags, as a multiple of real time on one core.
//
//   build/benchmarks/pccbf_replay_benchmark
//
// Each bag holds 10 s: depth (raw 32FC1 or compressedDepth), jpeg colour, camera_info,
// odometry at 30 Hz and tf_static, all under /zed2i/zed_node/. The counter `x_real_time` is
// seconds of bag replayed per second of wall time.

#include <benchmark/benchmark.h>

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>

#include <opencv2/core.hpp>

#include "analysis/replay_run.hpp"
#include "common/allocation.hpp"
#include "common/image_codec.hpp"
#include "replay/compressed_depth.hpp"

namespace {

namespace fs = std::filesystem;
using pccbf::TimeNs;

constexpr int kWidth = 640;
constexpr int kHeight = 360;
constexpr double kRateHz = 15.0;
constexpr double kSeconds = 10.0;

ros::Time At(TimeNs ns) {
  ros::Time time;
  time.fromNSec(static_cast<std::uint64_t>(ns));
  return time;
}

// A floor in the lower half and a wall 3 m ahead, moving slowly: compresses like a real scene.
pccbf::DepthFrame SceneDepth(int frame) {
  pccbf::DepthFrame depth;
  depth.width_px = kWidth;
  depth.height_px = kHeight;
  depth.depth_m.resize(static_cast<std::size_t>(kWidth) * kHeight);
  const double wall_m = 3.0 - 0.01 * frame;
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const double floor_m = v > 180 ? 0.3 * 264.0 / (v - 180) : INFINITY;
      const double d = std::min(wall_m + 0.2 * std::sin(u * 0.02), floor_m);
      depth.depth_m[static_cast<std::size_t>(v) * kWidth + u] = d < 10.0 ? static_cast<float>(d) : NAN;
    }
  }
  return depth;
}

std::string WriteBag(bool compressed_depth) {
  const fs::path path = fs::temp_directory_path() /
                        (compressed_depth ? "pccbf-bench-compressed-depth.bag" : "pccbf-bench-raw-depth.bag");
  rosbag::Bag bag(path.string(), rosbag::bagmode::Write);
  bag.setCompression(rosbag::compression::LZ4);
  const std::string prefix = "/zed2i/zed_node/";
  const TimeNs start_ns = 1'700'000'000'000'000'000;
  const TimeNs period_ns = static_cast<TimeNs>(std::llround(1e9 / kRateHz));
  const int frames = static_cast<int>(kSeconds * kRateHz);

  tf2_msgs::TFMessage statics;
  geometry_msgs::TransformStamped camera;
  camera.header.stamp = At(start_ns);
  camera.header.frame_id = "base_link";
  camera.child_frame_id = "zed2i_left_camera_optical_frame";
  camera.transform.translation.z = 0.3;
  camera.transform.rotation.x = -0.5;
  camera.transform.rotation.y = 0.5;
  camera.transform.rotation.z = -0.5;
  camera.transform.rotation.w = 0.5;
  statics.transforms.push_back(camera);
  bag.write("/tf_static", At(start_ns), statics);

  // Messages are written in receive-time order, as a recorder does: odometry at 30 Hz (two
  // samples per frame period), then the frame's images 20 ms after their stamp.
  const auto write_odometry = [&](TimeNs t) {
    nav_msgs::Odometry odom;
    odom.header.stamp = At(t);
    odom.header.frame_id = "odom";
    odom.child_frame_id = "base_link";
    odom.pose.pose.position.x = 1e-9 * static_cast<double>(t - start_ns);
    odom.pose.pose.orientation.w = 1.0;
    bag.write(prefix + "odom", At(t + 5'000'000), odom);
  };
  pccbf::Image color;
  color.width_px = kWidth;
  color.height_px = kHeight;
  color.channels = 3;
  color.pixels.resize(static_cast<std::size_t>(kWidth) * kHeight * 3);
  for (int frame = 0; frame < frames; ++frame) {
    const TimeNs stamp_ns = start_ns + frame * period_ns;
    write_odometry(stamp_ns);
    write_odometry(stamp_ns + period_ns / 2);
    const ros::Time receive = At(stamp_ns + 20'000'000);  // 20 ms transport delay.
    pccbf::DepthFrame depth = SceneDepth(frame);
    if (compressed_depth) {
      const pccbf::replay::CompressedDepthImage encoded =
          pccbf::replay::EncodeCompressedDepth(depth, pccbf::replay::CompressedDepthOptions{});
      sensor_msgs::CompressedImage message;
      message.header.stamp = At(stamp_ns);
      message.header.frame_id = camera.child_frame_id;
      message.format = encoded.format;
      message.data = encoded.data;
      bag.write(prefix + "depth/depth_registered/compressedDepth", receive, message);
    } else {
      sensor_msgs::Image message;
      message.header.stamp = At(stamp_ns);
      message.header.frame_id = camera.child_frame_id;
      message.encoding = "32FC1";
      message.width = kWidth;
      message.height = kHeight;
      message.step = kWidth * 4;
      message.data.resize(depth.depth_m.size() * 4);
      std::memcpy(message.data.data(), depth.depth_m.data(), message.data.size());
      bag.write(prefix + "depth/depth_registered", receive, message);
    }
    for (int v = 0; v < kHeight; ++v) {
      for (int u = 0; u < kWidth; ++u) {
        std::uint8_t* pixel = color.pixels.data() + 3 * (static_cast<std::size_t>(v) * kWidth + u);
        pixel[0] = static_cast<std::uint8_t>(u / 3 + frame);
        pixel[1] = static_cast<std::uint8_t>(v / 2);
        pixel[2] = static_cast<std::uint8_t>((u * v / 64) % 256);
      }
    }
    sensor_msgs::CompressedImage jpeg;
    jpeg.header.stamp = At(stamp_ns);
    jpeg.header.frame_id = camera.child_frame_id;
    jpeg.format = "bgr8; jpeg compressed bgr8";
    jpeg.data = pccbf::EncodeJpeg(color, 95);  // OpenCV's default quality.
    bag.write(prefix + "rgb/image_rect_color/compressed", receive, jpeg);

    sensor_msgs::CameraInfo info;
    info.header = jpeg.header;
    info.width = kWidth;
    info.height = kHeight;
    info.K = {264.0, 0.0, 320.0, 0.0, 264.0, 180.0, 0.0, 0.0, 1.0};
    bag.write(prefix + "depth/camera_info", receive, info);
    bag.write(prefix + "rgb/camera_info", receive, info);
  }
  bag.close();
  return path.string();
}

void ReplayBag(benchmark::State& state, bool compressed_depth) {
  cv::setNumThreads(1);
  pccbf::ReuseLargeBuffers();
  static const std::string raw_bag = WriteBag(false);
  static const std::string compressed_bag = WriteBag(true);
  pccbf::analysis::ReplayRequest request;
  request.bag_path = compressed_depth ? compressed_bag : raw_bag;
  request.out_dir = (fs::temp_directory_path() / "pccbf-bench-replay").string();
  request.run_stages = false;  // The replay layer alone: reading, decoding, scheduling.
  const pccbf::analysis::ResolvedParameters parameters = pccbf::analysis::ResolveParameters({});
  double replayed_s = 0.0;
  for (auto _ : state) {
    const pccbf::analysis::ReplaySummary summary =
        pccbf::analysis::RunReplay(request, parameters.values(), pccbf::analysis::ReplayHooks{});
    replayed_s += 1e-9 * static_cast<double>(summary.window_end_ns - summary.window_begin_ns);
    benchmark::DoNotOptimize(summary.schedule.events);
  }
  state.counters["x_real_time"] = benchmark::Counter(replayed_s, benchmark::Counter::kIsRate);
  state.counters["bag_MB"] = static_cast<double>(fs::file_size(request.bag_path)) / 1e6;
}

void BM_ReplayRaw32FC1DepthJpegColor(benchmark::State& state) { ReplayBag(state, false); }
void BM_ReplayCompressedDepthJpegColor(benchmark::State& state) { ReplayBag(state, true); }

BENCHMARK(BM_ReplayRaw32FC1DepthJpegColor)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_ReplayCompressedDepthJpegColor)->Unit(benchmark::kMillisecond)->MinTime(3.0);

}  // namespace

BENCHMARK_MAIN();
