#include "replay/decode_color.hpp"

#include <gtest/gtest.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

#include <cstdlib>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tests/replay/decode_test_bags.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::replay {
namespace {

using testing::RoundTrip;
using testing::TempDir;

constexpr int kWidth = 37;
constexpr int kHeight = 23;
constexpr char kTopic[] = "/zed2i/zed_node/rgb/image_rect_color";
constexpr TimeNs kReceiveNs = 7000000123;  // "7.000000123 s" in messages.

std::string Prefix() { return std::string(kTopic) + " at 7.000000123 s: "; }

// The B, G, R values every test image holds at (u, v): distinct per channel, smooth gradients
// (so that JPEG's loss stays small), red falling where blue rises.
std::uint8_t Blue(int u, int v) { return static_cast<std::uint8_t>(u * 6 + v); }
std::uint8_t Green(int u, int v) { return static_cast<std::uint8_t>(255 - u * 3 - v * 2); }
std::uint8_t Red(int u, int v) { return static_cast<std::uint8_t>(200 - u * 2 - v * 3); }

// A raw image in `encoding` whose channel order follows the encoding, with row padding.
sensor_msgs::Image RawImage(const std::string& encoding, int channels, bool rgb_order) {
  sensor_msgs::Image image;
  image.header.stamp.fromNSec(6999000000);
  image.header.frame_id = "zed2i_left_camera_optical_frame";
  image.width = kWidth;
  image.height = kHeight;
  image.encoding = encoding;
  image.step = kWidth * channels + 5;
  image.data.assign(static_cast<std::size_t>(image.step) * kHeight, 0xAB);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      std::uint8_t* p = &image.data[v * image.step + u * channels];
      if (channels == 1) {
        p[0] = Blue(u, v);
        continue;
      }
      p[0] = rgb_order ? Red(u, v) : Blue(u, v);
      p[1] = Green(u, v);
      p[2] = rgb_order ? Blue(u, v) : Red(u, v);
      if (channels == 4) p[3] = 77;
    }
  }
  return image;
}

cv::Mat BgrMat() {
  cv::Mat bgr(kHeight, kWidth, CV_8UC3);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) bgr.at<cv::Vec3b>(v, u) = {Blue(u, v), Green(u, v), Red(u, v)};
  }
  return bgr;
}

template <typename M>
DecodeResult<ColorFrame> Decode(const M& message) {
  TempDir dir;
  return DecodeColor(RoundTrip(dir / "c.bag", kTopic, kReceiveNs, message));
}

void ExpectPixels(const ColorFrame& frame, bool grey, int tolerance) {
  ASSERT_EQ(frame.width_px, kWidth);
  ASSERT_EQ(frame.height_px, kHeight);
  ASSERT_EQ(frame.bgr.size(), static_cast<std::size_t>(kWidth * kHeight * 3));
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const std::uint8_t* p = &frame.bgr[(v * kWidth + u) * 3];
      const int b = Blue(u, v);
      const int g = grey ? b : Green(u, v);
      const int r = grey ? b : Red(u, v);
      EXPECT_LE(std::abs(p[0] - b), tolerance) << "u " << u << " v " << v;
      EXPECT_LE(std::abs(p[1] - g), tolerance) << "u " << u << " v " << v;
      EXPECT_LE(std::abs(p[2] - r), tolerance) << "u " << u << " v " << v;
    }
  }
}

TEST(DecodeColor, RawEncodingsBecomeBgr) {
  struct Case {
    const char* encoding;
    int channels;
    bool rgb_order;
  };
  for (const Case& c : {Case{"bgra8", 4, false}, Case{"bgr8", 3, false}, Case{"rgb8", 3, true}, Case{"rgba8", 4, true},
                        Case{"mono8", 1, false}}) {
    SCOPED_TRACE(c.encoding);
    const auto result = Decode(RawImage(c.encoding, c.channels, c.rgb_order));
    ASSERT_TRUE(result.ok()) << result.message();
    EXPECT_EQ(result.value().stamp_ns, 6999000000);
    EXPECT_EQ(result.value().frame_id, "zed2i_left_camera_optical_frame");
    ExpectPixels(result.value(), c.channels == 1, 0);
  }
}

