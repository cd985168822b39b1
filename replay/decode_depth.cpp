#include "replay/decode_depth.hpp"

#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <utility>
#include <vector>

#include "replay/compressed_depth.hpp"
#include "replay/internal/image_checks.hpp"
#include "replay/internal/image_in_place.hpp"
#include "replay/internal/ros_decode.hpp"

namespace pccbf::replay {
namespace {

using internal::FailAt;

// Reads `count` samples of type T from `bytes` (in the byte order `swap` says) into `out`.
template <typename T>
void LoadRow(const std::uint8_t* bytes, std::size_t count, bool swap, T* out) {
  std::memcpy(out, bytes, count * sizeof(T));
  if (!swap) return;
  for (std::size_t i = 0; i < count; ++i) {
    auto* raw = reinterpret_cast<std::uint8_t*>(out + i);
    for (std::size_t k = 0; k < sizeof(T) / 2; ++k) std::swap(raw[k], raw[sizeof(T) - 1 - k]);
  }
}

// Keeps metres and the ZED's +-inf; NaN, zero and negative values become NaN (no return).
float MetresOrNoReturn(float depth_m) {
  return depth_m > 0.0f || std::isinf(depth_m) ? depth_m : std::numeric_limits<float>::quiet_NaN();
}

float MillimetresToMetres(std::uint16_t depth_mm) {
  return depth_mm == 0 ? std::numeric_limits<float>::quiet_NaN() : static_cast<float>(depth_mm / 1000.0);
}

}  // namespace

namespace {

// A raw depth image, converted to metres when `convert` (else `depth_m` stays empty).
DecodeResult<DepthFrame> ReadDepthImage(const RawMessage& message, bool convert) {
  auto read = internal::ReadImageInPlace(message);
  if (!read.ok()) return DecodeResult<DepthFrame>::FailureOf(read);
  const internal::ImageInPlace& image = read.value();
  const sensor_msgs::Image& fields = image.fields;
  const bool is_float = fields.encoding == "32FC1";
  if (!is_float && fields.encoding != "16UC1") {
    const char* kind = internal::IsColorEncoding(fields.encoding) ? "a colour" : "not a depth";
    return FailAt<DepthFrame>(message, DecodeFailure::kInvalid,
                              "encoding " + fields.encoding + " is " + kind + " encoding, expected 32FC1 or 16UC1");
  }
  const std::size_t bytes_per_pixel = is_float ? 4 : 2;
  DepthFrame frame;
  const std::string layout_error = internal::StartFrameFromImage(fields, image.data_size, bytes_per_pixel, &frame);
  if (!layout_error.empty()) return FailAt<DepthFrame>(message, DecodeFailure::kInvalid, layout_error);
  if (!convert) return DecodeResult<DepthFrame>::Success(std::move(frame));
  frame.depth_m.resize(static_cast<std::size_t>(fields.width) * fields.height);
  const bool swap = fields.is_bigendian != 0;
  std::vector<std::uint16_t> millimetres(is_float ? 0 : fields.width);
  for (std::uint32_t v = 0; v < fields.height; ++v) {
    const std::uint8_t* row = image.data + static_cast<std::size_t>(v) * fields.step;
    float* out = frame.depth_m.data() + static_cast<std::size_t>(v) * fields.width;
    if (is_float) {
      LoadRow(row, fields.width, swap, out);
      for (std::uint32_t u = 0; u < fields.width; ++u) out[u] = MetresOrNoReturn(out[u]);
    } else {
      LoadRow(row, fields.width, swap, millimetres.data());
      for (std::uint32_t u = 0; u < fields.width; ++u) out[u] = MillimetresToMetres(millimetres[u]);
    }
  }
  return DecodeResult<DepthFrame>::Success(std::move(frame));
}

// A compressedDepth image, its PNG inflated into metres when `decode` (else only checked).
DecodeResult<DepthFrame> ReadCompressedDepthImage(const RawMessage& message, bool decode) {
  auto ros = internal::DeserializeRos<sensor_msgs::CompressedImage>(message);
  if (!ros.ok()) return DecodeResult<DepthFrame>::FailureOf(ros);
  const sensor_msgs::CompressedImage& compressed = ros.value();
  auto decoded = decode ? DecodeCompressedDepthPayload(compressed.format, compressed.data)
                        : CheckCompressedDepthPayload(compressed.format, compressed.data);
  if (!decoded.ok()) return FailAt<DepthFrame>(message, decoded.failure(), decoded.message());
  DepthFrame& frame = decoded.value();
  frame.stamp_ns = internal::ToTimeNs(compressed.header.stamp);
  frame.frame_id = compressed.header.frame_id;
  return decoded;
}

}  // namespace

DecodeResult<DepthFrame> DecodeDepthImage(const RawMessage& message) { return ReadDepthImage(message, true); }

DecodeResult<DepthFrame> DecodeCompressedDepthImage(const RawMessage& message) {
  return ReadCompressedDepthImage(message, true);
}

DecodeResult<DepthFrame> DecodeDepth(const RawMessage& message) {
  return internal::DecodeByType<DepthFrame>(
      message, {{"sensor_msgs/Image", DecodeDepthImage}, {"sensor_msgs/CompressedImage", DecodeCompressedDepthImage}});
}

DecodeResult<DepthFrame> CheckDepth(const RawMessage& message) {
  return internal::DecodeByType<DepthFrame>(
      message,
      {{"sensor_msgs/Image", [](const RawMessage& m) { return ReadDepthImage(m, false); }},
       {"sensor_msgs/CompressedImage", [](const RawMessage& m) { return ReadCompressedDepthImage(m, false); }}});
}

}  // namespace pccbf::replay
