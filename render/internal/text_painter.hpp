#pragma once

// Text drawn with FreeType through OpenCV's freetype module (Debian libopencv-contrib-dev),
// anti-aliased, from one TrueType font file. Not thread-safe: one painter per renderer.

#include <memory>
#include <string>

#include <opencv2/core.hpp>

namespace cv::freetype {
class FreeType2;
}

namespace pccbf::render::internal {

class TextPainter {
 public:
  // Loads the font. `font_key` names the parameter the path came from, for the message.
  // @throws pccbf::Error (kConfig) when the file is missing or FreeType cannot load it.
  TextPainter(const std::string& font_path, const char* font_key, int height_px);
  ~TextPainter();
  TextPainter(const TextPainter&) = delete;
  TextPainter& operator=(const TextPainter&) = delete;

  // Draws `text` with its baseline's left end at `origin` (pixels) in `color` (BGR).
  void Put(cv::Mat* image, const std::string& text, cv::Point origin, const cv::Scalar& color) const;
  // Draws `text` on a filled box of `box_color` with a 3 px margin; origin as above.
  void PutBoxed(cv::Mat* image, const std::string& text, cv::Point origin,
                const cv::Scalar& color, const cv::Scalar& box_color) const;
  // Width and height (above the baseline) of `text` in pixels.
  cv::Size Measure(const std::string& text) const;
  int height_px() const { return height_px_; }

 private:
  cv::Ptr<cv::freetype::FreeType2> font_;
  int height_px_;
};

}  // namespace pccbf::render::internal