sensor_msgs::CompressedImage Compressed(const std::string& format, const std::string& extension) {
  sensor_msgs::CompressedImage message;
  message.header.stamp.fromNSec(6999000001);
  message.header.frame_id = "zed2i_left_camera_optical_frame";
  message.format = format;
  EXPECT_TRUE(cv::imencode(extension, BgrMat(), message.data));
  return message;
}

TEST(DecodeColor, PngIsExact) {
  for (const char* format : {"png", "bgr8; png compressed bgr8", "bgra8; png compressed bgra8"}) {
    SCOPED_TRACE(format);
    const auto result = Decode(Compressed(format, ".png"));
    ASSERT_TRUE(result.ok()) << result.message();
    EXPECT_EQ(result.value().stamp_ns, 6999000001);
    ExpectPixels(result.value(), false, 0);
  }
}

TEST(DecodeColor, JpegIsWithinItsLossTolerance) {
  for (const char* format : {"jpeg", "bgr8; jpeg compressed bgr8", "rgb8; jpeg compressed bgr8"}) {
    SCOPED_TRACE(format);
    const auto result = Decode(Compressed(format, ".jpg"));
    ASSERT_TRUE(result.ok()) << result.message();
    // JPEG at OpenCV's default quality 95 on these gradients stays within 12 levels per pixel
    // (8 seen, at the image border); swapped channels would move red and blue by up to 200.
    ExpectPixels(result.value(), false, 12);
    double total = 0.0;
    for (int v = 0; v < kHeight; ++v) {
      for (int u = 0; u < kWidth; ++u) {
        total += std::abs(result.value().bgr[(v * kWidth + u) * 3 + 2] - Red(u, v));
      }
    }
    EXPECT_LT(total / (kWidth * kHeight), 1.5);  // Mean red error, levels.
  }
}

TEST(DecodeColor, BadImagesAreRejectedWithTheirReason) {
  sensor_msgs::Image depth = RawImage("bgr8", 4, false);
  depth.encoding = "32FC1";
  auto result = Decode(depth);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.failure(), DecodeFailure::kInvalid);
  EXPECT_EQ(result.message(),
            Prefix() + "encoding 32FC1 is a depth encoding, expected bgra8, bgr8, rgb8, rgba8 or mono8");

  sensor_msgs::Image short_data = RawImage("bgr8", 3, false);
  short_data.data.resize(short_data.data.size() - 1);
  result = Decode(short_data);
  EXPECT_EQ(result.message(), Prefix() + "data holds 2667 bytes, expected step 116 x height 23 = 2668");

  sensor_msgs::Image huge = RawImage("mono8", 1, false);
  huge.width = 20000;
  result = Decode(huge);
  EXPECT_EQ(result.message(), Prefix() + "image size 20000x23 px is out of range (1 to 16384 per side)");
}

