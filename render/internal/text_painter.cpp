#include "render/internal/text_painter.hpp"

#include <filesystem>

#include <opencv2/freetype.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.hpp"

namespace pccbf::render::internal {

TextPainter::TextPainter(const std::string& font_path, const char* font_key, int height_px)
    : height_px_(height_px) {
  std::error_code error;
  PCCBF_THROW_UNLESS(std::filesystem::is_regular_file(font_path, error), kConfig,
                     std::string(font_key) + " = \"" + font_path +
                         "\": no such font file; install the Debian package fonts-dejavu-core "
                         "or set " + font_key + " to a TrueType font");
  font_ = cv::freetype::createFreeType2();
  try {
    font_->loadFontData(font_path, 0);
  } catch (const cv::Exception& e) {
    ThrowConfigError(std::string(font_key) + " = \"" + font_path +
                     "\": FreeType cannot load it as a font (" + e.err + ")");
  }
}

TextPainter::~TextPainter() = default;

void TextPainter::Put(cv::Mat* image, const std::string& text, cv::Point origin,
                      const cv::Scalar& color) const {
  font_->putText(*image, text, origin, height_px_, color, -1, cv::LINE_AA, true);
}

void TextPainter::PutBoxed(cv::Mat* image, const std::string& text, cv::Point origin,
                           const cv::Scalar& color, const cv::Scalar& box_color) const {
  const cv::Size size = Measure(text);
  const int margin = 3;
  cv::rectangle(*image,
                cv::Rect(origin.x - margin, origin.y - size.height - margin,
                         size.width + 2 * margin, size.height + 2 * margin + height_px_ / 4),
                box_color, cv::FILLED);
  Put(image, text, origin, color);
}

cv::Size TextPainter::Measure(const std::string& text) const {
  int baseline = 0;
  return font_->getTextSize(text, height_px_, -1, &baseline);
}

}  // namespace pccbf::render::internal
