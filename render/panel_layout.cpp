#include "render/panel_layout.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "common/error.hpp"

namespace pccbf::render {

PanelLayout ComputePanelLayout(const RenderConfig& config) {
  const int views_height = config.height_px - config.text_strip_height_px;
  const int left_width =
      static_cast<int>(std::lround(config.left_column_ratio * config.width_px));
  const int chase_height =
      static_cast<int>(std::lround(config.chase_height_ratio * views_height));
  PanelLayout layout;
  layout.chase = {0, 0, left_width, chase_height};
  layout.camera = {0, chase_height, left_width, views_height - chase_height};
  layout.top = {left_width, 0, config.width_px - left_width, views_height};
  layout.text = {0, views_height, config.width_px, config.text_strip_height_px};
  return layout;
}

Eigen::Vector2d TopViewPixel(const RenderConfig& config, const PanelLayout& layout,
                             const Eigen::Vector2d& p_B_W, const Eigen::Vector2d& p_W) {
  const PixelRect& top = layout.top;
  const double m_per_px = config.top_view_width_m / top.width;
  return {top.x + 0.5 * top.width + (p_W.x() - p_B_W.x()) / m_per_px,
          top.y + 0.5 * top.height - (p_W.y() - p_B_W.y()) / m_per_px};
}

Eigen::Vector2d CameraViewPixel(const PanelLayout& layout, int image_width_px,
                                int image_height_px, const Eigen::Vector2d& uv_px) {
  const PixelRect& rect = layout.camera;
  const double f = std::min(static_cast<double>(rect.width) / image_width_px,
                            static_cast<double>(rect.height) / image_height_px);
  const int scaled_width = static_cast<int>(std::lround(f * image_width_px));
  const int scaled_height = static_cast<int>(std::lround(f * image_height_px));
  const int offset_x = (rect.width - scaled_width) / 2;
  const int offset_y = (rect.height - scaled_height) / 2;
  return {rect.x + offset_x + (uv_px.x() + 0.5) * scaled_width / image_width_px,
          rect.y + offset_y + (uv_px.y() + 0.5) * scaled_height / image_height_px};
}

const char* PanelViewName(PanelView view) {
  switch (view) {
    case PanelView::kPanel: return "panel";
    case PanelView::kChase: return "chase";
    case PanelView::kTop: return "top";
    case PanelView::kCamera: return "camera";
  }
  return "panel";
}

PanelView ParsePanelView(const std::string& name) {
  for (PanelView view : {PanelView::kPanel, PanelView::kChase, PanelView::kTop, PanelView::kCamera}) {
    if (name == PanelViewName(view)) return view;
  }
  ThrowConfigError("view '" + name + "' is not one of chase, top, camera, panel");
}

ColorFrame CutView(const ColorFrame& panel, const PanelLayout& layout, PanelView view) {
  const int panel_width = layout.top.x + layout.top.width;
  const int panel_height = layout.text.y + layout.text.height;
  PCCBF_THROW_UNLESS(panel.width_px == panel_width && panel.height_px == panel_height &&
                         panel.bgr.size() == static_cast<std::size_t>(panel_width) * panel_height * 3,
                     kInput,
                     "a " + std::to_string(panel.width_px) + "x" + std::to_string(panel.height_px) +
                         " panel does not match its " + std::to_string(panel_width) + "x" +
                         std::to_string(panel_height) + " layout");
  const PixelRect rect = view == PanelView::kChase ? layout.chase
                         : view == PanelView::kTop  ? layout.top
                         : view == PanelView::kCamera
                             ? layout.camera
                             : PixelRect{0, 0, panel_width, panel_height};
  ColorFrame cut;
  cut.stamp_ns = panel.stamp_ns;
  cut.frame_id = panel.frame_id;
  cut.width_px = rect.width;
  cut.height_px = rect.height;
  cut.bgr.resize(static_cast<std::size_t>(rect.width) * rect.height * 3);
  const std::size_t row_bytes = static_cast<std::size_t>(rect.width) * 3;
  for (int row = 0; row < rect.height; ++row) {
    const std::size_t from = (static_cast<std::size_t>(rect.y + row) * panel_width + rect.x) * 3;
    std::memcpy(cut.bgr.data() + row * row_bytes, panel.bgr.data() + from, row_bytes);
  }
  return cut;
}

}  // namespace pccbf::render
