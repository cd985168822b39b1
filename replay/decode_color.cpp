#include "replay/decode_color.hpp"

#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

#include "common/image_codec.hpp"
#include "replay/internal/image_checks.hpp"
#include "replay/internal/ros_decode.hpp"

namespace pccbf::replay {
namespace {

using internal::FailAt;

// Where B, G and R sit in one pixel of a raw encoding.
struct PixelLayout {
  const char* encoding;
  std::size_t bytes_per_pixel;
  int b, g, r;
};

constexpr PixelLayout kColorLayouts[] = {
    {"bgra8", 4, 0, 1, 2}, {"bgr8", 3, 0, 1, 2}, {"rgb8", 3, 2, 1, 0},
    {"rgba8", 4, 2, 1, 0}, {"mono8", 1, 0, 0, 0},
};

const PixelLayout* FindLayout(const std::string& encoding) {
  for (const PixelLayout& layout : kColorLayouts) {
    if (encoding == layout.encoding) return &layout;
  }
  return nullptr;
}

// "jpeg" or "png" from a CompressedImage format, or empty if it names neither.
std::string CompressionOf(const std::string& format) {
  // compressed_image_transport writes "<encoding>; <jpeg|png> compressed <encoding>".
  const auto split = format.find(';');
  std::string codec = internal::TrimBlanks(split == std::string::npos ? format : format.substr(split + 1));
  codec = codec.substr(0, codec.find(' '));
  if (codec == "jpeg" || codec == "jpg") return "jpeg";
  if (codec == "png") return "png";
  return "";
}

bool EndsWithJpegEndMarker(const std::vector<std::uint8_t>& data) {
  std::size_t end = data.size();
  while (end > 0 && data[end - 1] == 0) --end;  // Some encoders pad after the marker.
  return end >= 2 && data[end - 2] == 0xFF && data[end - 1] == 0xD9;
}

}  // namespace

DecodeResult<ColorFrame> DecodeColorImage(const RawMessage& message) {
  auto ros = internal::DeserializeRos<sensor_msgs::Image>(message);
  if (!ros.ok()) return DecodeResult<ColorFrame>::FailureOf(ros);
  const sensor_msgs::Image& image = ros.value();
  const PixelLayout* layout = FindLayout(image.encoding);
  if (layout == nullptr) {
    const bool is_depth = image.encoding == "32FC1" || image.encoding == "16UC1";
    return FailAt<ColorFrame>(message, DecodeFailure::kInvalid,
                              "encoding " + image.encoding + " is " +
                                  (is_depth ? "a depth" : "an unsupported") +
                                  " encoding, expected bgra8, bgr8, rgb8, rgba8 or mono8");
  }
  ColorFrame frame;
  const std::string layout_error =
      internal::StartFrameFromImage(image, layout->bytes_per_pixel, &frame);
  if (!layout_error.empty()) return FailAt<ColorFrame>(message, DecodeFailure::kInvalid, layout_error);
  frame.bgr.resize(static_cast<std::size_t>(image.width) * image.height * 3);
  std::uint8_t* out = frame.bgr.data();
  for (std::uint32_t v = 0; v < image.height; ++v) {
    const std::uint8_t* pixel = image.data.data() + static_cast<std::size_t>(v) * image.step;
    for (std::uint32_t u = 0; u < image.width; ++u, pixel += layout->bytes_per_pixel, out += 3) {
      out[0] = pixel[layout->b];
      out[1] = pixel[layout->g];
      out[2] = pixel[layout->r];
    }
  }
  return DecodeResult<ColorFrame>::Success(std::move(frame));
}

DecodeResult<ColorFrame> DecodeCompressedColorImage(const RawMessage& message) {
  auto ros = internal::DeserializeRos<sensor_msgs::CompressedImage>(message);
  if (!ros.ok()) return DecodeResult<ColorFrame>::FailureOf(ros);
  const sensor_msgs::CompressedImage& compressed = ros.value();
  const std::string codec = CompressionOf(compressed.format);
  if (codec.empty()) {
    return FailAt<ColorFrame>(message, DecodeFailure::kUnsupported,
                              "unknown compressed format '" + compressed.format +
                                  "', expected jpeg or png");
  }
  const std::string payload =
      codec + " payload of " + std::to_string(compressed.data.size()) + " bytes";
  if (codec == "jpeg" && !EndsWithJpegEndMarker(compressed.data)) {
    return FailAt<ColorFrame>(message, DecodeFailure::kCorruptPayload,
                              payload + " is truncated (no end-of-image marker)");
  }
  Image bgr;
  std::string why;
  if (!DecodeImage(compressed.data.data(), compressed.data.size(), ImageLayout::kBgr8, &bgr, &why)) {
    return FailAt<ColorFrame>(message, DecodeFailure::kCorruptPayload, payload + " cannot be decoded");
  }
  const std::string size_error = internal::CheckImageSize(static_cast<std::uint64_t>(bgr.width_px),
                                                          static_cast<std::uint64_t>(bgr.height_px));
  if (!size_error.empty()) return FailAt<ColorFrame>(message, DecodeFailure::kInvalid, size_error);
  ColorFrame frame;
  frame.width_px = bgr.width_px;
  frame.height_px = bgr.height_px;
  frame.bgr = std::move(bgr.pixels);
  frame.stamp_ns = internal::ToTimeNs(compressed.header.stamp);
  frame.frame_id = compressed.header.frame_id;
  return DecodeResult<ColorFrame>::Success(std::move(frame));
}

DecodeResult<ColorFrame> DecodeColor(const RawMessage& message) {
  return internal::DecodeByType<ColorFrame>(
      message, {{"sensor_msgs/Image", DecodeColorImage},
                {"sensor_msgs/CompressedImage", DecodeCompressedColorImage}});
}

}  // namespace pccbf::replay
