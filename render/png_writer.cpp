#include "render/png_writer.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/atomic_file.hpp"
#include "common/error.hpp"

namespace pccbf::render {

std::vector<unsigned char> EncodePng(const ColorFrame& image, int compression) {
  PCCBF_THROW_UNLESS(
      image.width_px >= 1 && image.height_px >= 1 &&
          image.bgr.size() == static_cast<std::size_t>(image.width_px) * image.height_px * 3,
      kInput,
      "PNG frame: the image is " + std::to_string(image.width_px) + "x" +
          std::to_string(image.height_px) + " px with " + std::to_string(image.bgr.size()) +
          " bytes; expected a non-empty BGR8 image of width * height * 3 bytes");
  PCCBF_THROW_UNLESS(compression >= 0 && compression <= 9, kInput,
                     "PNG frame: compression " + std::to_string(compression) +
                         " is outside [0, 9]");
  const cv::Mat mat(image.height_px, image.width_px, CV_8UC3,
                    const_cast<std::uint8_t*>(image.bgr.data()));
  std::vector<unsigned char> bytes;
  const bool ok = cv::imencode(".png", mat, bytes, {cv::IMWRITE_PNG_COMPRESSION, compression});
  PCCBF_THROW_UNLESS(ok, kInput, "PNG frame: OpenCV's PNG encoder failed");
  return bytes;
}

void WritePng(const std::string& path, const ColorFrame& image, int compression) {
  const std::vector<unsigned char> bytes = EncodePng(image, compression);
  AtomicFile file(path);
  file.stream().write(reinterpret_cast<const char*>(bytes.data()),
                      static_cast<std::streamsize>(bytes.size()));
  file.Commit();
}

}  // namespace pccbf::render
