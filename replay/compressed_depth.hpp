#pragma once

/// @file
/// The `compressedDepth` image transport format of image_transport_plugins
/// (compressed_depth_image_transport), both directions, on plain types.
///
/// A payload (sensor_msgs/CompressedImage `data`) is a 12-byte little-endian config header,
/// { int32 format (0 = inverse depth), float32 depthParam[2] }, followed by a 16-bit
/// single-channel PNG. The `format` string names the original encoding and the codec:
/// "32FC1; compressedDepth png", "16UC1; compressedDepth png"; older writers wrote
/// "32FC1; compressedDepth" or only "32FC1" (both PNG).
///
/// - 32FC1 (metres) is quantised as inverse depth. With z0 = depth_quantization and
///   d_max = depth_max_m, A = z0 (z0 + 1) and B = 1 - A / d_max (float32, stored in the header
///   as depthParam = {A, B}); a depth d with 0 < d < d_max is stored as v = A / d + B truncated
///   to uint16 (v >= 1), anything else as v = 0. Decoding gives d = A / (v - B) for v != 0 and
///   "no return" (NaN) for v = 0. The quantisation step grows as d^2 / A: about 1 mm at 1 m
///   and 25 mm at 5 m for the defaults.
/// - 16UC1 (millimetres) is stored unchanged in the PNG; values above d_max in mm become 0.
///   0 means no return.
///
/// Usage (writing a synthetic bag):
/// @code
///   CompressedDepthImage payload = EncodeCompressedDepth(frame, CompressedDepthOptions{});
///   msg.format = payload.format; msg.data = payload.data;
/// @endcode

#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/inputs.hpp"
#include "replay/decode_result.hpp"

namespace pccbf::replay {

/// Which of the codec's two variants a payload holds.
enum class CompressedDepthEncoding {
  kInverseDepth32F,  ///< "32FC1": quantised inverse depth.
  kMillimetres16U,   ///< "16UC1": raw millimetres.
};

/// Settings of the encoder, named as compressed_depth_image_transport's parameters.
struct CompressedDepthOptions {
  CompressedDepthEncoding encoding = CompressedDepthEncoding::kInverseDepth32F;
  /// Depths at or beyond this become "no return" (the codec's depth_max), metres, in (0, 1000].
  double depth_max_m = 10.0;
  /// z0 of the inverse-depth quantisation (the codec's depth_quantization), in [1, 10000].
  double depth_quantization = 100.0;
  /// PNG compression level, 0 (none) to 9 (smallest; the codec's default).
  int png_level = 9;
  /// True: format "<enc>; compressedDepth png" (current writers); false: the legacy
  /// "<enc>; compressedDepth".
  bool use_png_suffix = true;
};

/// A `sensor_msgs/CompressedImage` body: its `format` string and `data` bytes.
struct CompressedDepthImage {
  std::string format;
  std::vector<std::uint8_t> data;
};

/// The inverse-depth quantisation parameters {A, B} the encoder writes in the header.
struct InverseDepthQuantization {
  float a = 0.0f;  ///< depthParam[0] = z0 (z0 + 1).
  float b = 0.0f;  ///< depthParam[1] = 1 - A / d_max.
};

/// A and B for `depth_quantization` z0 and `depth_max_m`, computed in float32 as the codec does.
InverseDepthQuantization ComputeInverseDepthQuantization(double depth_quantization, double depth_max_m);

/// Encodes `frame` (metres, NaN = no return; width_px * height_px values) as the codec does.
/// The frame's stamp and frame_id are not part of the payload.
/// @throws Error (kConfig) if an option is out of its range.
/// @throws Error (kInput) if the frame is empty, over 16384 px per side, or its value count
///   does not match its size.
CompressedDepthImage EncodeCompressedDepth(const DepthFrame& frame, const CompressedDepthOptions& options);

/// Decodes a compressedDepth `format` and `data` into a frame in metres (NaN = no return);
/// stamp and frame_id are left empty. The failure message names what is wrong, without topic
/// (DecodeDepth adds it): an unknown or unsupported format (RVL), a non-depth encoding, a
/// payload too short for its header, a PNG that does not decode or is not 16-bit single
/// channel, an image size of 0 or over 16384 per side.
DecodeResult<DepthFrame> DecodeCompressedDepthPayload(const std::string& format, const std::vector<std::uint8_t>& data);

/// DecodeCompressedDepthPayload for a run that uses no depth values: the same checks of the
/// format and the config header, and of the PNG's signature, channels, bit depth and size as
/// its header (IHDR) states them, but the PNG is not inflated: `depth_m` stays empty and a
/// PNG damaged past its header passes.
DecodeResult<DepthFrame> CheckCompressedDepthPayload(const std::string& format, const std::vector<std::uint8_t>& data);

}  // namespace pccbf::replay
