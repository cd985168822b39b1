#include "replay/compressed_depth.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/error.hpp"

namespace pccbf::replay {
namespace {

constexpr int kWidth = 37;
constexpr int kHeight = 23;
const float kNaN = std::numeric_limits<float>::quiet_NaN();

// A 37x23 frame of depths from 0.31 m to about 12 m, with no-return pixels of every kind.
DepthFrame TestFrame() {
  DepthFrame frame;
  frame.width_px = kWidth;
  frame.height_px = kHeight;
  frame.depth_m.resize(kWidth * kHeight);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      frame.depth_m[v * kWidth + u] = 0.31f + 0.0137f * static_cast<float>(u * kHeight + v);
    }
  }
  frame.depth_m[0] = kNaN;
  frame.depth_m[1] = 0.0f;
  frame.depth_m[2] = std::numeric_limits<float>::infinity();
  frame.depth_m[3] = -1.5f;
  frame.depth_m[4] = 10.0f;  // Exactly depth_max: no return for the codec.
  return frame;
}

// The codec's header: int32 format 0, float32 A, float32 B.
std::vector<std::uint8_t> Header(float a, float b) {
  std::vector<std::uint8_t> header(12, 0);
  std::memcpy(header.data() + 4, &a, 4);
  std::memcpy(header.data() + 8, &b, 4);
  return header;
}

std::vector<std::uint8_t> PngOf(const cv::Mat& image) {
  std::vector<std::uint8_t> png;
  EXPECT_TRUE(cv::imencode(".png", image, png));
  return png;
}

std::vector<std::uint8_t> Payload(float a, float b, const cv::Mat& image) {
  std::vector<std::uint8_t> data = Header(a, b);
  const std::vector<std::uint8_t> png = PngOf(image);
  data.insert(data.end(), png.begin(), png.end());
  return data;
}

cv::Mat StoredPng(const CompressedDepthImage& payload) {
  const std::vector<std::uint8_t> png(payload.data.begin() + 12, payload.data.end());
  return cv::imdecode(png, cv::IMREAD_UNCHANGED);
}

TEST(CompressedDepth, QuantizationParametersFollowTheCodec) {
  // A = z0 (z0 + 1) = 100 * 101; B = 1 - A / d_max = 1 - 10100 / 10.
  const InverseDepthQuantization q = ComputeInverseDepthQuantization(100.0, 10.0);
  EXPECT_EQ(q.a, 10100.0f);
  EXPECT_EQ(q.b, -1009.0f);
}

TEST(CompressedDepth, EncoderStoresTheCodecsInverseDepthValues) {
  const DepthFrame frame = TestFrame();
  const CompressedDepthImage payload = EncodeCompressedDepth(frame, CompressedDepthOptions{});
  EXPECT_EQ(payload.format, "32FC1; compressedDepth png");
  ASSERT_GT(payload.data.size(), 12u);
  std::int32_t format = -1;
  float a = 0.0f;
  float b = 0.0f;
  std::memcpy(&format, payload.data.data(), 4);
  std::memcpy(&a, payload.data.data() + 4, 4);
  std::memcpy(&b, payload.data.data() + 8, 4);
  EXPECT_EQ(format, 0);
  EXPECT_EQ(a, 10100.0f);
  EXPECT_EQ(b, -1009.0f);
  const cv::Mat stored = StoredPng(payload);
  ASSERT_EQ(stored.type(), CV_16UC1);
  ASSERT_EQ(stored.cols, kWidth);
  ASSERT_EQ(stored.rows, kHeight);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const float d = frame.at(u, v);
      // The codec: v = A / d + B truncated, for 0 < d < d_max; 0 otherwise.
      const std::uint16_t expected =
          (std::isfinite(d) && d > 0.0f && d < 10.0f) ? static_cast<std::uint16_t>(a / d + b) : 0;
      EXPECT_EQ(stored.at<std::uint16_t>(v, u), expected) << "u " << u << " v " << v;
    }
  }
}

