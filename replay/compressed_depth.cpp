#include "replay/compressed_depth.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "common/error.hpp"
#include "common/image_codec.hpp"
#include "replay/internal/image_checks.hpp"

namespace pccbf::replay {
namespace {

constexpr std::size_t kConfigHeaderBytes = 12;
constexpr std::int32_t kInverseDepthFormat = 0;

const char* EncodingName(CompressedDepthEncoding encoding) {
  return encoding == CompressedDepthEncoding::kInverseDepth32F ? "32FC1" : "16UC1";
}

// The uint16 the codec stores for depth `depth_m`: A / d + B truncated, 0 for no return.
std::uint16_t QuantizeInverseDepth(float depth_m, const InverseDepthQuantization& q, float depth_max_m) {
  if (!std::isfinite(depth_m) || depth_m <= 0.0f || depth_m >= depth_max_m) return 0;
  const float value = q.a / depth_m + q.b;
  if (value >= 65535.0f) return 65535;  // Closer than A / 65534 m: the nearest code.
  return static_cast<std::uint16_t>(value);
}

// The uint16 millimetres the 16UC1 variant stores, 0 for no return or beyond the maximum.
std::uint16_t QuantizeMillimetres(float depth_m, std::uint16_t max_mm) {
  if (!std::isfinite(depth_m) || depth_m <= 0.0f) return 0;
  const double mm = std::round(static_cast<double>(depth_m) * 1000.0);
  if (mm > static_cast<double>(max_mm)) return 0;
  return static_cast<std::uint16_t>(mm);
}

template <typename T>
DecodeResult<T> Fail(DecodeFailure failure, const std::string& what) {
  return DecodeResult<T>::Failure(failure, what);
}

// Splits "32FC1; compressedDepth png" into the encoding and whether the codec is PNG.
// Returns the failure text, or empty.
std::string ParseFormat(const std::string& format, std::string* encoding, DecodeFailure* failure) {
  const auto split = format.find(';');
  *encoding = internal::TrimBlanks(format.substr(0, split));
  *failure = DecodeFailure::kUnsupported;
  if (split == std::string::npos) return "";  // Legacy: only the encoding, always PNG.
  const std::string codec = internal::TrimBlanks(format.substr(split + 1));
  if (codec == "compressedDepth" || codec == "compressedDepth png") return "";
  if (codec == "compressedDepth rvl") {
    return "compressedDepth format '" + format + "' uses RVL, which is not supported (expected png)";
  }
  return "unknown compressed depth format '" + format +
         "', expected '32FC1; compressedDepth png' or '16UC1; compressedDepth png'";
}

}  // namespace

InverseDepthQuantization ComputeInverseDepthQuantization(double depth_quantization, double depth_max_m) {
  const float z0 = static_cast<float>(depth_quantization);
  InverseDepthQuantization q;
  q.a = z0 * (z0 + 1.0f);
  q.b = 1.0f - q.a / static_cast<float>(depth_max_m);
  return q;
}

CompressedDepthImage EncodeCompressedDepth(const DepthFrame& frame, const CompressedDepthOptions& options) {
  PCCBF_THROW_UNLESS(
      options.depth_max_m > 0.0 && options.depth_max_m <= 1000.0, kConfig,
      "compressedDepth depth_max_m = " + std::to_string(options.depth_max_m) + ", expected a value in (0, 1000] m");
  PCCBF_THROW_UNLESS(options.depth_quantization >= 1.0 && options.depth_quantization <= 10000.0, kConfig,
                     "compressedDepth depth_quantization = " + std::to_string(options.depth_quantization) +
                         ", expected a value in [1, 10000]");
  PCCBF_THROW_UNLESS(options.png_level >= 0 && options.png_level <= 9, kConfig,
                     "compressedDepth png_level = " + std::to_string(options.png_level) + ", expected 0 to 9");
  const std::string size_error = internal::CheckImageSize(static_cast<std::uint64_t>(std::max(frame.width_px, 0)),
                                                          static_cast<std::uint64_t>(std::max(frame.height_px, 0)));
  PCCBF_THROW_UNLESS(size_error.empty(), kInput, "cannot encode a depth frame: " + size_error);
  const std::size_t count = static_cast<std::size_t>(frame.width_px) * frame.height_px;
  PCCBF_THROW_UNLESS(frame.depth_m.size() == count, kInput,
                     "cannot encode a depth frame: it holds " + std::to_string(frame.depth_m.size()) +
                         " values, expected " + std::to_string(frame.width_px) + " x " +
                         std::to_string(frame.height_px) + " = " + std::to_string(count));

  Image stored;
  stored.width_px = frame.width_px;
  stored.height_px = frame.height_px;
  stored.channels = 1;
  stored.bit_depth = 16;
  stored.pixels.resize(count * 2);
  auto* samples = reinterpret_cast<std::uint16_t*>(stored.pixels.data());
  InverseDepthQuantization q{};
  const bool inverse = options.encoding == CompressedDepthEncoding::kInverseDepth32F;
  if (inverse) {
    q = ComputeInverseDepthQuantization(options.depth_quantization, options.depth_max_m);
  }
  const float depth_max_m = static_cast<float>(options.depth_max_m);
  const auto max_mm = static_cast<std::uint16_t>(std::min(options.depth_max_m * 1000.0, 65535.0));
  for (int v = 0; v < frame.height_px; ++v) {
    std::uint16_t* row = samples + static_cast<std::size_t>(v) * frame.width_px;
    for (int u = 0; u < frame.width_px; ++u) {
      const float depth = frame.at(u, v);
      row[u] = inverse ? QuantizeInverseDepth(depth, q, depth_max_m) : QuantizeMillimetres(depth, max_mm);
    }
  }
  const std::vector<std::uint8_t> png = EncodePng(stored, options.png_level);

  CompressedDepthImage result;
  result.format = std::string(EncodingName(options.encoding)) +
                  (options.use_png_suffix ? "; compressedDepth png" : "; compressedDepth");
  result.data.resize(kConfigHeaderBytes);
  // The codec writes the 32FC1 parameters and leaves them zero for 16UC1.
  std::memcpy(result.data.data(), &kInverseDepthFormat, 4);
  std::memcpy(result.data.data() + 4, &q.a, 4);
  std::memcpy(result.data.data() + 8, &q.b, 4);
  result.data.insert(result.data.end(), png.begin(), png.end());
  return result;
}

namespace {

// The payload's config header, checked: which variant it is and its quantisation.
struct PayloadHeader {
  bool inverse = false;
  InverseDepthQuantization q;
};

DecodeResult<PayloadHeader> ReadPayloadHeader(const std::string& format, const std::vector<std::uint8_t>& data) {
  std::string encoding;
  DecodeFailure failure = DecodeFailure::kNone;
  const std::string format_error = ParseFormat(format, &encoding, &failure);
  if (!format_error.empty()) return Fail<PayloadHeader>(failure, format_error);
  PayloadHeader header;
  header.inverse = encoding == "32FC1";
  if (!header.inverse && encoding != "16UC1") {
    return Fail<PayloadHeader>(DecodeFailure::kInvalid, "compressedDepth encoding '" + encoding +
                                                            "' is not a depth encoding, expected 32FC1 or 16UC1");
  }
  if (data.size() <= kConfigHeaderBytes) {
    return Fail<PayloadHeader>(DecodeFailure::kMalformed, "compressedDepth payload of " + std::to_string(data.size()) +
                                                              " bytes has no PNG after its 12-byte header");
  }
  InverseDepthQuantization& q = header.q;
  std::memcpy(&q.a, data.data() + 4, 4);
  std::memcpy(&q.b, data.data() + 8, 4);
  if (header.inverse && !(std::isfinite(q.a) && std::isfinite(q.b) && q.a > 0.0f)) {
    return Fail<PayloadHeader>(DecodeFailure::kInvalid,
                               "compressedDepth header holds quantisation A = " + std::to_string(q.a) +
                                   ", B = " + std::to_string(q.b) + ", expected finite values with A > 0");
  }
  return DecodeResult<PayloadHeader>::Success(header);
}

std::string ChannelsProblem(int channels, int bit_depth) {
  if (channels == 1 && bit_depth == 16) return "";
  return "compressedDepth PNG holds " + std::to_string(channels) + " channel(s) of " + std::to_string(bit_depth) +
         " bits, expected 1 channel of 16 bits";
}

}  // namespace

DecodeResult<DepthFrame> CheckCompressedDepthPayload(const std::string& format, const std::vector<std::uint8_t>& data) {
  const DecodeResult<PayloadHeader> header = ReadPayloadHeader(format, data);
  if (!header.ok()) return DecodeResult<DepthFrame>::FailureOf(header);
  // A PNG starts with its 8-byte signature and the IHDR chunk: length 13, "IHDR", width and
  // height (big-endian uint32), bit depth, colour type.
  const std::uint8_t* png = data.data() + kConfigHeaderBytes;
  const std::size_t png_size = data.size() - kConfigHeaderBytes;
  if (png_size < 26 || !IsPng(png, png_size) || std::memcmp(png + 12, "IHDR", 4) != 0) {
    return Fail<DepthFrame>(DecodeFailure::kCorruptPayload,
                            "compressedDepth PNG of " + std::to_string(png_size) + " bytes cannot be decoded");
  }
  const auto big_endian = [](const std::uint8_t* bytes) {
    return (std::uint64_t{bytes[0]} << 24) | (std::uint64_t{bytes[1]} << 16) | (std::uint64_t{bytes[2]} << 8) |
           std::uint64_t{bytes[3]};
  };
  constexpr int kChannelsOfColourType[] = {1, 0, 3, 1, 2, 0, 4};
  const int colour_type = png[25];
  const std::string channels_problem =
      ChannelsProblem(colour_type <= 6 ? kChannelsOfColourType[colour_type] : 0, png[24]);
  if (!channels_problem.empty()) return Fail<DepthFrame>(DecodeFailure::kInvalid, channels_problem);
  const std::uint64_t width_px = big_endian(png + 16);
  const std::uint64_t height_px = big_endian(png + 20);
  const std::string size_error = internal::CheckCompressedImageSize(width_px, height_px);
  if (!size_error.empty()) return Fail<DepthFrame>(DecodeFailure::kInvalid, size_error);
  DepthFrame frame;
  frame.width_px = static_cast<int>(width_px);
  frame.height_px = static_cast<int>(height_px);
  return DecodeResult<DepthFrame>::Success(std::move(frame));
}

DecodeResult<DepthFrame> DecodeCompressedDepthPayload(const std::string& format,
                                                      const std::vector<std::uint8_t>& data) {
  // The header and the PNG's size first, so that a forged size allocates nothing.
  const DecodeResult<DepthFrame> checked = CheckCompressedDepthPayload(format, data);
  if (!checked.ok()) return checked;
  const DecodeResult<PayloadHeader> header = ReadPayloadHeader(format, data);
  const bool inverse = header.value().inverse;
  const InverseDepthQuantization& q = header.value().q;
  const std::size_t png_size = data.size() - kConfigHeaderBytes;
  Image stored;
  std::string why;
  if (!DecodeImage(data.data() + kConfigHeaderBytes, png_size, ImageLayout::kAsStored, internal::kCompressedImageLimit, &stored,
                   &why)) {
    return Fail<DepthFrame>(DecodeFailure::kCorruptPayload,
                            "compressedDepth PNG of " + std::to_string(png_size) + " bytes cannot be decoded");
  }
  const std::string channels_problem = ChannelsProblem(stored.channels, stored.bit_depth);
  if (!channels_problem.empty()) return Fail<DepthFrame>(DecodeFailure::kInvalid, channels_problem);
  const std::string size_error = internal::CheckImageSize(static_cast<std::uint64_t>(stored.width_px),
                                                          static_cast<std::uint64_t>(stored.height_px));
  if (!size_error.empty()) return Fail<DepthFrame>(DecodeFailure::kInvalid, size_error);

  DepthFrame frame;
  frame.width_px = stored.width_px;
  frame.height_px = stored.height_px;
  frame.depth_m.resize(static_cast<std::size_t>(stored.width_px) * stored.height_px);
  const float no_return = std::numeric_limits<float>::quiet_NaN();
  const auto* samples = reinterpret_cast<const std::uint16_t*>(stored.pixels.data());
  for (int v = 0; v < stored.height_px; ++v) {
    const std::uint16_t* row = samples + static_cast<std::size_t>(v) * stored.width_px;
    float* out = frame.depth_m.data() + static_cast<std::size_t>(v) * stored.width_px;
    for (int u = 0; u < stored.width_px; ++u) {
      if (row[u] == 0) {
        out[u] = no_return;
      } else if (inverse) {
        const float depth = q.a / (static_cast<float>(row[u]) - q.b);
        out[u] = std::isfinite(depth) && depth > 0.0f ? depth : no_return;
      } else {
        out[u] = static_cast<float>(row[u] / 1000.0);
      }
    }
  }
  return DecodeResult<DepthFrame>::Success(std::move(frame));
}

}  // namespace pccbf::replay
