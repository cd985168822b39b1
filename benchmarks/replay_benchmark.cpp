// Throughput of the replay layer (bag reading, decoding, scheduling, timeline) on 640x360
// 15 Hz ZED2i-like bags, as a multiple of real time, and of reading alone: our bag reader
// beside rosbag's View on the same bag.
//
//   build/benchmarks/pccbf_replay_benchmark [--bag=PATH ...] [benchmark options]
//
// The built-in bags hold 10 s: depth (raw 32FC1 or compressedDepth), jpeg colour, camera_info,
// odometry at 30 Hz and tf_static, all under /zed2i/zed_node/. Each --bag adds the same three
// cases on that bag (e.g. `pccbf sample comparison --out X.bag`, raw bgra8 colour). The counter
// `x_real_time` is seconds of bag (the replay's window, or the bag's span for reading alone)
// per second of wall time, not of the main thread's CPU time: our reader works on a second
// thread too, as in the replay.

#include <benchmark/benchmark.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "analysis/replay_run.hpp"
#include "common/allocation.hpp"
#include "common/image_codec.hpp"
#include "replay/bag_reader.hpp"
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
  const fs::path path =
      fs::temp_directory_path() / (compressed_depth ? "pccbf-bench-compressed-depth.bag" : "pccbf-bench-raw-depth.bag");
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

const std::string& BuiltInBag(bool compressed_depth) {
  static const std::string raw_bag = WriteBag(false);
  static const std::string compressed_bag = WriteBag(true);
  return compressed_depth ? compressed_bag : raw_bag;
}

void Counters(benchmark::State& state, const std::string& bag_path, double seconds) {
  state.counters["x_real_time"] = benchmark::Counter(seconds, benchmark::Counter::kIsRate);
  state.counters["bag_MB"] = static_cast<double>(fs::file_size(bag_path)) / 1e6;
}

// The replay layer with no stages: what `pccbf replay BAG --no-stages` runs after start-up.
void ReplayBag(benchmark::State& state, const std::string& bag_path) {
  cv::setNumThreads(1);
  pccbf::ReuseLargeBuffers();
  pccbf::analysis::ReplayRequest request;
  request.bag_path = bag_path;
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
  Counters(state, bag_path, replayed_s);
}

// Every message's serialized bytes into a buffer of their own, through our reader.
void ReadWithBagReader(benchmark::State& state, const std::string& bag_path) {
  pccbf::ReuseLargeBuffers();
  double read_s = 0.0;
  for (auto _ : state) {
    const pccbf::replay::BagReader reader(bag_path);
    const auto source = reader.Messages({});
    std::size_t bytes = 0;
    for (pccbf::replay::RawMessage message; source->Next(&message);) bytes += message.bytes.size();
    benchmark::DoNotOptimize(bytes);
    read_s += 1e-9 * static_cast<double>(reader.end_ns() - reader.begin_ns());
  }
  Counters(state, bag_path, read_s);
}

// The same through rosbag's View, as the replay read bags before our reader.
void ReadWithRosbagView(benchmark::State& state, const std::string& bag_path) {
  pccbf::ReuseLargeBuffers();
  double read_s = 0.0;
  for (auto _ : state) {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
    rosbag::View view(bag);
    std::vector<std::uint8_t> buffer;
    std::size_t bytes = 0;
    for (const rosbag::MessageInstance& instance : view) {
      buffer.resize(instance.size());
      ros::serialization::OStream stream(buffer.data(), static_cast<std::uint32_t>(buffer.size()));
      instance.write(stream);
      bytes += buffer.size();
    }
    benchmark::DoNotOptimize(bytes);
    read_s += (view.getEndTime() - view.getBeginTime()).toSec();
  }
  Counters(state, bag_path, read_s);
}

void BM_ReplayRaw32FC1DepthJpegColor(benchmark::State& state) { ReplayBag(state, BuiltInBag(false)); }
void BM_ReplayCompressedDepthJpegColor(benchmark::State& state) { ReplayBag(state, BuiltInBag(true)); }
void BM_ReadRaw32FC1DepthWithBagReader(benchmark::State& state) { ReadWithBagReader(state, BuiltInBag(false)); }
void BM_ReadRaw32FC1DepthWithRosbagView(benchmark::State& state) { ReadWithRosbagView(state, BuiltInBag(false)); }

BENCHMARK(BM_ReplayRaw32FC1DepthJpegColor)->Unit(benchmark::kMillisecond)->MinTime(3.0)->UseRealTime();
BENCHMARK(BM_ReplayCompressedDepthJpegColor)->Unit(benchmark::kMillisecond)->MinTime(3.0)->UseRealTime();
BENCHMARK(BM_ReadRaw32FC1DepthWithBagReader)->Unit(benchmark::kMillisecond)->MinTime(3.0)->UseRealTime();
BENCHMARK(BM_ReadRaw32FC1DepthWithRosbagView)->Unit(benchmark::kMillisecond)->MinTime(3.0)->UseRealTime();

// Registers the three cases on each --bag=PATH and removes those arguments.
void RegisterBagArguments(int* argc, char** argv) {
  const std::string flag = "--bag=";
  int kept = 1;
  for (int i = 1; i < *argc; ++i) {
    const std::string argument = argv[i];
    if (argument.compare(0, flag.size(), flag) != 0) {
      argv[kept++] = argv[i];
      continue;
    }
    const std::string path = argument.substr(flag.size());
    const std::string name = fs::path(path).filename().string();
    benchmark::RegisterBenchmark(("BM_Replay/" + name).c_str(), ReplayBag, path)
        ->Unit(benchmark::kMillisecond)
        ->MinTime(3.0)
        ->UseRealTime();
    benchmark::RegisterBenchmark(("BM_ReadWithBagReader/" + name).c_str(), ReadWithBagReader, path)
        ->Unit(benchmark::kMillisecond)
        ->MinTime(3.0)
        ->UseRealTime();
    benchmark::RegisterBenchmark(("BM_ReadWithRosbagView/" + name).c_str(), ReadWithRosbagView, path)
        ->Unit(benchmark::kMillisecond)
        ->MinTime(3.0)
        ->UseRealTime();
  }
  *argc = kept;
}

}  // namespace

int main(int argc, char** argv) {
  RegisterBagArguments(&argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