TEST(CompressedDepth, DecoderInvertsAnIndependentlyBuiltPayload) {
  // Stored values chosen directly, including 0 (no return) and the extremes 1 and 65535.
  const float a = 10100.0f;
  const float b = -1009.0f;
  cv::Mat stored(kHeight, kWidth, CV_16UC1);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      stored.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>((u * 977 + v * 131) % 30000);
    }
  }
  stored.at<std::uint16_t>(0, 1) = 1;
  stored.at<std::uint16_t>(0, 2) = 65535;
  const auto decoded = DecodeCompressedDepthPayload("32FC1; compressedDepth png", Payload(a, b, stored));
  ASSERT_TRUE(decoded.ok()) << decoded.message();
  const DepthFrame& frame = decoded.value();
  ASSERT_EQ(frame.width_px, kWidth);
  ASSERT_EQ(frame.height_px, kHeight);
  int num_no_return = 0;
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const std::uint16_t value = stored.at<std::uint16_t>(v, u);
      if (value == 0) {
        EXPECT_TRUE(std::isnan(frame.at(u, v))) << "u " << u << " v " << v;
        ++num_no_return;
      } else {
        // d = A / (v - B), in float32 as the codec computes it.
        EXPECT_EQ(frame.at(u, v), a / (static_cast<float>(value) - b)) << "u " << u << " v " << v;
      }
    }
  }
  EXPECT_GE(num_no_return, 1);
  EXPECT_FLOAT_EQ(frame.at(1, 0), 10100.0f / 1010.0f);  // Code 1 is just below d_max = 10 m.
}

TEST(CompressedDepth, RoundTripErrorStaysWithinOneQuantisationStep) {
  const DepthFrame frame = TestFrame();
  const CompressedDepthOptions options;
  const auto decoded =
      DecodeCompressedDepthPayload("32FC1; compressedDepth png", EncodeCompressedDepth(frame, options).data);
  ASSERT_TRUE(decoded.ok()) << decoded.message();
  const double a = 10100.0;
  for (int i = 0; i < kWidth * kHeight; ++i) {
    const float d = frame.depth_m[i];
    const float back = decoded.value().depth_m[i];
    if (!(std::isfinite(d) && d > 0.0f && d < 10.0f)) {
      EXPECT_TRUE(std::isnan(back)) << "pixel " << i << " depth " << d;
      continue;
    }
    // Truncation keeps d <= decoded < d A / (A - d), an error below d^2 / (A - d).
    EXPECT_GE(back, d * (1.0f - 1e-6f)) << "pixel " << i;
    EXPECT_LT(back - d, d * d / (a - d) * 1.0001 + 1e-6) << "pixel " << i;
  }
}

TEST(CompressedDepth, MillimetreVariantRoundTripsExactly) {
  DepthFrame frame;
  frame.width_px = kWidth;
  frame.height_px = kHeight;
  for (int i = 0; i < kWidth * kHeight; ++i) {
    const int mm = (i * 53) % 12000;  // 0 .. 11.999 m; above 10 m becomes no return.
    frame.depth_m.push_back(mm == 0 ? kNaN : static_cast<float>(mm / 1000.0));
  }
  CompressedDepthOptions options;
  options.encoding = CompressedDepthEncoding::kMillimetres16U;
  const CompressedDepthImage payload = EncodeCompressedDepth(frame, options);
  EXPECT_EQ(payload.format, "16UC1; compressedDepth png");
  EXPECT_EQ(std::vector<std::uint8_t>(payload.data.begin(), payload.data.begin() + 12),
            std::vector<std::uint8_t>(12, 0));
  const cv::Mat stored = StoredPng(payload);
  ASSERT_EQ(stored.type(), CV_16UC1);
  const auto decoded = DecodeCompressedDepthPayload(payload.format, payload.data);
  ASSERT_TRUE(decoded.ok()) << decoded.message();
  for (int i = 0; i < kWidth * kHeight; ++i) {
    const int mm = (i * 53) % 12000;
    const int u = i % kWidth;
    const int v = i / kWidth;
    const int expected_mm = mm > 10000 ? 0 : mm;
    EXPECT_EQ(stored.at<std::uint16_t>(v, u), expected_mm) << "pixel " << i;
    if (expected_mm == 0) {
      EXPECT_TRUE(std::isnan(decoded.value().depth_m[i])) << "pixel " << i;
    } else {
      EXPECT_EQ(decoded.value().depth_m[i], static_cast<float>(mm / 1000.0)) << "pixel " << i;
    }
  }
}

