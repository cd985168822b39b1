#pragma once

// Checks and codec calls shared by the depth and colour decoders. Only replay/ .cpp files
// include this header.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace pccbf::replay::internal {

/// The largest image side accepted, in pixels; anything larger is taken as corrupt.
constexpr int kMaxImageSide = 16384;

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
