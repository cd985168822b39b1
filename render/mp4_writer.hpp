#pragma once

/// @file
/// H.264 MP4 video from BGR8 frames (DESIGN.md §5, `video.mp4`), encoded by an `ffmpeg`
/// child process (Debian's ffmpeg with libx264) that reads raw frames from a pipe: no
/// temporary images. The video is H.264 in yuv420p at a fixed frame rate, with the index at
/// the front (`-movflags +faststart`) so that browsers play it while it loads.
///
/// The output appears whole or not at all: ffmpeg writes a hidden temporary file beside the
/// target (registered with common/temporary_files.hpp, so SIGINT and SIGTERM remove it), and
/// Finish() renames it onto the target once ffmpeg has exited cleanly. A writer destroyed
/// without Finish() (an exception, a cancelled run) stops ffmpeg and removes the temporary file.
///
/// Usage:
/// @code
///   render::Mp4Writer video("out/video.mp4", {1280, 720, 10.0});
///   for (...) video.Write(panel);     // each a 1280x720 BGR8 ColorFrame
///   video.Finish();                   // out/video.mp4 now exists
/// @endcode
///
/// SIGPIPE: writes to a dead ffmpeg do not raise SIGPIPE in the process; they end in an Error.

#include <cstdint>
#include <memory>
#include <string>

#include "pipeline/inputs.hpp"

namespace pccbf::render {

/// What the video is.
struct Mp4WriterOptions {
  int width_px = 1280;       ///< Frame width, px, even, >= 2.
  int height_px = 720;       ///< Frame height, px, even, >= 2.
  double rate_hz = 10.0;     ///< Frames per second, (0, 240].
  int crf = 20;              ///< libx264 constant rate factor, [0, 51].
  std::string ffmpeg = "ffmpeg";  ///< The ffmpeg program, looked up on PATH.
};

/// One video being written. Move-only.
class Mp4Writer {
 public:
  /// Starts ffmpeg writing a temporary file beside `path`.
  /// @throws pccbf::Error (kConfig) for options out of range (odd sizes, rate, crf), and
  ///   (kInput) when the folder of `path` does not exist or ffmpeg cannot be started (the
  ///   message names the Debian package ffmpeg).
  Mp4Writer(std::string path, Mp4WriterOptions options);
  ~Mp4Writer();
  Mp4Writer(Mp4Writer&&) noexcept;
  Mp4Writer& operator=(Mp4Writer&&) noexcept;
  Mp4Writer(const Mp4Writer&) = delete;
  Mp4Writer& operator=(const Mp4Writer&) = delete;

  /// Appends one frame (BGR8, exactly width_px x height_px).
  /// @throws pccbf::Error (kInput) for a frame of another size, after Finish(), or when
  ///   ffmpeg has stopped reading (the message holds ffmpeg's own error text).
  void Write(const ColorFrame& frame);

  /// Ends the stream, waits for ffmpeg and moves the video into place.
  /// @throws pccbf::Error (kInput) when no frame was written, ffmpeg failed (its exit status
  ///   and error text), or the rename failed; the target is then left as it was.
  void Finish();

  /// Frames written so far.
  std::int64_t num_frames() const;
  const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pccbf::render