TEST(CompressedDepth, LegacyFormatStringsDecodeAsPng) {
  const DepthFrame frame = TestFrame();
  CompressedDepthOptions options;
  options.use_png_suffix = false;
  const CompressedDepthImage payload = EncodeCompressedDepth(frame, options);
  EXPECT_EQ(payload.format, "32FC1; compressedDepth");
  const auto current = DecodeCompressedDepthPayload("32FC1; compressedDepth png", payload.data);
  ASSERT_TRUE(current.ok());
  for (const char* format : {"32FC1; compressedDepth", "32FC1", " 32FC1 ;compressedDepth png"}) {
    const auto legacy = DecodeCompressedDepthPayload(format, payload.data);
    ASSERT_TRUE(legacy.ok()) << format << ": " << legacy.message();
    for (int i = 0; i < kWidth * kHeight; ++i) {
      const float x = current.value().depth_m[i];
      const float y = legacy.value().depth_m[i];
      EXPECT_TRUE((std::isnan(x) && std::isnan(y)) || x == y) << format << " pixel " << i;
    }
  }
}

TEST(CompressedDepth, BadPayloadsFailWithTheirReason) {
  cv::Mat stored(kHeight, kWidth, CV_16UC1, cv::Scalar(500));
  const std::vector<std::uint8_t> good = Payload(10100.0f, -1009.0f, stored);
  struct Case {
    std::string format;
    std::vector<std::uint8_t> data;
    DecodeFailure failure;
    std::string message;
  };
  std::vector<std::uint8_t> garbage = Header(10100.0f, -1009.0f);
  for (int i = 0; i < 200; ++i) garbage.push_back(static_cast<std::uint8_t>(i * 7));
  std::vector<std::uint8_t> truncated(good.begin(), good.begin() + good.size() / 2);
  const std::vector<std::uint8_t> eight_bit =
      Payload(10100.0f, -1009.0f, cv::Mat(kHeight, kWidth, CV_8UC1, cv::Scalar(9)));
  // A PNG header forged to 100000 x 100000 (20 GB of 16-bit samples): refused from the header,
  // before libpng allocates a row (the IHDR's width and height are at 16 and 20 of the PNG).
  std::vector<std::uint8_t> forged = good;
  for (const std::size_t at : {12 + 16, 12 + 20}) {
    const std::uint8_t side[4] = {0x00, 0x01, 0x86, 0xA0};  // 100000, big-endian.
    std::copy(side, side + 4, forged.begin() + static_cast<std::ptrdiff_t>(at));
  }
  // 8192 x 4096: each side within the limit, 33.5 Mpx in all, from 200 bytes of PNG.
  std::vector<std::uint8_t> many_pixels = good;
  const std::uint8_t wide[8] = {0x00, 0x00, 0x20, 0x00, 0x00, 0x00, 0x10, 0x00};
  std::copy(wide, wide + 8, many_pixels.begin() + 12 + 16);
  const std::vector<Case> cases = {
      {"32FC1; compressedDepth rvl", good, DecodeFailure::kUnsupported,
       "compressedDepth format '32FC1; compressedDepth rvl' uses RVL, which is not supported "
       "(expected png)"},
      {"32FC1; compressedDepth jpeg", good, DecodeFailure::kUnsupported,
       "unknown compressed depth format '32FC1; compressedDepth jpeg', expected "
       "'32FC1; compressedDepth png' or '16UC1; compressedDepth png'"},
      {"bgr8; compressedDepth png", good, DecodeFailure::kInvalid,
       "compressedDepth encoding 'bgr8' is not a depth encoding, expected 32FC1 or 16UC1"},
      {"32FC1; compressedDepth png", Header(1.0f, 0.0f), DecodeFailure::kMalformed,
       "compressedDepth payload of 12 bytes has no PNG after its 12-byte header"},
      {"32FC1; compressedDepth png", garbage, DecodeFailure::kCorruptPayload,
       "compressedDepth PNG of 200 bytes cannot be decoded"},
      {"32FC1; compressedDepth png", truncated, DecodeFailure::kCorruptPayload,
       "compressedDepth PNG of " + std::to_string(truncated.size() - 12) + " bytes cannot be decoded"},
      {"32FC1; compressedDepth png", eight_bit, DecodeFailure::kInvalid,
       "compressedDepth PNG holds 1 channel(s) of 8 bits, expected 1 channel of 16 bits"},
      {"32FC1; compressedDepth png", forged, DecodeFailure::kInvalid,
       "image size 100000x100000 px is out of range (1 to 16384 per side)"},
      {"32FC1; compressedDepth png", many_pixels, DecodeFailure::kInvalid,
       "image size 8192x4096 px is over 16777216 px in all, too large for its payload"},
  };
  for (const Case& c : cases) {
    const auto result = DecodeCompressedDepthPayload(c.format, c.data);
    ASSERT_FALSE(result.ok()) << c.format;
    EXPECT_EQ(result.failure(), c.failure) << c.message;
    EXPECT_EQ(result.message(), c.message);
    // The check without inflating finds the same, except damage past the PNG's header.
    const auto checked = CheckCompressedDepthPayload(c.format, c.data);
    if (&c.data == &cases[5].data) {
      ASSERT_TRUE(checked.ok()) << checked.message();
      EXPECT_EQ(checked.value().width_px, kWidth);
      EXPECT_EQ(checked.value().height_px, kHeight);
      EXPECT_TRUE(checked.value().depth_m.empty());
      continue;
    }
    ASSERT_FALSE(checked.ok()) << c.format;
    EXPECT_EQ(checked.failure(), c.failure);
    EXPECT_EQ(checked.message(), c.message);
  }
  std::vector<std::uint8_t> nan_header = good;
  std::memcpy(nan_header.data() + 4, &kNaN, 4);
  const auto nan_result = DecodeCompressedDepthPayload("32FC1; compressedDepth png", nan_header);
  ASSERT_FALSE(nan_result.ok());
  EXPECT_EQ(nan_result.failure(), DecodeFailure::kInvalid);
  EXPECT_EQ(nan_result.message().rfind("compressedDepth header holds quantisation A = nan", 0), 0u)
      << nan_result.message();
}

TEST(CompressedDepth, EncoderRejectsBadOptionsAndFrames) {
  const DepthFrame frame = TestFrame();
  CompressedDepthOptions options;
  options.depth_max_m = 0.0;
  try {
    EncodeCompressedDepth(frame, options);
    FAIL() << "expected a config error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kConfig);
    EXPECT_EQ(std::string(e.what()), "compressedDepth depth_max_m = 0.000000, expected a value in (0, 1000] m");
  }
  DepthFrame short_frame = frame;
  short_frame.depth_m.pop_back();
  try {
    EncodeCompressedDepth(short_frame, CompressedDepthOptions{});
    FAIL() << "expected an input error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    EXPECT_EQ(std::string(e.what()), "cannot encode a depth frame: it holds 850 values, expected 37 x 23 = 851");
  }
}

}  // namespace
}  // namespace pccbf::replay
