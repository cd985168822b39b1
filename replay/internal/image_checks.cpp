#include "replay/internal/image_checks.hpp"

namespace pccbf::replay::internal {

std::string CheckImageSize(std::uint64_t width_px, std::uint64_t height_px) {
  const auto in_range = [](std::uint64_t side) {
    return side >= 1 && side <= static_cast<std::uint64_t>(kMaxImageSide);
  };
  if (in_range(width_px) && in_range(height_px)) return "";
  return "image size " + std::to_string(width_px) + "x" + std::to_string(height_px) +
         " px is out of range (1 to " + std::to_string(kMaxImageSide) + " per side)";
}

std::string CheckCompressedImageSize(std::uint64_t width_px, std::uint64_t height_px) {
  std::string size_error = CheckImageSize(width_px, height_px);
  if (!size_error.empty() || width_px * height_px <= kCompressedImageLimit.max_pixels) return size_error;
  return "image size " + std::to_string(width_px) + "x" + std::to_string(height_px) + " px is over " +
         std::to_string(kCompressedImageLimit.max_pixels) + " px in all, too large for its payload";
}

std::string CheckRawImageLayout(std::uint64_t width_px, std::uint64_t height_px, std::uint64_t step,
                                std::size_t bytes_per_pixel, std::size_t data_size) {
  std::string size_error = CheckImageSize(width_px, height_px);
  if (!size_error.empty()) return size_error;
  const std::uint64_t row_bytes = width_px * bytes_per_pixel;
  if (step < row_bytes) {
    return "step " + std::to_string(step) + " bytes is less than width " +
           std::to_string(width_px) + " x " + std::to_string(bytes_per_pixel) +
           " bytes per pixel = " + std::to_string(row_bytes);
  }
  if (step * height_px != data_size) {
    return "data holds " + std::to_string(data_size) + " bytes, expected step " +
           std::to_string(step) + " x height " + std::to_string(height_px) + " = " +
           std::to_string(step * height_px);
  }
  return "";
}

std::string TrimBlanks(const std::string& text) {
  const auto begin = text.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  const auto end = text.find_last_not_of(" \t\r");
  return text.substr(begin, end - begin + 1);
}

bool IsColorEncoding(const std::string& encoding) {
  for (const char* prefix : {"rgb", "bgr", "mono", "bayer_", "yuv"}) {
    if (encoding.rfind(prefix, 0) == 0) return true;
  }
  return encoding == "8UC3" || encoding == "8UC4";
}

}  // namespace pccbf::replay::internal
