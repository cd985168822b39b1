#pragma once

// Bags for the `info` tests, written by the real rosbag C++ API: a small ZED2i-like recording
// with atypical image sizes, and a many-chunk bag for truncation; plus helpers that damage
// copies of bags the way a crash or a full disk does.

#include <rosbag/bag.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>

#include "tests/support/test_support.hpp"

namespace pccbf::testing {

// What WriteZedBag puts in the bag.
struct ZedBagOptions {
  std::string camera = "zed2i";       // The prefix is /<camera>/zed_node/.
  int width_px = 64;                  // Atypical on purpose: 64x36, not 640x360.
  int height_px = 36;
  int num_frames = 6;                 // Depth and colour frames, at frame_rate_hz.
  double frame_rate_hz = 15.0;
  bool raw_color = true;              // bgra8 on rgb/image_rect_color.
  bool compressed_color = false;      // jpeg on rgb/image_rect_color/compressed.
  bool compressed_depth = false;      // compressedDepth PNG instead of raw 32FC1 depth.
  bool camera_info = true;            // rgb/camera_info and depth/camera_info.
  bool odom = true;                   // odom at 30 Hz over the same span.
  bool cmd_vel = false;               // /cmd_vel at 10 Hz.
  bool depth = true;                  // Depth frames at all.
  // How the bag is stored: rosbag's default chunks (768 KB), uncompressed, unless set.
  rosbag::compression::CompressionType compression = rosbag::compression::Uncompressed;
  std::uint32_t chunk_threshold = 0;  // 0: rosbag's default.
  // Changes to frame k's raw depth image or camera_info before it is written (a forged size,
  // NaN intrinsics, stamps out of order), when set.
  std::function<void(int k, sensor_msgs::Image* depth)> edit_depth;
  std::function<void(int k, sensor_msgs::CameraInfo* info)> edit_camera_info;
};

// Frame times: 100 s plus k / frame_rate_hz, built from integer nanoseconds.
inline ros::Time ZedFrameTime(const ZedBagOptions& options, int k) {
  const std::uint64_t period_ns = static_cast<std::uint64_t>(1e9 / options.frame_rate_hz + 0.5);
  ros::Time stamp;
  stamp.fromNSec(100000000000ull + static_cast<std::uint64_t>(k) * period_ns);
  return stamp;
}

// A w x h image of 4-byte pixels (32FC1 or bgra8) with every byte `fill`.
inline sensor_msgs::Image MakeImage(const ros::Time& stamp, const std::string& encoding, int w, int h,
                                    std::uint8_t fill, const std::string& frame_id) {
  sensor_msgs::Image image;
  image.header.stamp = stamp;
  image.header.frame_id = frame_id;
  image.encoding = encoding;
  image.width = w;
  image.height = h;
  image.step = w * 4;
  image.data.assign(static_cast<std::size_t>(image.step) * h, fill);
  return image;
}

inline void WriteZedBag(const std::filesystem::path& path, const ZedBagOptions& options) {
  rosbag::Bag bag(path.string(), rosbag::bagmode::Write);
  bag.setCompression(options.compression);
  if (options.chunk_threshold > 0) bag.setChunkThreshold(options.chunk_threshold);
  const std::string prefix = "/" + options.camera + "/zed_node/";
  const std::string optical_frame = options.camera + "_left_camera_optical_frame";
  const int w = options.width_px;
  const int h = options.height_px;
  for (int k = 0; k < options.num_frames; ++k) {
    const ros::Time stamp = ZedFrameTime(options, k);
    if (!options.depth) {
    } else if (options.compressed_depth) {
      // The compressedDepth layout: a 12-byte config header, then a 16-bit PNG.
      sensor_msgs::CompressedImage depth;
      depth.header.stamp = stamp;
      depth.header.frame_id = optical_frame;
      depth.format = "32FC1; compressedDepth png";
      std::vector<std::uint8_t> png;
      cv::imencode(".png", cv::Mat(h, w, CV_16UC1, cv::Scalar(1000 + k)), png);
      depth.data.assign(12, 0);
      depth.data.insert(depth.data.end(), png.begin(), png.end());
      bag.write(prefix + "depth/depth_registered/compressedDepth", stamp, depth);
    } else {
      sensor_msgs::Image depth = MakeImage(stamp, "32FC1", w, h, 0, optical_frame);
      if (options.edit_depth) options.edit_depth(k, &depth);
      bag.write(prefix + "depth/depth_registered", stamp, depth);
    }
    if (options.raw_color) {
      bag.write(prefix + "rgb/image_rect_color", stamp, MakeImage(stamp, "bgra8", w, h, 128, optical_frame));
    }
    if (options.compressed_color) {
      sensor_msgs::CompressedImage color;
      color.header.stamp = stamp;
      color.format = "jpeg";
      cv::imencode(".jpg", cv::Mat(h, w, CV_8UC3, cv::Scalar(20, 40, 60)), color.data);
      bag.write(prefix + "rgb/image_rect_color/compressed", stamp, color);
    }
    if (options.camera_info) {
      sensor_msgs::CameraInfo info;
      info.header.stamp = stamp;
      info.header.frame_id = optical_frame;
      info.width = w;
      info.height = h;
      info.distortion_model = "plumb_bob";
      // The ZED2i at 640x360 (fx = fy = 264 px, principal point at the centre), scaled to w x h.
      const double f = 264.0 * w / 640.0;
      info.K = {f, 0.0, 0.5 * w, 0.0, f, 0.5 * h, 0.0, 0.0, 1.0};
      if (options.edit_camera_info) options.edit_camera_info(k, &info);
      bag.write(prefix + "rgb/camera_info", stamp, info);
      bag.write(prefix + "depth/camera_info", stamp, info);
    }
  }
  const ros::Time start = ZedFrameTime(options, 0);
  const ros::Time end = ZedFrameTime(options, options.num_frames - 1);
  const auto series = [&](double rate_hz, const auto& write) {
    const std::uint64_t period_ns = static_cast<std::uint64_t>(1e9 / rate_hz + 0.5);
    for (std::uint64_t t = start.toNSec(); t <= end.toNSec(); t += period_ns) {
      ros::Time stamp;
      stamp.fromNSec(t);
      write(stamp);
    }
  };
  if (options.odom) {
    series(30.0, [&](const ros::Time& stamp) {
      nav_msgs::Odometry odom;
      odom.header.stamp = stamp;
      odom.header.frame_id = "odom";
      odom.pose.pose.orientation.w = 1.0;
      bag.write(prefix + "odom", stamp, odom);
    });
  }
  if (options.cmd_vel) {
    series(10.0, [&](const ros::Time& stamp) { bag.write("/cmd_vel", stamp, geometry_msgs::Twist()); });
  }
  tf2_msgs::TFMessage statics;
  geometry_msgs::TransformStamped camera;
  camera.header.stamp = start;
  camera.header.frame_id = "base_link";
  camera.child_frame_id = optical_frame;
  camera.transform.rotation.w = 1.0;
  statics.transforms.push_back(camera);
  bag.write("/tf_static", start, statics);
  bag.close();
}

// A bag of `num_messages` std_msgs/String messages on /chatter, 10 ms apart, in many small
// chunks (each about `chunk_threshold` bytes), compressed as asked.
inline void WriteChunkyBag(const std::filesystem::path& path, int num_messages,
                           rosbag::compression::CompressionType compression,
                           std::uint32_t chunk_threshold = 2000) {
  rosbag::Bag bag(path.string(), rosbag::bagmode::Write);
  bag.setCompression(compression);
  bag.setChunkThreshold(chunk_threshold);
  for (int i = 0; i < num_messages; ++i) {
    std_msgs::String text;
    text.data = "message " + std::to_string(i) + std::string(100, 'x');
    ros::Time stamp;
    stamp.fromNSec(5000000000ull + static_cast<std::uint64_t>(i) * 10000000ull);
    bag.write("/chatter", stamp, text);
  }
  bag.close();
}

inline std::string ReadBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline void WriteBytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Copies the first `size` bytes of `source` to `target`, like a copy that ran out of disk.
inline void CopyPrefix(const std::filesystem::path& source, const std::filesystem::path& target,
                       std::size_t size) {
  WriteBytes(target, ReadBytes(source).substr(0, size));
}

// Zeroes the bag header's index_pos in `bytes`, as a recording that never closed leaves it.
inline std::string WithoutIndexPos(std::string bytes) {
  const std::size_t field = bytes.find("index_pos=");
  if (field == std::string::npos || field > 4096) return bytes;
  bytes.replace(field + 10, 8, std::string(8, '\0'));
  return bytes;
}

// What a recorder that crashed inside the chunk at `open_chunk` leaves of `bytes`: the file ends
// at `next_chunk`, the open chunk's sizes are still 0, and the index was never written.
inline std::string CrashedInsideChunk(std::string bytes, std::size_t open_chunk, std::size_t next_chunk) {
  bytes.resize(next_chunk);
  const std::size_t size_field = bytes.find("size=", open_chunk) + 5;
  bytes.replace(size_field, 4, std::string(4, '\0'));
  const std::uint32_t header_len = static_cast<unsigned char>(bytes[open_chunk]) |
                                   (static_cast<unsigned char>(bytes[open_chunk + 1]) << 8);
  bytes.replace(open_chunk + 4 + header_len, 4, std::string(4, '\0'));
  return WithoutIndexPos(bytes);
}

}  // namespace pccbf::testing
