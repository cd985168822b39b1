#include "replay/decode_depth.hpp"

#include <gtest/gtest.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "replay/compressed_depth.hpp"
#include "tests/replay/decode_test_bags.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::replay {
namespace {

using testing::RoundTrip;
using testing::TempDir;

constexpr int kWidth = 37;
constexpr int kHeight = 23;
constexpr char kTopic[] = "/zed2i/zed_node/depth/depth_registered";
constexpr TimeNs kReceiveNs = 12345678900;  // "12.345678900 s" in messages.
const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

std::string Prefix() { return std::string(kTopic) + " at 12.345678900 s: "; }

// Depth in metres at (u, v) for the test images; a few pixels carry no-return values.
float DepthAt(int u, int v) { return 0.3f + 0.01f * static_cast<float>(u) + 0.1f * v; }

// A kWidth x kHeight image with its data filled with 0xEE, for the builders to overwrite.
sensor_msgs::Image BlankImage(const std::string& encoding, TimeNs stamp_ns, const std::string& frame_id,
                              std::uint32_t step) {
  sensor_msgs::Image image;
  image.header.stamp.fromNSec(static_cast<std::uint64_t>(stamp_ns));
  image.header.frame_id = frame_id;
  image.width = kWidth;
  image.height = kHeight;
  image.encoding = encoding;
  image.step = step;
  image.data.assign(static_cast<std::size_t>(step) * kHeight, 0xEE);
  return image;
}

sensor_msgs::Image FloatDepthImage(std::uint32_t padding_bytes) {
  sensor_msgs::Image image =
      BlankImage("32FC1", 12300000001, "zed2i_left_camera_optical_frame", kWidth * 4 + padding_bytes);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      float d = DepthAt(u, v);
      if (u == 0 && v == 0) d = kNaN;
      if (u == 1 && v == 0) d = 0.0f;
      if (u == 2 && v == 0) d = kInf;
      if (u == 3 && v == 0) d = -kInf;
      if (u == 4 && v == 0) d = -2.0f;
      std::memcpy(&image.data[v * image.step + 4 * u], &d, 4);
    }
  }
  return image;
}

// NaN, 0 and -2 m are no return; +inf (u 2) and -inf (u 3) keep their ZED meanings.
bool IsNoReturnPixel(int u, int v) { return v == 0 && (u <= 1 || u == 4); }

sensor_msgs::Image MillimetreDepthImage(bool big_endian) {
  sensor_msgs::Image image = BlankImage("16UC1", 12300000002, "camera_depth_optical_frame", kWidth * 2);
  image.is_bigendian = big_endian ? 1 : 0;
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const std::uint16_t mm = static_cast<std::uint16_t>((u * 389 + v * 1013) % 20000);
      std::uint8_t* p = &image.data[v * image.step + 2 * u];
      p[big_endian ? 1 : 0] = static_cast<std::uint8_t>(mm & 0xFF);
      p[big_endian ? 0 : 1] = static_cast<std::uint8_t>(mm >> 8);
    }
  }
  return image;
}

TEST(DecodeDepth, Float32MetresWithRowPaddingAndNoReturns) {
  TempDir dir;
  const RawMessage raw = RoundTrip(dir / "d.bag", kTopic, kReceiveNs, FloatDepthImage(12));
  const auto result = DecodeDepth(raw);
  ASSERT_TRUE(result.ok()) << result.message();
  const DepthFrame& frame = result.value();
  EXPECT_EQ(frame.stamp_ns, 12300000001);
  EXPECT_EQ(frame.frame_id, "zed2i_left_camera_optical_frame");
  ASSERT_EQ(frame.width_px, kWidth);
  ASSERT_EQ(frame.height_px, kHeight);
  ASSERT_EQ(frame.depth_m.size(), static_cast<std::size_t>(kWidth * kHeight));
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      if (IsNoReturnPixel(u, v)) {
        EXPECT_TRUE(std::isnan(frame.at(u, v))) << "u " << u << " v " << v;
      } else if (v == 0 && (u == 2 || u == 3)) {
        EXPECT_EQ(frame.at(u, v), u == 2 ? kInf : -kInf) << "u " << u;
      } else {
        EXPECT_EQ(frame.at(u, v), DepthAt(u, v)) << "u " << u << " v " << v;
      }
    }
  }
}

