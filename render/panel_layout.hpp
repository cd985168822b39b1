#pragma once

/// @file
/// Where each view sits in a composed panel (render_config.hpp draws the picture), and how
/// the top view and the camera view map points to panel pixels.
///
/// Image coordinates: column c to the right, row r down from the panel's top-left corner;
/// pixel (i, j) covers c in [i, i + 1), r in [j, j + 1) (continuous coordinates, so a pixel
/// centre is at (i + 0.5, j + 0.5)).

#include <Eigen/Core>

#include <string>

#include "pipeline/inputs.hpp"
#include "render/render_config.hpp"

namespace pccbf::render {

/// A rectangle of panel pixels: columns [x, x + width), rows [y, y + height).
struct PixelRect {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;

  bool Contains(double column, double row) const {
    return column >= x && column < x + width && row >= y && row < y + height;
  }
};

/// The four parts of a panel. They tile it without overlap.
struct PanelLayout {
  PixelRect chase;   ///< 3-D chase view: top of the left column.
  PixelRect camera;  ///< Camera view: bottom of the left column.
  PixelRect top;     ///< Top-down view: the right column.
  PixelRect text;    ///< Text strip: the full width at the bottom.
};

/// One view of a panel, or the whole panel (`pccbf render --view`).
enum class PanelView { kPanel, kChase, kTop, kCamera };

/// "panel", "chase", "top" or "camera".
const char* PanelViewName(PanelView view);

/// The view named `name` (PanelViewName's words).
/// @throws pccbf::Error (kConfig) naming `name` and the four words.
PanelView ParsePanelView(const std::string& name);

/// The pixels of `view` cut out of a rendered `panel` of `layout` (a copy; kPanel copies all).
/// @throws pccbf::Error (kInput) when the panel is not of the layout's size.
ColorFrame CutView(const ColorFrame& panel, const PanelLayout& layout, PanelView view);

/// The layout of a panel for `config` (which must have passed Validate()):
/// the views take height_px - text_strip_height_px rows; the left column is
/// round(left_column_ratio * width_px) wide and its chase view round(chase_height_ratio * rows)
/// high.
PanelLayout ComputePanelLayout(const RenderConfig& config);

/// Top view: orthographic, looking down, world x to the right and y up, centred on the robot
/// position (x_B, y_B), spanning config.top_view_width_m across top.width pixels (square
/// pixels). A point (x, y) of W lands at the continuous image position
///   c = top.x + top.width / 2 + (x - x_B) / s,   r = top.y + top.height / 2 - (y - y_B) / s,
/// with s = top_view_width_m / top.width metres per pixel.
Eigen::Vector2d TopViewPixel(const RenderConfig& config, const PanelLayout& layout,
                             const Eigen::Vector2d& p_B_W, const Eigen::Vector2d& p_W);

/// Camera view: the colour frame scaled to fit the rectangle and centred in it (letterboxed).
/// With f = min(camera.width / iw, camera.height / ih) for an image of iw x ih pixels, the
/// scaled image is sw = round(f iw) by sh = round(f ih) pixels at the whole-pixel offsets
/// ox = (camera.width - sw) / 2, oy = (camera.height - sh) / 2 (integer division). An image
/// position (u, v) (pixel centres on whole numbers, as camera_info) lands at
///   c = camera.x + ox + (u + 0.5) sw / iw,   r = camera.y + oy + (v + 0.5) sh / ih.
Eigen::Vector2d CameraViewPixel(const PanelLayout& layout, int image_width_px,
                                int image_height_px, const Eigen::Vector2d& uv_px);

}  // namespace pccbf::render
