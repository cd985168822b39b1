#include "analysis/panel_recorder.hpp"

#include <cstdio>
#include <filesystem>
#include <optional>
#include <system_error>

#include "analysis/tick_scene.hpp"
#include "common/error.hpp"
#include "render/egl_context.hpp"
#include "render/mp4_writer.hpp"
#include "render/panel_renderer.hpp"
#include "render/png_writer.hpp"

namespace pccbf::analysis {
namespace fs = std::filesystem;

namespace {

constexpr double kMaxVideoSpeed = 100.0;
constexpr double kMaxVideoRateHz = 240.0;

}  // namespace

std::string FrameFileName(std::uint64_t tick) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06llu.png", static_cast<unsigned long long>(tick));
  return name;
}

struct PanelRecorder::Impl {
  Impl(const Parameters& parameters, const PanelRecording& recording_in)
      : recording(recording_in),
        scenes(parameters),
        renderer(&context, parameters.render),
        png_compression(parameters.render.png_compression) {
    const double speed = recording.video_speed;
    PCCBF_THROW_UNLESS(speed > 0.0 && speed <= kMaxVideoSpeed, kConfig,
                       "--video-speed must be in (0, 100], got " + std::to_string(speed));
    if (recording.frames) {
      partial_frames = fs::path(recording.out_dir) / ".frames.partial";
      std::error_code error;
      fs::remove_all(partial_frames, error);
      fs::create_directories(partial_frames, error);
      PCCBF_THROW_UNLESS(fs::is_directory(partial_frames), kInput,
                         partial_frames.string() + ": cannot create the frames folder" +
                             (error ? ": " + error.message() : std::string()));
    }
    if (recording.video) {
      video_rate_hz = speed / parameters.scheduler.planner_period_s;
      PCCBF_THROW_UNLESS(video_rate_hz <= kMaxVideoRateHz, kConfig,
                         "--video-speed " + std::to_string(speed) + " with scheduler.planner_period_s " +
                             std::to_string(parameters.scheduler.planner_period_s) + " s gives " +
                             std::to_string(video_rate_hz) + " frames per second; at most 240 can be encoded");
      video.emplace((fs::path(recording.out_dir) / "video.mp4").string(),
                    render::Mp4WriterOptions{parameters.render.width_px, parameters.render.height_px, video_rate_hz,
                                             parameters.render.video_crf});
    }
  }

  ~Impl() {
    if (!partial_frames.empty()) {
      std::error_code ignored;
      fs::remove_all(partial_frames, ignored);
    }
  }

  PanelRecording recording;
  TickSceneBuilder scenes;
  render::EglContext context;
  render::PanelRenderer renderer;
  int png_compression;
  fs::path partial_frames;  // "" when no frames are written, or once they are in
                            // place.
  std::optional<render::Mp4Writer> video;
  double video_rate_hz = 0.0;
  ColorFrame panel;
  std::uint64_t panels = 0;
};

PanelRecorder::PanelRecorder(const Parameters& parameters, const PanelRecording& recording)
    : impl_(std::make_unique<Impl>(parameters, recording)) {}

PanelRecorder::~PanelRecorder() = default;

void PanelRecorder::Record(const PlannerTick& tick) {
  Impl& s = *impl_;
  s.renderer.Render(s.scenes.Build(tick), &s.panel);
  if (!s.partial_frames.empty()) {
    render::WritePng((s.partial_frames / FrameFileName(tick.index)).string(), s.panel, s.png_compression);
  }
  if (s.video) s.video->Write(s.panel);
  ++s.panels;
}

PanelRecordingSummary PanelRecorder::Finish() {
  Impl& s = *impl_;
  PCCBF_THROW_UNLESS(s.panels > 0, kInput,
                     "no planner tick to draw: frames and video need at least "
                     "one planner tick in the window");
  PanelRecordingSummary summary;
  summary.panels = s.panels;
  if (!s.partial_frames.empty()) {
    const fs::path frames = fs::path(s.recording.out_dir) / "frames";
    std::error_code error;
    fs::remove_all(frames, error);
    fs::rename(s.partial_frames, frames, error);
    PCCBF_THROW_UNLESS(!error, kInput, frames.string() + ": cannot move the frames into place: " + error.message());
    s.partial_frames.clear();
    summary.frames_dir = frames.string();
  }
  if (s.video) {
    s.video->Finish();
    summary.video_path = s.video->path();
    summary.video_rate_hz = s.video_rate_hz;
  }
  return summary;
}

}  // namespace pccbf::analysis