TEST(DecodeColor, BadCompressedPayloadsAreRejected) {
  sensor_msgs::CompressedImage unknown = Compressed("bgr8; tiff compressed bgr8", ".png");
  auto result = Decode(unknown);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.failure(), DecodeFailure::kUnsupported);
  EXPECT_EQ(result.message(),
            Prefix() + "unknown compressed format 'bgr8; tiff compressed bgr8', expected jpeg or png");

  sensor_msgs::CompressedImage depth_format = Compressed("32FC1; compressedDepth png", ".png");
  result = Decode(depth_format);
  EXPECT_EQ(result.message(), Prefix() +
                                  "unknown compressed format '32FC1; compressedDepth png', "
                                  "expected jpeg or png");

  sensor_msgs::CompressedImage truncated = Compressed("jpeg", ".jpg");
  truncated.data.resize(truncated.data.size() / 2);
  result = Decode(truncated);
  EXPECT_EQ(result.failure(), DecodeFailure::kCorruptPayload);
  EXPECT_EQ(result.message(), Prefix() + "jpeg payload of " + std::to_string(truncated.data.size()) +
                                  " bytes is truncated (no end-of-image marker)");

  sensor_msgs::CompressedImage garbage;
  garbage.format = "jpeg";
  for (int i = 0; i < 300; ++i) garbage.data.push_back(static_cast<std::uint8_t>(i * 13));
  garbage.data[298] = 0xFF;
  garbage.data[299] = 0xD9;
  result = Decode(garbage);
  EXPECT_EQ(result.failure(), DecodeFailure::kCorruptPayload);
  EXPECT_EQ(result.message(),
            Prefix() + "jpeg payload of 300 bytes: neither a PNG nor a JPEG (300 bytes without either signature)");

  sensor_msgs::CompressedImage cut_png = Compressed("png", ".png");
  cut_png.data.resize(cut_png.data.size() - 20);
  result = Decode(cut_png);
  EXPECT_EQ(result.failure(), DecodeFailure::kCorruptPayload);
  EXPECT_EQ(result.message(), Prefix() + "png payload of " + std::to_string(cut_png.data.size()) +
                                  " bytes: a PNG that does not decode (the PNG data ends early)");
}