TEST(DecodeDepth, Uint16MillimetresBothByteOrders) {
  for (bool big_endian : {false, true}) {
    TempDir dir;
    const RawMessage raw = RoundTrip(dir / "d.bag", kTopic, kReceiveNs, MillimetreDepthImage(big_endian));
    const auto result = DecodeDepth(raw);
    ASSERT_TRUE(result.ok()) << result.message();
    const DepthFrame& frame = result.value();
    EXPECT_EQ(frame.stamp_ns, 12300000002);
    int num_zero = 0;
    for (int v = 0; v < kHeight; ++v) {
      for (int u = 0; u < kWidth; ++u) {
        const int mm = (u * 389 + v * 1013) % 20000;
        if (mm == 0) {
          EXPECT_TRUE(std::isnan(frame.at(u, v)));
          ++num_zero;
        } else {
          // 16UC1 is millimetres: d = mm / 1000 m.
          EXPECT_EQ(frame.at(u, v), static_cast<float>(mm / 1000.0))
              << "u " << u << " v " << v << " big endian " << big_endian;
        }
      }
    }
    EXPECT_EQ(num_zero, 1);  // (0, 0).
  }
}

TEST(DecodeDepth, CompressedDepthMessageFromTheEncoder) {
  DepthFrame original;
  original.width_px = kWidth;
  original.height_px = kHeight;
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) original.depth_m.push_back(DepthAt(u, v));
  }
  original.depth_m[5] = kNaN;
  const CompressedDepthImage payload = EncodeCompressedDepth(original, CompressedDepthOptions{});
  sensor_msgs::CompressedImage message;
  message.header.stamp.fromNSec(12300000003);
  message.header.frame_id = "zed2i_left_camera_optical_frame";
  message.format = payload.format;
  message.data = payload.data;
  TempDir dir;
  const RawMessage raw = RoundTrip(dir / "d.bag", std::string(kTopic) + "/compressedDepth", kReceiveNs, message);
  const auto result = DecodeDepth(raw);
  ASSERT_TRUE(result.ok()) << result.message();
  EXPECT_EQ(result.value().stamp_ns, 12300000003);
  EXPECT_EQ(result.value().frame_id, "zed2i_left_camera_optical_frame");
  // Checked only (a run without stages): the same stamp, frame and size, and no depths.
  const auto checked = CheckDepth(raw);
  ASSERT_TRUE(checked.ok()) << checked.message();
  EXPECT_EQ(checked.value().stamp_ns, 12300000003);
  EXPECT_EQ(checked.value().frame_id, "zed2i_left_camera_optical_frame");
  EXPECT_EQ(checked.value().width_px, kWidth);
  EXPECT_EQ(checked.value().height_px, kHeight);
  EXPECT_TRUE(checked.value().depth_m.empty());
  // The same values as decoding the payload alone; within one quantisation step of the input.
  const auto direct = DecodeCompressedDepthPayload(payload.format, payload.data);
  ASSERT_TRUE(direct.ok());
  for (std::size_t i = 0; i < original.depth_m.size(); ++i) {
    const float d = original.depth_m[i];
    const float back = result.value().depth_m[i];
    if (std::isnan(d)) {
      EXPECT_TRUE(std::isnan(back));
      continue;
    }
    EXPECT_EQ(back, direct.value().depth_m[i]);
    EXPECT_NEAR(back, d, d * d / (10100.0 - d) * 1.0001 + 1e-6) << "pixel " << i;
  }
}

// Decodes `image` written to the depth topic and returns the failure message, which checking
// it without decoding (CheckDepth) gives too.
template <typename M>
std::string FailureOf(const M& message, DecodeFailure expected) {
  TempDir dir;
  const RawMessage raw = RoundTrip(dir / "d.bag", kTopic, kReceiveNs, message);
  const auto result = DecodeDepth(raw);
  EXPECT_FALSE(result.ok());
  EXPECT_EQ(result.failure(), expected) << result.message();
  const auto checked = CheckDepth(raw);
  EXPECT_EQ(checked.failure(), expected) << checked.message();
  EXPECT_EQ(checked.message(), result.message());
  return result.message();
}

TEST(DecodeDepth, ColourImageOnTheDepthTopicIsRejected) {
  sensor_msgs::Image image = FloatDepthImage(0);
  image.encoding = "bgra8";
  EXPECT_EQ(FailureOf(image, DecodeFailure::kInvalid),
            Prefix() + "encoding bgra8 is a colour encoding, expected 32FC1 or 16UC1");
  image.encoding = "64FC1";
  EXPECT_EQ(FailureOf(image, DecodeFailure::kInvalid),
            Prefix() + "encoding 64FC1 is not a depth encoding, expected 32FC1 or 16UC1");
}

