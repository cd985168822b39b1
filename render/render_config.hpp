#pragma once

/// @file
/// Configuration of rendering (DESIGN.md §5): image size, point size, the paper's colours
/// (static risk points blue, dynamic risk points purple, optimised trajectory green, map by
/// height), and the video. Colours are "#rrggbb".

#include <string>

#include "common/params/param_spec.hpp"

namespace pccbf::render {

/// The video encoder (OpenCV fourcc): h264 is "avc1" in .mp4, mpeg4 "mp4v", mjpeg "MJPG" in .avi.
enum class VideoCodec { kH264, kMpeg4, kMjpeg };

/// Section `render`.
struct RenderConfig {
  static constexpr const char* kSection = "render";

  int width_px = 1280;          ///< Frame width, px.
  int height_px = 720;          ///< Frame height, px.
  double point_size_px = 2.0;   ///< Map point size, px.
  std::string background_color = "#ffffff";    ///< Background.
  std::string static_risk_color = "#0000ff";   ///< Static risk points: blue (paper Fig. 2).
  std::string dynamic_risk_color = "#800080";  ///< Dynamic risk points: purple.
  std::string trajectory_color = "#00c000";    ///< Optimised trajectory: green.
  double map_min_z_m = 0.0;     ///< Height mapped to the colour scale's bottom, m.
  double map_max_z_m = 2.5;     ///< Height mapped to the colour scale's top, m.
  double video_rate_hz = 10.0;      ///< Video frame rate, Hz (one frame per planner tick at 10 Hz).
  VideoCodec video_codec = VideoCodec::kH264;

  template <typename Archive>
  void Serialize(Archive* a) {
    using params::Range;
    using params::Unit;
    a->Visit("width_px", &width_px, Unit::kPixels, Range(16, 8192), "Frame width");
    a->Visit("height_px", &height_px, Unit::kPixels, Range(16, 8192), "Frame height");
    a->Visit("point_size_px", &point_size_px, Unit::kPixels, Range::AboveTo(0, 64), "Map point size");
    a->Visit("background_color", &background_color, "Background colour #rrggbb");
    a->Visit("static_risk_color", &static_risk_color, "Static risk point colour (paper: blue)");
    a->Visit("dynamic_risk_color", &dynamic_risk_color, "Dynamic risk point colour (paper: purple)");
    a->Visit("trajectory_color", &trajectory_color, "Optimised trajectory colour (paper: green)");
    a->Visit("map_min_z_m", &map_min_z_m, Unit::kMeters, Range(-100, 100), "Height at the bottom of the map colour scale");
    a->Visit("map_max_z_m", &map_max_z_m, Unit::kMeters, Range(-100, 100), "Height at the top of the map colour scale");
    a->Visit("video_rate_hz", &video_rate_hz, Unit::kHz, Range::AboveTo(0, 240), "Video frame rate");
    a->Visit("video_codec", &video_codec, {{"h264", VideoCodec::kH264}, {"mpeg4", VideoCodec::kMpeg4}, {"mjpeg", VideoCodec::kMjpeg}},
             "Video encoder: h264 (.mp4), mpeg4 (.mp4) or mjpeg (.avi)");
  }

  /// Rules: every colour is "#rrggbb"; map_min_z_m < map_max_z_m.
  /// @throws pccbf::Error (kConfig).
  void Validate() const;
};

}  // namespace pccbf::render
