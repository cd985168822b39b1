#pragma once

// The parts of a panel drawn with OpenCV after the 3-D views are read back: the camera view,
// the text strip, and the 3-D views' labels, titles and scale bar.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "render/internal/text_painter.hpp"
#include "render/internal/world_geometry.hpp"
#include "render/panel_layout.hpp"
#include "render/panel_scene.hpp"
#include "render/render_config.hpp"

namespace pccbf::render::internal {

// A label at a panel position (continuous pixel coordinates), kept inside `within`:
// centred on the position, or with its left end there.
struct PanelLabel {
  cv::Point2d at;
  std::string text;
  PixelRect within;
  bool centred = true;
};

cv::Scalar Bgr(const Rgb& rgb);

// Fills layout.camera with the colour frame (letterboxed), the person boxes, and the
// trajectory and risk points projected through the camera model; a grey "no colour frame"
// when the scene has none.
void DrawCameraView(const PanelScene& scene, const RenderConfig& config,
                    const PanelLayout& layout, const TextPainter& text, cv::Mat* panel);

// Fills layout.text with the tick's numbers.
void DrawTextStrip(const PanelScene& scene, const RenderConfig& config,
                   const PanelLayout& layout, const TextPainter& text, cv::Mat* panel);

// The track labels, each view's title, the top view's scale bar and the separators.
void DrawViewDecorations(const RenderConfig& config, const PanelLayout& layout,
                         const std::vector<PanelLabel>& labels, const TextPainter& text,
                         cv::Mat* panel);

}  // namespace pccbf::render::internal
