// Writes the seed corpora of the fuzz targets into DIR/NAME/ (scripts/fuzz --write-seeds puts
// them in tests/fuzz/corpus/): small, valid inputs of each kind, made by the real libraries
// (roscpp serialization, rosbag, libpng, libjpeg) and pccbf's own encoders, so that a fuzzer
// starts from inputs that reach deep into each decoder.
//
//   pccbf_fuzz_write_seeds DIR

#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/String.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "analysis/parameters.hpp"
#include "common/image_codec.hpp"
#include "replay/compressed_depth.hpp"
#include "samples/builtin_scenarios.hpp"
#include "samples/internal/detection_array_message.hpp"

namespace {

namespace fs = std::filesystem;

fs::path g_root;

void WriteSeed(const std::string& target, const std::string& name, const std::string& bytes) {
  fs::create_directories(g_root / target);
  std::ofstream(g_root / target / name, std::ios::binary) << bytes;
}

template <typename M>
std::string Serialized(const M& message) {
  std::string bytes(ros::serialization::serializationLength(message), '\0');
  ros::serialization::OStream stream(reinterpret_cast<std::uint8_t*>(bytes.data()),
                                     static_cast<std::uint32_t>(bytes.size()));
  ros::serialization::serialize(stream, message);
  return bytes;
}

std::string Text(const std::vector<std::uint8_t>& bytes) { return std::string(bytes.begin(), bytes.end()); }

// A 7x5 image (atypical on purpose) of `encoding` with `bytes_per_pixel`, filled with a ramp.
sensor_msgs::Image RawImage(const std::string& encoding, int bytes_per_pixel) {
  sensor_msgs::Image image;
  image.header.stamp.fromNSec(1700000000123456789ull);
  image.header.frame_id = "zed2i_left_camera_optical_frame";
  image.width = 7;
  image.height = 5;
  image.encoding = encoding;
  image.step = image.width * bytes_per_pixel;
  image.data.resize(static_cast<std::size_t>(image.step) * image.height);
  for (std::size_t i = 0; i < image.data.size(); ++i) image.data[i] = static_cast<std::uint8_t>(17 * i);
  return image;
}

sensor_msgs::Image DepthImage32() {
  sensor_msgs::Image image = RawImage("32FC1", 4);
  auto* depth = reinterpret_cast<float*>(image.data.data());
  for (int i = 0; i < 35; ++i) depth[i] = i % 7 == 0 ? std::numeric_limits<float>::quiet_NaN() : 0.5f + 0.25f * i;
  return image;
}

pccbf::DepthFrame DepthFrameOf(const sensor_msgs::Image& image) {
  pccbf::DepthFrame frame;
  frame.width_px = static_cast<int>(image.width);
  frame.height_px = static_cast<int>(image.height);
  const auto* depth = reinterpret_cast<const float*>(image.data.data());
  frame.depth_m.assign(depth, depth + image.width * image.height);
  return frame;
}

sensor_msgs::CompressedImage Compressed(const std::string& format, const std::vector<std::uint8_t>& data) {
  sensor_msgs::CompressedImage image;
  image.header.stamp.fromNSec(1700000000123456789ull);
  image.header.frame_id = "zed2i_left_camera_optical_frame";
  image.format = format;
  image.data = data;
  return image;
}

pccbf::Image ColourImage() {
  pccbf::Image image;
  image.width_px = 7;
  image.height_px = 5;
  image.channels = 3;
  image.pixels.resize(7 * 5 * 3);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = static_cast<std::uint8_t>(29 * i);
  return image;
}

void WriteImageSeeds() {
  const sensor_msgs::Image depth = DepthImage32();
  sensor_msgs::Image millimetres = RawImage("16UC1", 2);
  const pccbf::replay::CompressedDepthImage inverse =
      pccbf::replay::EncodeCompressedDepth(DepthFrameOf(depth), pccbf::replay::CompressedDepthOptions{});
  pccbf::replay::CompressedDepthOptions legacy_options;
  legacy_options.encoding = pccbf::replay::CompressedDepthEncoding::kMillimetres16U;
  const pccbf::replay::CompressedDepthImage legacy =
      pccbf::replay::EncodeCompressedDepth(DepthFrameOf(depth), legacy_options);
  // The depth target: byte 0 even for sensor_msgs/Image, odd for CompressedImage.
  WriteSeed("depth_decoder", "32fc1", std::string(1, '\0') + Serialized(depth));
  WriteSeed("depth_decoder", "16uc1", std::string(1, '\0') + Serialized(millimetres));
  WriteSeed("depth_decoder", "bgra8_on_depth", std::string(1, '\0') + Serialized(RawImage("bgra8", 4)));
  WriteSeed("depth_decoder", "compressed_inverse", "\x01" + Serialized(Compressed(inverse.format, inverse.data)));
  WriteSeed("depth_decoder", "compressed_millimetres", "\x01" + Serialized(Compressed(legacy.format, legacy.data)));
  WriteSeed("compressed_depth", "inverse", inverse.format + "\n" + Text(inverse.data));
  WriteSeed("compressed_depth", "millimetres", legacy.format + "\n" + Text(legacy.data));

  const pccbf::Image colour = ColourImage();
  WriteSeed("color_decoder", "bgra8", std::string(1, '\0') + Serialized(RawImage("bgra8", 4)));
  WriteSeed("color_decoder", "rgb8", std::string(1, '\0') + Serialized(RawImage("rgb8", 3)));
  WriteSeed("color_decoder", "mono8", std::string(1, '\0') + Serialized(RawImage("mono8", 1)));
  WriteSeed("color_decoder", "jpeg", "\x01" + Serialized(Compressed("jpeg", pccbf::EncodeJpeg(colour, 90))));
  WriteSeed("color_decoder", "png",
            "\x01" + Serialized(Compressed("bgr8; png compressed bgr8", pccbf::EncodePng(colour, 6))));
}

void WriteCameraInfoSeeds() {
  sensor_msgs::CameraInfo info;
  info.header.stamp.fromNSec(1700000000123456789ull);
  info.header.frame_id = "zed2i_left_camera_optical_frame";
  info.width = 640;
  info.height = 360;
  info.distortion_model = "plumb_bob";
  info.D = {0.0, 0.0, 0.0, 0.0, 0.0};
  info.K = {264.0, 0.0, 320.5, 0.0, 263.5, 180.25, 0.0, 0.0, 1.0};
  WriteSeed("camera_info", "zed2i_640x360", Serialized(info));
  info.distortion_model = "rational_polynomial";
  info.D = {-0.04, 0.01, 0.0001, -0.0002, 0.0, 0.0, 0.0, 0.0};
  WriteSeed("camera_info", "rational_polynomial", Serialized(info));
}

void WriteDetectionSeeds() {
  namespace detections = pccbf::samples::internal;
  pccbf::Detections2D boxes;
  boxes.stamp_ns = 1700000000123456789;
  boxes.boxes.push_back({101.5, 40.25, 37.0, 88.0, 0.87, 0});
  boxes.boxes.push_back({300.0, 12.0, 20.5, 61.0, 0.4, 56});
  const std::string two = Text(detections::SerializeDetections(boxes, "zed2i_left_camera_frame", 7).bytes);
  WriteSeed("detections", "two_boxes", two);
  WriteSeed("detections", "none", Text(detections::SerializeDetections({}, "", 0).bytes));
  WriteSeed("message_schema", "detection2d_array",
            detections::Detection2DArrayDefinition() + std::string(1, '\0') + two);
  const std::string definition =
      "Header header\nint32 a\nfloat64[3] fixed\nstring[] names\nuint8[] blob\nbool flag\ntime t\n"
      "Inner[] inner\nint8 CONSTANT=3\n"
      "================================================================================\nMSG: fuzz_msgs/Inner\n"
      "duration d\nint64 x\n";
  std::string wire;
  const auto put32 = [&wire](std::uint32_t v) { wire.append(reinterpret_cast<const char*>(&v), 4); };
  put32(1), put32(1700000000), put32(5), put32(1), wire += "x";  // Header.
  put32(static_cast<std::uint32_t>(-4));                         // a.
  wire.append(24, '\0');                                         // fixed.
  put32(2), put32(2), wire += "ab", put32(0);                    // names.
  put32(3), wire += "xyz";                                       // blob.
  wire += '\1';                                                  // flag.
  put32(12), put32(34);                                          // t.
  put32(1), put32(1), put32(2), wire.append(8, '\7');            // inner.
  WriteSeed("message_schema", "nested", definition + std::string(1, '\0') + wire);
}

// Small real bags: what the bag reader's target starts from.
void WriteBagSeeds(const fs::path& scratch) {
  const struct {
    const char* name;
    rosbag::compression::CompressionType compression;
  } kinds[] = {{"uncompressed.bag", rosbag::compression::Uncompressed},
               {"lz4.bag", rosbag::compression::LZ4},
               {"bz2.bag", rosbag::compression::BZ2}};
  for (const auto& kind : kinds) {
    const fs::path path = scratch / kind.name;
    {
      rosbag::Bag bag(path.string(), rosbag::bagmode::Write);
      bag.setCompression(kind.compression);
      bag.setChunkThreshold(300);
      for (int k = 0; k < 4; ++k) {
        ros::Time stamp;
        stamp.fromNSec(1700000000000000000ull + 66666667ull * k);
        sensor_msgs::Image depth = DepthImage32();
        depth.header.stamp = stamp;
        bag.write("/zed2i/zed_node/depth/depth_registered", stamp, depth);
        std_msgs::String text;
        text.data = "frame " + std::to_string(k);
        bag.write("/chatter", stamp + ros::Duration(0, 1000), text);
      }
    }
    std::ifstream in(path, std::ios::binary);
    WriteSeed("bag_reader", kind.name, std::string(std::istreambuf_iterator<char>(in), {}));
  }
}

void WriteYamlSeeds() {
  for (const std::string& name : pccbf::samples::BuiltinScenarioNames()) {
    WriteSeed("scenario", name + ".yaml", pccbf::samples::BuiltinScenarioText(name));
  }
  for (const std::string& name : pccbf::analysis::ProfileNames()) {
    WriteSeed("parameters_yaml", name + ".yaml", pccbf::analysis::ProfileYaml(name));
  }
  WriteSeed("parameters_yaml", "sections.yaml",
            "mpc:\n  horizon: 20\n  goal_x_m: 15.0\ncbf.gamma: 0.5\nrobot: {max_speed_mps: 0.3}\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  g_root = argv[1];
  const fs::path scratch = g_root / ".scratch";
  fs::create_directories(scratch);
  WriteImageSeeds();
  WriteCameraInfoSeeds();
  WriteDetectionSeeds();
  WriteBagSeeds(scratch);
  WriteYamlSeeds();
  fs::remove_all(scratch);
  return 0;
}
