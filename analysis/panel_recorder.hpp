#pragma once

/// @file
/// The replay's pictures (DESIGN.md §5, issue 12): one composed panel per
/// planner tick (render/panel_renderer.hpp) written as DIR/frames/NNNNNN.png
/// (NNNNNN = the tick's index) and/or fed to DIR/video.mp4
/// (render/mp4_writer.hpp; no temporary images).
///
/// The video plays the run at real speed times `video_speed`: one frame per
/// tick at video_speed / scheduler.planner_period_s frames per second (with
/// --timing recorded the ticks follow the field /cmd_vel, whose nominal rate
/// this is).
///
/// Both outputs appear whole or not at all: frames are written into the hidden
/// folder DIR/.frames.partial and renamed onto DIR/frames by Finish(); the
/// video is renamed into place by its writer. A recorder destroyed without
/// Finish() (an error in the run) removes what it wrote.
///
/// Determinism: the same ticks give the same PNG bytes on the same Mesa (see
/// tick_scene.hpp for the solve time).

#include <cstdint>
#include <memory>
#include <string>

#include "analysis/parameters.hpp"
#include "analysis/planner_tick.hpp"

namespace pccbf::analysis {

/// What to draw and where.
struct PanelRecording {
  std::string out_dir;       ///< Must exist.
  bool frames = false;       ///< Write out_dir/frames/NNNNNN.png.
  bool video = false;        ///< Write out_dir/video.mp4.
  double video_speed = 1.0;  ///< Playback speed: 1 real time, 0.5 half speed, (0, 100].
};

/// What was written.
struct PanelRecordingSummary {
  std::uint64_t panels = 0;    ///< Panels rendered (one per planner tick).
  std::string frames_dir;      ///< "" unless frames were asked for.
  std::string video_path;      ///< "" unless a video was asked for.
  double video_rate_hz = 0.0;  ///< Frames per second of the video.
};

/// The file name of tick `tick`'s frame in the frames folder: "000042.png" (six digits sort in
/// tick order for the first million ticks, a day at 10 Hz).
std::string FrameFileName(std::uint64_t tick);

class PanelRecorder {
 public:
  /// Opens an EGL context and the panel renderer, and starts the video.
  /// @throws pccbf::Error (kConfig) for a video speed outside (0, 100] or a
  /// rate over 240 frames
  ///   per second, or as render::PanelRenderer and render::Mp4Writer do (no
  ///   EGL, no font, no ffmpeg); (kInput) when the frames folder cannot be
  ///   made.
  PanelRecorder(const Parameters& parameters, const PanelRecording& recording);
  ~PanelRecorder();
  PanelRecorder(const PanelRecorder&) = delete;
  PanelRecorder& operator=(const PanelRecorder&) = delete;

  /// Draws the tick and writes its frame and/or video frame. Ticks come in
  /// order.
  void Record(const PlannerTick& tick);

  /// Moves the frames folder into place and finishes the video.
  /// @throws pccbf::Error (kInput) when no tick was drawn or a file cannot be
  /// moved into place.
  PanelRecordingSummary Finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pccbf::analysis
