#include "render/png_writer.hpp"

#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "common/image_codec.hpp"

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
  Image bgr;
  bgr.width_px = image.width_px;
  bgr.height_px = image.height_px;
  bgr.channels = 3;
  bgr.pixels = image.bgr;
  return ::pccbf::EncodePng(bgr, compression);
}

void WritePng(const std::string& path, const ColorFrame& image, int compression) {
  const std::vector<unsigned char> bytes = EncodePng(image, compression);
  AtomicFile file(path);
  file.stream().write(reinterpret_cast<const char*>(bytes.data()),
                      static_cast<std::streamsize>(bytes.size()));
  file.Commit();
}

}  // namespace pccbf::render