TEST(DecodeDepth, InconsistentSizesAreRejected) {
  sensor_msgs::Image image = FloatDepthImage(0);
  image.data.pop_back();
  EXPECT_EQ(FailureOf(image, DecodeFailure::kInvalid),
            Prefix() + "data holds 3403 bytes, expected step 148 x height 23 = 3404");

  image = FloatDepthImage(0);
  image.step = kWidth * 4 - 4;
  image.data.resize(static_cast<std::size_t>(image.step) * kHeight);
  EXPECT_EQ(FailureOf(image, DecodeFailure::kInvalid),
            Prefix() + "step 144 bytes is less than width 37 x 4 bytes per pixel = 148");

  image = FloatDepthImage(0);
  image.width = 0;
  EXPECT_EQ(FailureOf(image, DecodeFailure::kInvalid),
            Prefix() + "image size 0x23 px is out of range (1 to 16384 per side)");

  image = FloatDepthImage(0);
  image.height = 16385;
  EXPECT_EQ(FailureOf(image, DecodeFailure::kInvalid),
            Prefix() + "image size 37x16385 px is out of range (1 to 16384 per side)");
}

TEST(DecodeDepth, WrongTypesAreRejected) {
  sensor_msgs::CameraInfo info;
  EXPECT_EQ(FailureOf(info, DecodeFailure::kWrongType),
            Prefix() +
                "type sensor_msgs/CameraInfo, expected sensor_msgs/Image or "
                "sensor_msgs/CompressedImage");

  // Declared sensor_msgs/Image, but with another MD5 (another version of the type).
  testing::HandMadeMessage fake = testing::WithBytes<sensor_msgs::Image>(testing::Serialize(FloatDepthImage(0)));
  fake.md5sum = "0123456789abcdef0123456789abcdef";
  EXPECT_EQ(FailureOf(fake, DecodeFailure::kWrongType),
            Prefix() +
                "MD5 0123456789abcdef0123456789abcdef does not match sensor_msgs/Image "
                "(060021388200f6f0f447d0fcd9c64743)");
}

TEST(DecodeDepth, DamagedBytesAreRejectedWithoutReadingPastTheEnd) {
  const std::vector<std::uint8_t> bytes = testing::Serialize(FloatDepthImage(0));
  // Header 47 bytes (frame_id of 31), height, width: the encoding's length is at 55..58.
  std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + 60);
  EXPECT_EQ(FailureOf(testing::WithBytes<sensor_msgs::Image>(cut), DecodeFailure::kMalformed),
            Prefix() + "the message ends inside string encoding (at byte 59 of 60)");
  cut.assign(bytes.begin(), bytes.begin() + 100);  // The data length (3404) is at 69..72.
  EXPECT_EQ(FailureOf(testing::WithBytes<sensor_msgs::Image>(cut), DecodeFailure::kMalformed),
            Prefix() + "array data claims 3404 elements but only 27 bytes remain");

  // The data array's length prefix sits 4 bytes before the pixel bytes; claim 4 GB.
  std::vector<std::uint8_t> huge = bytes;
  const std::size_t data_length_at = bytes.size() - 3404 - 4;
  for (int i = 0; i < 4; ++i) huge[data_length_at + i] = 0xFF;
  EXPECT_EQ(FailureOf(testing::WithBytes<sensor_msgs::Image>(huge), DecodeFailure::kMalformed),
            Prefix() + "array data claims 4294967295 elements but only 3404 bytes remain");

  std::vector<std::uint8_t> longer = bytes;
  longer.push_back(7);
  EXPECT_EQ(FailureOf(testing::WithBytes<sensor_msgs::Image>(longer), DecodeFailure::kMalformed),
            Prefix() + "1 bytes are left over after the sensor_msgs/Image message");
}

TEST(DecodeDepth, CompressedDepthFailuresNameTopicAndTime) {
  sensor_msgs::CompressedImage message;
  message.format = "32FC1; compressedDepth rvl";
  message.data.assign(40, 1);
  EXPECT_EQ(FailureOf(message, DecodeFailure::kUnsupported),
            Prefix() +
                "compressedDepth format '32FC1; compressedDepth rvl' uses RVL, which is not "
                "supported (expected png)");
}

}  // namespace
}  // namespace pccbf::replay
