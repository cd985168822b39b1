#include "render/panel_layout.hpp"

#include <algorithm>
#include <cmath>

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

}  // namespace pccbf::render
