#pragma once

/// @file
/// Configuration of the composed panel (DESIGN.md §5): its size and layout, the three views,
/// the text strip's font, the paper's colours (static risk points blue, dynamic risk points
/// purple, optimised trajectory green, map coloured by height) and the video. Colours are
/// "#rrggbb".
///
/// Layout of a panel of width_px x height_px (see panel_layout.hpp for the exact rectangles):
/// @code
///   +--------------------+-----------------+
///   | chase view (3-D)   |                 |
///   +--------------------+  top view       |
///   | camera view        |                 |
///   +--------------------+-----------------+
///   | text strip (text_strip_height_px)    |
///   +--------------------------------------+
/// @endcode
/// The left column is left_column_ratio of the width; the chase view takes chase_height_ratio
/// of the column's height.

#include <string>

#include "common/params/param_spec.hpp"

namespace pccbf::render {

/// Section `render`.
struct RenderConfig {
  static constexpr const char* kSection = "render";

  int width_px = 1280;               ///< Panel width, px, even, [320, 7680] (yuv420p video needs even sizes).
  int height_px = 720;               ///< Panel height, px, even, [240, 4320].
  int text_strip_height_px = 56;     ///< Height of the text strip at the bottom, px, [24, 400].
  double left_column_ratio = 0.5;    ///< Share of the width for the chase and camera views, [0.2, 0.8].
  double chase_height_ratio = 0.5;   ///< Share of the left column's height for the chase view, [0.2, 0.8].

  double chase_distance_m = 2.5;     ///< Chase camera: distance behind the robot, m, (0, 50].
  double chase_height_m = 2.2;       ///< Chase camera: height above the floor, m, (0, 50].
  double chase_look_ahead_m = 2.0;   ///< Chase camera looks at this point ahead of the robot on the floor, m, [0, 50].
  double chase_fov_rad = 1.0;        ///< Chase camera's vertical field of view, rad, (0.1, 2.5].
  double top_view_width_m = 12.0;    ///< Width of floor the top view spans, m, (0.5, 500].
  double grid_step_m = 1.0;          ///< Spacing of the metric grid on the floor, m, (0.05, 100].
  double scale_bar_m = 1.0;          ///< Length of the top view's scale bar, m, (0.05, 100].

  std::string font_path = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";  ///< TrueType font (Debian fonts-dejavu-core).
  int font_height_px = 15;           ///< Text height, px, [8, 96].
  /// Print each solve's wall time in the text strip. Off by default: wall time differs from run
  /// to run, and with it off the same bag gives the same frame bytes.
  bool show_solve_time = false;

  std::string background_color = "#ffffff";    ///< Background of the 3-D views and the strip.
  std::string grid_color = "#dcdcdc";          ///< Floor grid.
  std::string static_risk_color = "#0000ff";   ///< Static risk points: blue (paper Fig. 2).
  std::string dynamic_risk_color = "#800080";  ///< Dynamic risk points: purple.
  std::string trajectory_color = "#00c000";    ///< Optimised trajectory: green.
  std::string previous_trajectory_color = "#909090";  ///< Previous tick's prediction: grey.
  std::string dynamic_point_color = "#ff6000";  ///< Current dynamic points and, faded, the predicted clouds.
  std::string box_color = "#e00000";           ///< Tracked boxes and velocity arrows.
  std::string robot_color = "#303030";         ///< Robot footprint and heading.
  std::string goal_color = "#ffb000";          ///< Goal marker.
  double map_min_z_m = 0.0;          ///< Height at the bottom of the map's colour scale, m.
  double map_max_z_m = 2.5;          ///< Height at the top of the map's colour scale, m.
  double voxel_size_m = 0.1;         ///< Edge of a drawn map voxel, m (the occupancy map's resolution), (0, 5].
  double point_size_m = 0.05;        ///< Edge of a drawn dynamic point, m, (0, 1].
  double risk_point_size_m = 0.14;   ///< Edge of a drawn risk point, m, (0, 2].
  double line_width_m = 0.05;        ///< Width of trajectories, circles, arrows and box edges, m, (0, 1].
  double faintest_cloud = 0.15;      ///< Colour share of the last predicted cloud (k = N-1; k = 0 has 1), (0, 1].

  int video_crf = 20;                ///< H.264 constant rate factor: 0 lossless ... 51 worst, [0, 51].
  int png_compression = 3;           ///< zlib level of PNG frames, [0, 9].

