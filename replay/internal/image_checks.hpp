#pragma once

// Checks and codec calls shared by the depth and colour decoders. Only replay/ .cpp files
// include this header.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "common/image_codec.hpp"

namespace pccbf::replay::internal {

/// The largest image side accepted, in pixels; anything larger is taken as corrupt.
constexpr int kMaxImageSide = 16384;

/// What a compressed image (colour, compressedDepth) may claim in its header before it is
/// decoded: kMaxImageSide per side and 16.8 Mpx in all, six times a side-by-side ZED2i HD2K pair.
inline constexpr ImageSizeLimit kCompressedImageLimit{kMaxImageSide, std::uint64_t{1} << 24};

/// CheckImageSize, and for a compressed image's claimed size kCompressedImageLimit's pixels.
std::string CheckCompressedImageSize(std::uint64_t width_px, std::uint64_t height_px);

/// Empty when 1 <= width, height <= kMaxImageSide, else the failure text.
std::string CheckImageSize(std::uint64_t width_px, std::uint64_t height_px);

/// Empty when a raw image's row step and data size fit its size and pixel size, else the
/// failure text. Also checks the size (CheckImageSize).
std::string CheckRawImageLayout(std::uint64_t width_px, std::uint64_t height_px, std::uint64_t step,
                                std::size_t bytes_per_pixel, std::size_t data_size);


/// `text` without leading and trailing spaces, tabs and carriage returns.
std::string TrimBlanks(const std::string& text);

/// True for a sensor_msgs colour or grey encoding (rgb*, bgr*, mono*, bayer_*, yuv422, 8UC3,
/// 8UC4): what a colour camera publishes.
bool IsColorEncoding(const std::string& encoding);

}  // namespace pccbf::replay::internal