// The CRC-32 of PNG chunks (ISO 3309), bit by bit: enough for one IHDR.
std::uint32_t PngCrc(const std::uint8_t* bytes, std::size_t size) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) {
    crc ^= bytes[i];
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

void PutBigEndian32(std::uint32_t value, std::uint8_t* out) {
  for (int i = 0; i < 4; ++i) out[i] = static_cast<std::uint8_t>(value >> (24 - 8 * i));
}

// A few hundred bytes whose header claims 100000 x 100000 px (30 GB of BGR) are refused from the
// header, before any pixel memory is allocated: the decode would otherwise throw std::bad_alloc
// or take the machine's memory.
TEST(DecodeColor, AForgedSizeInTheHeaderIsRefusedBeforeAllocating) {
  sensor_msgs::CompressedImage png = Compressed("png", ".png");
  // The IHDR chunk: length at 8, "IHDR" at 12, width and height at 16 and 20, CRC at 29.
  PutBigEndian32(100000, &png.data[16]);
  PutBigEndian32(100000, &png.data[20]);
  PutBigEndian32(PngCrc(&png.data[12], 17), &png.data[29]);
  auto result = Decode(png);
  EXPECT_EQ(result.failure(), DecodeFailure::kCorruptPayload);
  EXPECT_EQ(result.message(), Prefix() + "png payload of " + std::to_string(png.data.size()) +
                                  " bytes: a PNG of 100000x100000 px, over 16384 px per side");

  sensor_msgs::CompressedImage jpeg = Compressed("jpeg", ".jpg");
  // The baseline frame header (FF C0): length, precision, then height and width, big-endian.
  std::size_t sof = 2;
  while (!(jpeg.data[sof] == 0xFF && jpeg.data[sof + 1] == 0xC0)) ++sof;
  for (const std::size_t at : {sof + 5, sof + 7}) {
    jpeg.data[at] = 0xEA;  // 60000 = 0xEA60.
    jpeg.data[at + 1] = 0x60;
  }
  result = Decode(jpeg);
  EXPECT_EQ(result.failure(), DecodeFailure::kCorruptPayload);
  EXPECT_EQ(result.message(), Prefix() + "jpeg payload of " + std::to_string(jpeg.data.size()) +
                                  " bytes: a JPEG of 60000x60000 px, over 16384 px per side");
}

// Found by the colour fuzz target: a 710-byte JPEG whose header claims 9720 x 11714 px, within
// the side limit, took 3.8 s and 340 MB to be refused (libjpeg decoded the whole claimed image,
// warning of missing data). Now its size is refused from the header; a JPEG whose data ends
// before its image does is refused at libjpeg's first warning.
TEST(DecodeColor, AJpegClaimingMorePixelsThanItsDataHoldsIsRefused) {
  sensor_msgs::CompressedImage jpeg = Compressed("jpeg", ".jpg");
  std::size_t sof = 2;
  while (!(jpeg.data[sof] == 0xFF && jpeg.data[sof + 1] == 0xC0)) ++sof;
  sensor_msgs::CompressedImage large = jpeg;
  large.data[sof + 5] = 0x2D;  // Height 11714 = 0x2DC2.
  large.data[sof + 6] = 0xC2;
  large.data[sof + 7] = 0x25;  // Width 9720 = 0x25F8.
  large.data[sof + 8] = 0xF8;
  auto result = Decode(large);
  EXPECT_EQ(result.failure(), DecodeFailure::kCorruptPayload);
  EXPECT_EQ(result.message(), Prefix() + "jpeg payload of " + std::to_string(large.data.size()) +
                                  " bytes: a JPEG of 9720x11714 px, over 16777216 px in all");

  // Twice the rows it holds data for (46 of 23), the end-of-image marker still in place.
  sensor_msgs::CompressedImage taller = jpeg;
  taller.data[sof + 6] = static_cast<std::uint8_t>(2 * kHeight);
  result = Decode(taller);
  EXPECT_EQ(result.failure(), DecodeFailure::kCorruptPayload);
  EXPECT_EQ(result.message().rfind(Prefix() + "jpeg payload of " + std::to_string(taller.data.size()) +
                                       " bytes: a JPEG that does not decode (",
                                   0),
            0u)
      << result.message();
}

// CheckColor, for a run that uses no pixels: a raw image fails exactly as DecodeColor does and
// otherwise gives its stamp, frame and size without pixels; a compressed one is only checked
// up to its end marker (a payload that cannot be decoded passes).
TEST(CheckColor, RejectsWhatDecodeColorRejectsShortOfThePixels) {
  TempDir dir;
  const auto both = [&](const auto& image) {
    const RawMessage message = RoundTrip(dir / "c.bag", kTopic, kReceiveNs, image);
    return std::make_pair(CheckColor(message), DecodeColor(message));
  };
  sensor_msgs::Image depth = RawImage("bgr8", 4, false);
  depth.encoding = "32FC1";
  sensor_msgs::Image short_data = RawImage("bgr8", 3, false);
  short_data.data.resize(short_data.data.size() - 1);
  for (const sensor_msgs::Image& bad : {depth, short_data}) {
    const auto [checked, decoded] = both(bad);
    ASSERT_FALSE(decoded.ok());
    EXPECT_EQ(checked.failure(), decoded.failure());
    EXPECT_EQ(checked.message(), decoded.message());
  }

  const auto [checked, decoded] = both(RawImage("bgra8", 4, false));
  ASSERT_TRUE(checked.ok()) << checked.message();
  EXPECT_EQ(checked.value().stamp_ns, 6999000000);
  EXPECT_EQ(checked.value().frame_id, "zed2i_left_camera_optical_frame");
  EXPECT_EQ(checked.value().width_px, kWidth);
  EXPECT_EQ(checked.value().height_px, kHeight);
  EXPECT_TRUE(checked.value().bgr.empty());
  EXPECT_EQ(decoded.value().bgr.size(), static_cast<std::size_t>(kWidth * kHeight * 3));

  sensor_msgs::CompressedImage truncated = Compressed("jpeg", ".jpg");
  truncated.data.resize(truncated.data.size() / 2);
  EXPECT_EQ(both(truncated).first.failure(), DecodeFailure::kCorruptPayload);
  sensor_msgs::CompressedImage cut_png = Compressed("png", ".png");
  cut_png.data.resize(cut_png.data.size() - 20);
  const auto [unchecked_png, decoded_png] = both(cut_png);
  EXPECT_TRUE(unchecked_png.ok());
  EXPECT_TRUE(unchecked_png.value().bgr.empty());
  EXPECT_EQ(decoded_png.failure(), DecodeFailure::kCorruptPayload);
}

}  // namespace
}  // namespace pccbf::replay