  template <typename Archive>
  void Serialize(Archive* a) {
    using params::Range;
    using params::Unit;
    a->Visit("width_px", &width_px, Unit::kPixels, Range(320, 7680), "Panel width, even");
    a->Visit("height_px", &height_px, Unit::kPixels, Range(240, 4320), "Panel height, even");
    a->Visit("text_strip_height_px", &text_strip_height_px, Unit::kPixels, Range(24, 400), "Height of the text strip at the bottom");
    a->Visit("left_column_ratio", &left_column_ratio, Unit::kRatio, Range(0.2, 0.8), "Share of the width for the chase and camera views");
    a->Visit("chase_height_ratio", &chase_height_ratio, Unit::kRatio, Range(0.2, 0.8), "Share of the left column's height for the chase view");
    a->Visit("chase_distance_m", &chase_distance_m, Unit::kMeters, Range::AboveTo(0, 50), "Chase camera distance behind the robot");
    a->Visit("chase_height_m", &chase_height_m, Unit::kMeters, Range::AboveTo(0, 50), "Chase camera height above the floor");
    a->Visit("chase_look_ahead_m", &chase_look_ahead_m, Unit::kMeters, Range(0, 50), "Chase camera looks at the floor this far ahead of the robot");
    a->Visit("chase_fov_rad", &chase_fov_rad, Unit::kRadians, Range::AboveTo(0.1, 2.5), "Chase camera vertical field of view");
    a->Visit("top_view_width_m", &top_view_width_m, Unit::kMeters, Range::AboveTo(0.5, 500), "Width of floor the top view spans");
    a->Visit("grid_step_m", &grid_step_m, Unit::kMeters, Range::AboveTo(0.05, 100), "Spacing of the floor grid");
    a->Visit("scale_bar_m", &scale_bar_m, Unit::kMeters, Range::AboveTo(0.05, 100), "Length of the top view's scale bar");
    a->Visit("font_path", &font_path, "TrueType font of the text (Debian fonts-dejavu-core)");
    a->Visit("font_height_px", &font_height_px, Unit::kPixels, Range(8, 96), "Text height");
    a->Visit("show_solve_time", &show_solve_time, "Print solve wall time in the text strip (frames then differ between runs)");
    a->Visit("background_color", &background_color, "Background colour #rrggbb");
    a->Visit("grid_color", &grid_color, "Floor grid colour");
    a->Visit("static_risk_color", &static_risk_color, "Static risk point colour (paper: blue)");
    a->Visit("dynamic_risk_color", &dynamic_risk_color, "Dynamic risk point colour (paper: purple)");
    a->Visit("trajectory_color", &trajectory_color, "Optimised trajectory colour (paper: green)");
    a->Visit("previous_trajectory_color", &previous_trajectory_color, "Previous tick's predicted trajectory colour");
    a->Visit("dynamic_point_color", &dynamic_point_color, "Dynamic points and predicted clouds colour");
    a->Visit("box_color", &box_color, "Tracked boxes and velocity arrows colour");
    a->Visit("robot_color", &robot_color, "Robot footprint colour");
    a->Visit("goal_color", &goal_color, "Goal marker colour");
    a->Visit("map_min_z_m", &map_min_z_m, Unit::kMeters, Range(-100, 100), "Height at the bottom of the map colour scale");
    a->Visit("map_max_z_m", &map_max_z_m, Unit::kMeters, Range(-100, 100), "Height at the top of the map colour scale");
    a->Visit("voxel_size_m", &voxel_size_m, Unit::kMeters, Range::AboveTo(0, 5), "Edge of a drawn map voxel");
    a->Visit("point_size_m", &point_size_m, Unit::kMeters, Range::AboveTo(0, 1), "Edge of a drawn dynamic point");
    a->Visit("risk_point_size_m", &risk_point_size_m, Unit::kMeters, Range::AboveTo(0, 2), "Edge of a drawn risk point");
    a->Visit("line_width_m", &line_width_m, Unit::kMeters, Range::AboveTo(0, 1), "Width of drawn lines");
    a->Visit("faintest_cloud", &faintest_cloud, Unit::kRatio, Range::AboveTo(0, 1), "Colour share of the last predicted cloud");
    a->Visit("video_crf", &video_crf, Unit::kNone, Range(0, 51), "H.264 constant rate factor (lower is better)");
    a->Visit("png_compression", &png_compression, Unit::kNone, Range(0, 9), "zlib level of PNG frames");
  }

  /// Rules: width_px and height_px are even; every colour is "#rrggbb"; map_min_z_m <
  /// map_max_z_m; the text strip leaves at least 64 px for the views. The font file is checked
  /// where it is opened (PanelRenderer).
  /// @throws pccbf::Error (kConfig) naming the key, the value and the rule.
  void Validate() const;
};

}  // namespace pccbf::render
