#include "replay/decode_color.hpp"

#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

#include "common/image_codec.hpp"
#include "replay/internal/image_checks.hpp"
#include "replay/internal/image_in_place.hpp"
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

// A raw colour image, its pixels converted to BGR when `convert` (else `bgr` stays empty).
DecodeResult<ColorFrame> ReadColorImage(const RawMessage& message, bool convert) {
  auto read = internal::ReadImageInPlace(message);
  if (!read.ok()) return DecodeResult<ColorFrame>::FailureOf(read);
  const internal::ImageInPlace& image = read.value();
  const sensor_msgs::Image& fields = image.fields;
  const PixelLayout* layout = FindLayout(fields.encoding);
  if (layout == nullptr) {
    const bool is_depth = fields.encoding == "32FC1" || fields.encoding == "16UC1";
    return FailAt<ColorFrame>(message, DecodeFailure::kInvalid,
                              "encoding " + fields.encoding + " is " + (is_depth ? "a depth" : "an unsupported") +
                                  " encoding, expected bgra8, bgr8, rgb8, rgba8 or mono8");
  }
  ColorFrame frame;
  const std::string layout_error =
      internal::StartFrameFromImage(fields, image.data_size, layout->bytes_per_pixel, &frame);
  if (!layout_error.empty()) return FailAt<ColorFrame>(message, DecodeFailure::kInvalid, layout_error);
  if (!convert) return DecodeResult<ColorFrame>::Success(std::move(frame));
  frame.bgr.resize(static_cast<std::size_t>(fields.width) * fields.height * 3);
  std::uint8_t* out = frame.bgr.data();
  for (std::uint32_t v = 0; v < fields.height; ++v) {
    const std::uint8_t* pixel = image.data + static_cast<std::size_t>(v) * fields.step;
    for (std::uint32_t u = 0; u < fields.width; ++u, pixel += layout->bytes_per_pixel, out += 3) {
      out[0] = pixel[layout->b];
      out[1] = pixel[layout->g];
      out[2] = pixel[layout->r];
    }
  }
  return DecodeResult<ColorFrame>::Success(std::move(frame));
}

// A compressed colour image, its payload decoded when `decode`; else only the format and a
// JPEG's end marker are checked and the frame has no size or pixels.
DecodeResult<ColorFrame> ReadCompressedColorImage(const RawMessage& message, bool decode) {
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
  ColorFrame frame;
  frame.stamp_ns = internal::ToTimeNs(compressed.header.stamp);
  frame.frame_id = compressed.header.frame_id;
  if (!decode) return DecodeResult<ColorFrame>::Success(std::move(frame));
  Image bgr;
  std::string why;
  if (!DecodeImage(compressed.data.data(), compressed.data.size(), ImageLayout::kBgr8, internal::kCompressedImageLimit, &bgr,
                   &why)) {
    return FailAt<ColorFrame>(message, DecodeFailure::kCorruptPayload, payload + ": " + why);
  }
  const std::string size_error = internal::CheckImageSize(static_cast<std::uint64_t>(bgr.width_px),
                                                          static_cast<std::uint64_t>(bgr.height_px));
  if (!size_error.empty()) return FailAt<ColorFrame>(message, DecodeFailure::kInvalid, size_error);
  frame.width_px = bgr.width_px;
  frame.height_px = bgr.height_px;
  frame.bgr = std::move(bgr.pixels);
  return DecodeResult<ColorFrame>::Success(std::move(frame));
}

}  // namespace

DecodeResult<ColorFrame> DecodeColorImage(const RawMessage& message) { return ReadColorImage(message, true); }

DecodeResult<ColorFrame> DecodeCompressedColorImage(const RawMessage& message) {
  return ReadCompressedColorImage(message, true);
}

DecodeResult<ColorFrame> DecodeColor(const RawMessage& message) {
  return internal::DecodeByType<ColorFrame>(
      message, {{"sensor_msgs/Image", DecodeColorImage},
                {"sensor_msgs/CompressedImage", DecodeCompressedColorImage}});
}

DecodeResult<ColorFrame> CheckColor(const RawMessage& message) {
  return internal::DecodeByType<ColorFrame>(
      message, {{"sensor_msgs/Image", [](const RawMessage& m) { return ReadColorImage(m, false); }},
                {"sensor_msgs/CompressedImage", [](const RawMessage& m) { return ReadCompressedColorImage(m, false); }}});
}

}  // namespace pccbf::replay
